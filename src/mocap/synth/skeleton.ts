/**
 * The synthesiser's skeleton: the 30 CMU bone names and hierarchy with proportions of an
 * adult about 1.7 m tall, written as ASF text so synthetic motion goes through the same
 * parser path as real CMU files. Pure module (no DOM).
 *
 * The right side is generated as the exact mirror (x → −x) of the left, with mirrored bone
 * axes (a, −b, −c); that makes "mirror the AMC values" (swap l/r, negate ry and rz) the exact
 * body reflection W of docs/conventions.md §3, which the tests and the anti-phase motions rely on.
 */
import type { Vec3 } from '../quat';
import { DEG } from '../../lib/constants';

/** CMU `:units length 0.45`: one ASF unit is 1/0.45 inch. */
export const SYNTH_LENGTH_SCALE = 0.45;
/** ASF units per metre. */
export const UNITS_PER_METRE = SYNTH_LENGTH_SCALE / 0.0254;

export type DofName = 'rx' | 'ry' | 'rz';

export interface SynthBone {
  name: string;
  parent: string;
  /** Rest segment (direction × length) in metres, world rest frame (y up, x = left, z = forward). */
  segment: Vec3;
  /** Bone frame Euler angles (degrees, order XYZ), as in an ASF `axis` line. */
  axis: Vec3;
  dof: DofName[];
}

const XYZ: DofName[] = ['rx', 'ry', 'rz'];

function seg(dir: Vec3, length: number): Vec3 {
  const n = Math.hypot(dir[0], dir[1], dir[2]);
  return [(dir[0] / n) * length, (dir[1] / n) * length, (dir[2] / n) * length];
}

/** Leg bones lean 3° outward at rest; their axes follow so that rx is flexion. */
export const LEG_TILT_DEG = 3;
const legDir: Vec3 = [Math.sin(LEG_TILT_DEG * DEG), -Math.cos(LEG_TILT_DEG * DEG), 0];

/** Left leg: hip joint to the ball of the foot. */
const LEFT_LEG: SynthBone[] = [
  { name: 'lhipjoint', parent: 'root', segment: [0.087, -0.083, 0.042], axis: [0, 0, 0], dof: [] },
  { name: 'lfemur', parent: 'lhipjoint', segment: seg(legDir, 0.44), axis: [0, 0, LEG_TILT_DEG], dof: XYZ },
  { name: 'ltibia', parent: 'lfemur', segment: seg(legDir, 0.43), axis: [0, 0, LEG_TILT_DEG], dof: ['rx'] },
  { name: 'lfoot', parent: 'ltibia', segment: seg([0.09, -0.3, 0.95], 0.145), axis: [0, 0, LEG_TILT_DEG], dof: ['rx', 'rz'] },
  { name: 'ltoes', parent: 'lfoot', segment: seg([0.09, -0.06, 0.99], 0.052), axis: [0, 0, LEG_TILT_DEG], dof: ['rx'] },
];

const SPINE: SynthBone[] = [
  { name: 'lowerback', parent: 'root', segment: seg([0, 0.992, -0.12], 0.118), axis: [0, 0, 0], dof: XYZ },
  { name: 'upperback', parent: 'lowerback', segment: seg([0, 0.999, 0.03], 0.118), axis: [0, 0, 0], dof: XYZ },
  { name: 'thorax', parent: 'upperback', segment: seg([0, 0.996, 0.09], 0.118), axis: [0, 0, 0], dof: XYZ },
  { name: 'lowerneck', parent: 'thorax', segment: seg([0, 0.975, 0.22], 0.098), axis: [0, 0, 0], dof: XYZ },
  { name: 'upperneck', parent: 'lowerneck', segment: seg([0, 0.993, -0.12], 0.092), axis: [0, 0, 0], dof: XYZ },
  { name: 'head', parent: 'upperneck', segment: seg([0, 0.996, 0.09], 0.118), axis: [0, 0, 0], dof: XYZ },
];

/**
 * Left arm in a T-pose (as CMU). The arm bones' axes are turned −90° about z so that rx of
 * the radius is elbow flexion (forearm toward +z at rest), like CMU's positive lradius rx.
 */
const LEFT_ARM: SynthBone[] = [
  { name: 'lclavicle', parent: 'thorax', segment: seg([0.93, 0.27, -0.24], 0.172), axis: [0, 0, 0], dof: ['ry', 'rz'] },
  { name: 'lhumerus', parent: 'lclavicle', segment: seg([1, 0, 0], 0.295), axis: [0, 0, -90], dof: XYZ },
  { name: 'lradius', parent: 'lhumerus', segment: seg([1, 0, 0], 0.205), axis: [0, 0, -90], dof: ['rx'] },
  { name: 'lwrist', parent: 'lradius', segment: seg([1, 0, 0], 0.068), axis: [0, 0, -90], dof: ['ry'] },
  { name: 'lhand', parent: 'lwrist', segment: seg([1, 0, 0], 0.07), axis: [0, 0, -90], dof: ['rx', 'rz'] },
  { name: 'lfingers', parent: 'lhand', segment: seg([1, 0, 0], 0.055), axis: [0, 0, -90], dof: ['rx'] },
  { name: 'lthumb', parent: 'lwrist', segment: seg([0.72, 0, 0.69], 0.05), axis: [0, 0, -90], dof: ['rx', 'rz'] },
];

function mirrorBone(b: SynthBone): SynthBone {
  const flip = (n: string) => (n.startsWith('l') && n !== 'lowerback' && n !== 'lowerneck' ? `r${n.slice(1)}` : n);
  return {
    name: flip(b.name),
    parent: flip(b.parent),
    segment: [-b.segment[0], b.segment[1], b.segment[2]],
    axis: [b.axis[0], -b.axis[1], -b.axis[2]],
    dof: b.dof,
  };
}

/** All 30 bones in CMU's id order (root excluded: it has no bone data). */
export const SYNTH_BONES: readonly SynthBone[] = [
  ...LEFT_LEG, ...LEFT_LEG.map(mirrorBone),
  ...SPINE,
  ...LEFT_ARM, ...LEFT_ARM.map(mirrorBone),
];

export const SYNTH_BONE_INDEX: ReadonlyMap<string, number> = new Map(SYNTH_BONES.map((b, i) => [b.name, i]));

/** Bone of the synthetic skeleton by name (throws for a name it lacks). */
export function synthBone(name: string): SynthBone {
  const i = SYNTH_BONE_INDEX.get(name);
  if (i === undefined) throw new Error(`synth skeleton has no bone "${name}"`);
  return SYNTH_BONES[i]!;
}

/** Contact geometry of the left foot (metres, from the ankle, foot flat): right is x-mirrored. */
export const FOOT = (() => {
  const foot = synthBone('lfoot').segment;
  /** Height of the ball-of-foot joint centre above the floor when the foot is flat. */
  const ballHeight = 0.025;
  const ankleHeight = ballHeight - foot[1];
  return {
    ankleHeight,
    /** Floor contact under the ball of the foot. */
    ball: [foot[0], -ankleHeight, foot[2]] as Vec3,
    /** Floor contact under the heel. */
    heel: [0.004, -ankleHeight, -0.055] as Vec3,
  };
})();

const FEMUR_L = synthBone('lfemur');
const TIBIA_L = synthBone('ltibia');
/** Thigh and shank lengths (metres): the two bones of the leg IK. */
export const THIGH = Math.hypot(...FEMUR_L.segment);
export const SHANK = Math.hypot(...TIBIA_L.segment);
/** Root height (metres) standing with straight legs and flat feet. */
export const STAND_HEIGHT = FOOT.ankleHeight - synthBone('lhipjoint').segment[1] - FEMUR_L.segment[1] - TIBIA_L.segment[1];

/** A number as the synthesiser writes it in ASF and AMC text: 6 significant digits, never "-0". */
export const textNumber = (x: number): string => {
  const r = Number(x.toPrecision(6));
  return Object.is(r, -0) ? '0' : String(r);
};

/** The skeleton as ASF text (LF line ends). */
export function synthSkeletonAsf(): string {
  const out: string[] = [];
  out.push('# ASF written by the performance-physics motion synthesiser (CMU-like skeleton)');
  out.push(':version 1.10');
  out.push(':name synth');
  out.push(':units');
  out.push('  mass 1.0');
  out.push(`  length ${SYNTH_LENGTH_SCALE}`);
  out.push('  angle deg');
  out.push(':documentation');
  out.push('   Synthetic adult skeleton with the CMU bone names and hierarchy; T-pose rest,');
  out.push('   right side the exact mirror of the left.');
  out.push(':root');
  out.push('   order TX TY TZ RX RY RZ');
  out.push('   axis XYZ');
  out.push('   position 0 0 0');
  out.push('   orientation 0 0 0');
  out.push(':bonedata');
  SYNTH_BONES.forEach((b, i) => {
    const length = Math.hypot(b.segment[0], b.segment[1], b.segment[2]);
    const dir = b.segment.map((v) => v / length);
    out.push('  begin');
    out.push(`     id ${i + 1}`);
    out.push(`     name ${b.name}`);
    out.push(`     direction ${dir.map(textNumber).join(' ')}`);
    out.push(`     length ${textNumber(length * UNITS_PER_METRE)}`);
    out.push(`     axis ${b.axis.map(textNumber).join(' ')}  XYZ`);
    if (b.dof.length > 0) {
      out.push(`    dof ${b.dof.join(' ')}`);
      // Wide limits: the synthesiser writes Euler angles in (−180°, 180°].
      b.dof.forEach((_, k) => out.push(`${k === 0 ? '    limits' : '          '} (-180.0 180.0)`));
    }
    out.push('  end');
  });
  out.push(':hierarchy');
  out.push('  begin');
  const children = new Map<string, string[]>();
  for (const b of SYNTH_BONES) {
    const list = children.get(b.parent) ?? [];
    list.push(b.name);
    children.set(b.parent, list);
  }
  for (const parent of ['root', ...SYNTH_BONES.map((b) => b.name)]) {
    const list = children.get(parent);
    if (list) out.push(`    ${parent} ${list.join(' ')}`);
  }
  out.push('  end');
  return out.join('\n') + '\n';
}
