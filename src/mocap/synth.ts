/**
 * Motion synthesiser: ASF + AMC text for named motions that each show one motif of the
 * thesis's chapter 3.4 on a CMU-like skeleton (synthSkeleton.ts). Pure module, no DOM.
 *
 * The output is text on purpose: the tests, the page's demo and the motion-graph gallery read
 * it through the same parser path as real CMU files (parseAsf → parseAmc → clipFromAmc).
 *
 * How a frame is made: each motion describes the body in its own "body frame" (heading
 * removed, origin on the floor): root position and pelvis angles, spine angles, for each arm
 * the upper-arm direction, the direction the forearm bends toward and the elbow angle, and for
 * each leg an ankle target, the foot's pitch and the knee's pole direction. An encoder turns
 * that into CMU channels: two-bone leg IK (feet stay planted), root height limited so planted
 * feet are reached, bone rotations L → M = C⁻¹ L C → Euler angles of each bone's dofs.
 *
 * Ground truth by construction (MATH.md §3): every step of the encoder commutes with the body
 * reflection W, so a motion built as "the right side does what the left did half a period
 * ago, mirrored" is exactly anti-phase, one built from even functions of time is exactly
 * palindromic, and so on. Only the added noise (smooth, per channel, seeded) breaks them.
 */
import { qaxis, qconj, qeuler, qmul, qnormalize, qrotate, type Quat, type Vec3 } from './quat';
import { FOOT, SYNTH_BONES, UNITS_PER_METRE, synthBone, synthSkeletonAsf, type SynthBone } from './synthSkeleton';
import { WALKING_WITH_TURNS, walkingWithTurns } from './synthWalkTurns';

export type SynthMotionName =
  | 'still' | 'jumping-jacks' | 'walking' | 'walking-in-place' | 'jogging-in-place'
  | 'limping' | 'side-kicks' | 'butterfly' | 'arm-wave' | 'walking-turns';

export interface SynthMotionInfo {
  name: SynthMotionName;
  title: string;
  /** The motif of thesis §3.4 / §3.5 it shows, in the thesis's terms. */
  motif: string;
  /** How to read its Z/Z* picture (MATH.md §5), one sentence for the gallery. */
  reading: string;
  /** What `period` means for this motion, and the defaults. */
  periodMeaning: string;
  defaultPeriod: number;
  defaultDuration: number;
}

export const SYNTH_MOTIONS: readonly SynthMotionInfo[] = [
  {
    name: 'still', title: 'Standing still', motif: 'stillness (symmetric path)',
    reading: 'A wide white band along the identity axis: the pose hardly changes (stillness) and is its own mirror image (symmetric), so Z and Z* are both near 1 far from the axis.',
    periodMeaning: 'breathing period', defaultPeriod: 4, defaultDuration: 4,
  },
  {
    name: 'jumping-jacks', title: 'Jumping jacks', motif: 'symmetric palindromic motion',
    reading: 'White identity axis (every pose symmetric) crossed by a grey cross-hatch: lines parallel to the axis one period apart (a cycle) and lines perpendicular to it at the top and bottom of each jack (turning points: the path is retraced).',
    periodMeaning: 'one jack (out and back)', defaultPeriod: 1, defaultDuration: 6,
  },
  {
    name: 'walking', title: 'Walking', motif: 'anti-phase motion',
    reading: 'Red identity axis (asymmetric poses) with red stripes parallel to it one gait period apart and cyan stripes halfway between: each step is the mirror image of the one before (anti-phase).',
    periodMeaning: 'gait cycle (two steps)', defaultPeriod: 1.1, defaultDuration: 6,
  },
  {
    name: 'walking-in-place', title: 'Walking in place (marching)', motif: 'anti-phase motion',
    reading: 'As for walking: red axis, red stripes one period apart, cyan stripes at half the period; each foot loops back, up and forward, so no lines run across the axis.',
    periodMeaning: 'cycle (two steps)', defaultPeriod: 1.1, defaultDuration: 6,
  },
  {
    name: 'jogging-in-place', title: 'Jogging in place', motif: 'anti-palindromic motion',
    reading: 'Two cross-hatches half a period out of phase: red lines across the axis at each knee lift (palindromes) and cyan ones at each change of legs (the mirrored path reversed), which cross the axis in white patches where both feet are down (symmetric pose).',
    periodMeaning: 'cycle (two steps)', defaultPeriod: 0.7, defaultDuration: 6,
  },
  {
    name: 'limping', title: 'Limping', motif: 'asymmetric motion cycle',
    reading: 'Red identity axis and red stripes parallel to it one period apart, but no cyan stripes: the cycle repeats but is never its own mirror image (asymmetric cycle).',
    periodMeaning: 'gait cycle', defaultPeriod: 1.3, defaultDuration: 6,
  },
  {
    name: 'side-kicks', title: 'Side kicks, turn, side kicks', motif: 'path repetition and reflected path repetition joined by anti-palindromic motion',
    reading: 'Red stripes where the left-leg kicks repeat, again where the right-leg kicks repeat, cyan between the two blocks (the right kicks are the left ones mirrored) and a short cyan line across the axis at the jump turn (an anti-palindrome through a symmetric pose).',
    periodMeaning: 'one kick', defaultPeriod: 1.4, defaultDuration: 11,
  },
  {
    name: 'butterfly', title: 'Butterfly arms', motif: 'symmetric motion cycle',
    reading: 'White identity axis (symmetric poses) with grey lines parallel to it one stroke apart and none across it: a symmetric cycle that never retraces its path.',
    periodMeaning: 'one stroke', defaultPeriod: 1.5, defaultDuration: 6,
  },
  {
    name: 'arm-wave', title: 'Waving one arm', motif: 'asymmetric palindromic motion',
    reading: 'Red identity axis (one arm raised: asymmetric) with red lines perpendicular to it at every turning point of the wave (the hand retraces its path: a palindrome), and the whole clip mirrored in time about its middle.',
    periodMeaning: 'one wave (out and back)', defaultPeriod: 0.8, defaultDuration: 5,
  },
  WALKING_WITH_TURNS,
];

export interface SynthParams {
  /** Seconds; meaning per motion in SYNTH_MOTIONS[].periodMeaning. */
  period?: number;
  /** Scale of the movement, 0 (none) … 1 (natural); up to 1.5 is accepted. */
  amplitude?: number;
  /** Seconds. */
  duration?: number;
  /** Frames per second (default 120, CMU's rate). */
  fps?: number;
  /** Standard deviation of the smooth per-channel noise, degrees (default 0.3). */
  noise?: number;
  seed?: number;
}

/**
 * What is true of the motion by construction. Frame numbers are 0-based indices into the
 * clip (AMC frame number − 1).
 */
export interface SynthExpected {
  /** Frames per cycle, P·fps (not rounded); null when nothing repeats. */
  periodFrames: number | null;
  halfPeriodFrames: number | null;
  /** Every pose is its own mirror image (D*_ii is noise only). */
  symmetric: boolean;
  /** Ψ(t + P) = Ψ(t). */
  cyclic: boolean;
  /** Ψ(t + P/2) = WΨ(t). */
  antiPhase: boolean;
  /**
   * Turning points c (in frames, t·fps; may fall between two frames): Ψ(c + k) = Ψ(c − k)
   * for k up to `turnReachFrames`, i.e. D(i, j) ≈ 0 along i + j = 2c.
   */
  palindromeFrames: number[];
  /** Mirrored turning points c (frames, may be fractional): Ψ(c + k) = WΨ(c − k), so Ψ(c) is symmetric. */
  antiPalindromeFrames: number[];
  /** How far (frames) each side of a turning point the reversal holds exactly. */
  turnReachFrames: number;
  /** Frame pairs (a, b) with Ψ_a = WΨ_b. */
  mirrorPairs: Array<[number, number]>;
  /** Labelled spans [from, to). */
  segments: Array<{ label: string; from: number; to: number }>;
  /** Net horizontal root displacement over the clip divided by its time, m/s. */
  speed_mps: number;
  /** Net change of heading over the clip, degrees. */
  headingChange_deg: number;
}

export interface SynthResult {
  name: SynthMotionName;
  asf: string;
  amc: string;
  fps: number;
  nFrames: number;
  meta: { title: string; period_s: number; motif: string; duration_s: number; amplitude: number; noise_deg: number; seed: number; expected: SynthExpected };
}

// ───────────────────────── small vector and rotation helpers ─────────────────────────

const DEG = Math.PI / 180;
const TAU = 2 * Math.PI;

const add = (a: Vec3, b: Vec3): Vec3 => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const sub = (a: Vec3, b: Vec3): Vec3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const scale = (a: Vec3, s: number): Vec3 => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a: Vec3, b: Vec3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a: Vec3, b: Vec3): Vec3 => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const len = (a: Vec3) => Math.hypot(a[0], a[1], a[2]);
const unit = (a: Vec3): Vec3 => { const n = len(a); return n > 0 ? scale(a, 1 / n) : [0, 0, 0]; };
const lerp = (a: number, b: number, s: number) => a + (b - a) * s;
const lerp3 = (a: Vec3, b: Vec3, s: number): Vec3 => [lerp(a[0], b[0], s), lerp(a[1], b[1], s), lerp(a[2], b[2], s)];
const mirrorV = (a: Vec3): Vec3 => [-a[0], a[1], a[2]];
const clamp01 = (u: number) => (u < 0 ? 0 : u > 1 ? 1 : u);
/** C² ease 0 → 1 on [0, 1] (zero velocity and acceleration at both ends). */
const ease = (u: number) => { const x = clamp01(u); return x * x * x * (x * (6 * x - 15) + 10); };
/** Phase folded into [0, 1). */
const wrap = (p: number) => p - Math.floor(p);
/** Phase folded into [−0.5, 0.5). */
const wrapC = (p: number) => p - Math.floor(p + 0.5);
/** Smooth bump of height 1 at 0, zero for |p| ≥ w (p a centred phase). */
const bump = (p: number, w: number) => (Math.abs(p) >= w ? 0 : 0.5 * (1 + Math.cos((Math.PI * p) / w)));

function rotAbout(v: Vec3, axis: Vec3, angle: number): Vec3 {
  const a = unit(axis);
  const s = Math.sin(angle / 2);
  return qrotate([Math.cos(angle / 2), a[0] * s, a[1] * s, a[2] * s], v);
}
const rotX = (v: Vec3, deg: number): Vec3 => qrotate(qaxis(0, deg * DEG), v);
const rotZ = (v: Vec3, deg: number): Vec3 => qrotate(qaxis(2, deg * DEG), v);
const eulerQ = (deg: Vec3): Quat => qeuler([0, 1, 2], [deg[0] * DEG, deg[1] * DEG, deg[2] * DEG]);

function quatFromMatrix(m00: number, m01: number, m02: number, m10: number, m11: number, m12: number, m20: number, m21: number, m22: number): Quat {
  const tr = m00 + m11 + m22;
  let q: Quat;
  if (tr > 0) {
    const s = Math.sqrt(tr + 1) * 2;
    q = [0.25 * s, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s];
  } else if (m00 > m11 && m00 > m22) {
    const s = Math.sqrt(1 + m00 - m11 - m22) * 2;
    q = [(m21 - m12) / s, 0.25 * s, (m01 + m10) / s, (m02 + m20) / s];
  } else if (m11 > m22) {
    const s = Math.sqrt(1 + m11 - m00 - m22) * 2;
    q = [(m02 - m20) / s, (m01 + m10) / s, 0.25 * s, (m12 + m21) / s];
  } else {
    const s = Math.sqrt(1 + m22 - m00 - m11) * 2;
    q = [(m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, 0.25 * s];
  }
  return qnormalize(q);
}

/**
 * The rotation taking the orthonormal pair (u0, h0) onto (u, h): a bone's rest direction and
 * rest hinge axis onto the wanted ones. Used for thighs and upper arms, whose twist is fixed
 * by where the knee or elbow must bend.
 */
function frameRotation(u0: Vec3, h0: Vec3, u: Vec3, h: Vec3): Quat {
  const U0 = unit(u0);
  const H0 = unit(sub(h0, scale(U0, dot(h0, U0))));
  const W0 = cross(U0, H0);
  const U = unit(u);
  const H = unit(sub(h, scale(U, dot(h, U))));
  const W = cross(U, H);
  const m = (i: number, j: number) => U[i]! * U0[j]! + H[i]! * H0[j]! + W[i]! * W0[j]!;
  return quatFromMatrix(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2));
}

/**
 * Euler angles (radians) with R = Rz(c) · Ry(b) · Rx(a), the CMU `XYZ` / `rx ry rz` order
 * (MATH.md §1). At gimbal lock (b = ±90°) c is set to 0.
 */
export function eulerXYZ(q: Readonly<Quat>): Vec3 {
  const [w, x, y, z] = q;
  const r20 = 2 * (x * z - w * y);
  const r21 = 2 * (y * z + w * x);
  const r22 = 1 - 2 * (x * x + y * y);
  const cb = Math.hypot(r21, r22);
  const b = Math.atan2(-r20, cb);
  if (cb < 1e-9) {
    const r01 = 2 * (x * y - w * z);
    const r11 = 1 - 2 * (x * x + z * z);
    return [-r20 > 0 ? Math.atan2(r01, r11) : Math.atan2(-r01, r11), b, 0];
  }
  const r10 = 2 * (x * y + w * z);
  const r00 = 1 - 2 * (y * y + z * z);
  return [Math.atan2(r21, r22), b, Math.atan2(r10, r00)];
}

function nlerpQ(a: Quat, b: Quat, s: number): Quat {
  const sign = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0 ? -1 : 1;
  return qnormalize([lerp(a[0], sign * b[0], s), lerp(a[1], sign * b[1], s), lerp(a[2], sign * b[2], s), lerp(a[3], sign * b[3], s)]);
}

/** Small deterministic PRNG (mulberry32). */
function mulberry32(seed: number): () => number {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

// ───────────────────────── the body-frame description of one frame ─────────────────────────

/** One arm, body frame. */
interface ArmPose {
  /** Upper-arm direction. */
  u: Vec3;
  /** Direction the forearm bends toward (sets the humerus twist). */
  bend: Vec3;
  /** Elbow flexion, degrees (radius rx). */
  elbow: number;
  /** Clavicle ry, rz (degrees). */
  clav: [number, number];
  wrist: number;
  hand: [number, number];
  fingers: number;
  thumb: [number, number];
}

/** One leg, body frame (metres, y above the floor). */
interface LegPose {
  ankle: Vec3;
  /** Foot pitch about x, degrees, + = toes down (used when follow = 0). */
  pitch: number;
  /** Foot rotation about +y, degrees. */
  yaw: number;
  /** 0: foot oriented by pitch/yaw in the body frame; 1: foot at rest on the shank. */
  follow: number;
  /**
   * The root is kept low enough for this leg to reach its ankle target within `slack` metres:
   * 0 for a planted foot, growing smoothly when it lifts, Infinity for a free leg. Smooth slack
   * keeps the root from jumping when a foot lands.
   */
  slack: number;
  /**
   * The foot pivots on the ball (heel rising): the encoder may pitch it further, keeping the
   * ball where it is, until the leg reaches it. That is what a trailing foot does at push-off.
   */
  pivotBall: boolean;
  /** Where the knee points. */
  pole: Vec3;
  toes: number;
}

interface Frame {
  originX: number;
  originZ: number;
  /** Heading about +y, radians. */
  heading: number;
  /** Root position in the body frame: x, height, z (metres). y is the wanted height; the encoder may lower it. */
  root: Vec3;
  /** Pelvis Euler angles (degrees, XYZ) in the body frame. */
  pelvis: Vec3;
  /** lowerback, upperback, thorax, lowerneck, upperneck, head (degrees, XYZ). */
  spine: Vec3[];
  armL: ArmPose;
  armR: ArmPose;
  legL: LegPose;
  legR: LegPose;
}

const mirrorE = (e: Vec3): Vec3 => [e[0], -e[1], -e[2]];

function mirrorArm(a: ArmPose): ArmPose {
  return {
    u: mirrorV(a.u), bend: mirrorV(a.bend), elbow: a.elbow, clav: [-a.clav[0], -a.clav[1]],
    wrist: -a.wrist, hand: [a.hand[0], -a.hand[1]], fingers: a.fingers, thumb: [a.thumb[0], -a.thumb[1]],
  };
}

function mirrorLeg(l: LegPose): LegPose {
  return { ...l, ankle: mirrorV(l.ankle), yaw: -l.yaw, pole: mirrorV(l.pole) };
}

/** The body reflection W on a frame description (heading and origin stay). */
function mirrorFrame(f: Frame): Frame {
  return {
    ...f,
    root: mirrorV(f.root),
    pelvis: mirrorE(f.pelvis),
    spine: f.spine.map(mirrorE),
    armL: mirrorArm(f.armR), armR: mirrorArm(f.armL),
    legL: mirrorLeg(f.legR), legR: mirrorLeg(f.legL),
  };
}

function blendArm(a: ArmPose, b: ArmPose, s: number): ArmPose {
  return {
    u: unit(lerp3(a.u, b.u, s)), bend: unit(lerp3(a.bend, b.bend, s)), elbow: lerp(a.elbow, b.elbow, s),
    clav: [lerp(a.clav[0], b.clav[0], s), lerp(a.clav[1], b.clav[1], s)], wrist: lerp(a.wrist, b.wrist, s),
    hand: [lerp(a.hand[0], b.hand[0], s), lerp(a.hand[1], b.hand[1], s)], fingers: lerp(a.fingers, b.fingers, s),
    thumb: [lerp(a.thumb[0], b.thumb[0], s), lerp(a.thumb[1], b.thumb[1], s)],
  };
}

function blendLeg(a: LegPose, b: LegPose, s: number): LegPose {
  return {
    ankle: lerp3(a.ankle, b.ankle, s), pitch: lerp(a.pitch, b.pitch, s), yaw: lerp(a.yaw, b.yaw, s),
    follow: lerp(a.follow, b.follow, s), slack: Math.min(a.slack, b.slack), pivotBall: a.pivotBall && b.pivotBall,
    pole: unit(lerp3(a.pole, b.pole, s)),
    toes: lerp(a.toes, b.toes, s),
  };
}

/** Linear blend of two descriptions; blend(a, b, s) = blend(b, a, 1 − s), so it commutes with W. */
function blendFrames(a: Frame, b: Frame, s: number): Frame {
  return {
    originX: lerp(a.originX, b.originX, s), originZ: lerp(a.originZ, b.originZ, s), heading: lerp(a.heading, b.heading, s),
    root: lerp3(a.root, b.root, s), pelvis: lerp3(a.pelvis, b.pelvis, s),
    spine: a.spine.map((e, k) => lerp3(e, b.spine[k]!, s)),
    armL: blendArm(a.armL, b.armL, s), armR: blendArm(a.armR, b.armR, s),
    legL: blendLeg(a.legL, b.legL, s), legR: blendLeg(a.legR, b.legR, s),
  };
}

// ───────────────────────── encoder: description → CMU channels ─────────────────────────

const FEMUR_L = synthBone('lfemur');
const TIBIA_L = synthBone('ltibia');
const THIGH = len(FEMUR_L.segment);
const SHANK = len(TIBIA_L.segment);
/** Planted legs are kept at most this extended (knee ≈ 9°), as people walk. */
const REACH = 0.997 * (THIGH + SHANK);
const STAND_HEIGHT = FOOT.ankleHeight - synthBone('lhipjoint').segment[1] - FEMUR_L.segment[1] - TIBIA_L.segment[1];

interface BoneInfo { bone: SynthBone; C: Quat; Cinv: Quat; rest: Vec3; hinge: Vec3 }
function boneInfo(name: string): BoneInfo {
  const bone = synthBone(name);
  const C = eulerQ(bone.axis);
  // The hinge of a one-dof child (knee, elbow) is the child's bone-frame x axis.
  return { bone, C, Cinv: qconj(C), rest: unit(bone.segment), hinge: qrotate(C, [1, 0, 0]) };
}

const SIDES = ['l', 'r'] as const;
const B = Object.fromEntries(SYNTH_BONES.map((b) => [b.name, boneInfo(b.name)])) as Record<string, BoneInfo>;
const SPINE_NAMES = ['lowerback', 'upperback', 'thorax', 'lowerneck', 'upperneck', 'head'];

/** CMU's AMC line order: root, spine, right arm, left arm, right leg, left leg. */
const AMC_ORDER: string[] = [
  ...SPINE_NAMES,
  ...['r', 'l'].flatMap((s) => ['clavicle', 'humerus', 'radius', 'wrist', 'hand', 'fingers', 'thumb'].map((n) => s + n)),
  ...['r', 'l'].flatMap((s) => ['femur', 'tibia', 'foot', 'toes'].map((n) => s + n)),
];

/** Channel layout of one frame: root (6) then every bone's dofs in AMC_ORDER. */
const CHANNEL_OFFSET = new Map<string, number>();
let CHANNELS = 6;
for (const name of AMC_ORDER) { CHANNEL_OFFSET.set(name, CHANNELS); CHANNELS += B[name]!.bone.dof.length; }
const ROTATION_CHANNELS = Array.from({ length: CHANNELS }, (_, k) => k).filter((k) => k >= 3);

/** Writes M = C⁻¹ L C of a bone as its dof angles (degrees). */
function writeBone(out: Float64Array, name: string, L: Quat): void {
  const info = B[name]!;
  const e = eulerXYZ(qmul(qmul(info.Cinv, L), info.C));
  const off = CHANNEL_OFFSET.get(name)!;
  info.bone.dof.forEach((d, k) => { out[off + k] = e[d === 'rx' ? 0 : d === 'ry' ? 1 : 2] / DEG; });
}

/** L of a bone from its dof angles (degrees), as the parser will rebuild it. */
function boneL(name: string, values: number[]): Quat {
  const info = B[name]!;
  const axes = info.bone.dof.map((d) => (d === 'rx' ? 0 : d === 'ry' ? 1 : 2) as 0 | 1 | 2);
  const M = qeuler(axes, values.map((v) => v * DEG));
  return qmul(qmul(info.C, M), info.Cinv);
}

function setDofs(out: Float64Array, name: string, values: number[]): Quat {
  const off = CHANNEL_OFFSET.get(name)!;
  values.forEach((v, k) => { out[off + k] = v; });
  return boneL(name, values);
}

/** Smooth minimum (never above either argument), so the root does not kink when a limit engages. */
const softMin = (a: number, b: number, eps = 0.012) => (a + b - Math.sqrt((a - b) * (a - b) + eps * eps)) / 2;

/** Hip joint centre relative to the root, body frame. */
function hipOffset(side: 'l' | 'r', G_root: Quat): Vec3 {
  return qrotate(G_root, B[`${side}hipjoint`]!.bone.segment);
}

/** The highest root that lets every constrained leg touch its ankle target (within its slack). */
function rootHeightLimit(f: Frame, G_root: Quat): number {
  let best = Infinity;
  for (const side of SIDES) {
    const leg = side === 'l' ? f.legL : f.legR;
    if (!Number.isFinite(leg.slack)) continue;
    const off = hipOffset(side, G_root);
    const h = Math.hypot(leg.ankle[0] - (f.root[0] + off[0]), leg.ankle[2] - (f.root[2] + off[2]));
    const vertical = h < REACH ? Math.sqrt(REACH * REACH - h * h) : 0;
    best = Math.min(best, leg.ankle[1] + vertical - off[1] + leg.slack);
  }
  return best;
}

/** Foot rotation in the body frame from pitch and yaw (degrees). */
const footFlat = (pitch: number, yaw: number): Quat => qmul(qaxis(1, yaw * DEG), qaxis(0, pitch * DEG));

/**
 * For a foot pivoting on its ball: the pitch (≥ the wanted one, smoothly) whose ankle the hip
 * reaches, keeping the ball where it is. A smooth maximum of the wanted pitch and the least
 * pitch that reaches, so the heel rises without a kink in the knee.
 */
function reachOnBall(side: 'l' | 'r', hip: Vec3, leg: LegPose): { ankle: Vec3; pitch: number } {
  const ballVec = side === 'l' ? FOOT.ball : mirrorV(FOOT.ball);
  const contact = add(leg.ankle, qrotate(footFlat(leg.pitch, leg.yaw), ballVec));
  const ankleAt = (p: number) => sub(contact, qrotate(footFlat(p, leg.yaw), ballVec));
  const maxReach = (THIGH + SHANK) * 0.999;
  const far = (p: number) => len(sub(ankleAt(p), hip)) > maxReach;
  let lo = -30;
  let hi = 85;
  let need: number;
  if (!far(lo)) need = lo;
  else if (far(hi)) need = hi;
  else {
    for (let k = 0; k < 40; k++) { const mid = (lo + hi) / 2; if (far(mid)) lo = mid; else hi = mid; }
    need = hi;
  }
  // C¹ maximum: exactly the wanted pitch while the leg reaches with 8° to spare.
  const eps = 8;
  const gap = need - leg.pitch;
  const pitch = Math.min(85, gap <= -eps ? leg.pitch : gap >= eps ? need : leg.pitch + (gap + eps) ** 2 / (4 * eps));
  return { ankle: ankleAt(pitch), pitch };
}

/** Two-bone IK: thigh direction, knee hinge axis and knee flexion reaching `ankle` from `hip`. */
function solveLeg(hip: Vec3, ankle: Vec3, pole: Vec3): { u: Vec3; h: Vec3; knee: number } {
  const d = sub(ankle, hip);
  const c = Math.min(Math.max(len(d), Math.abs(THIGH - SHANK) + 1e-3), (THIGH + SHANK) * 0.99999);
  const ch = unit(d);
  let h = cross(pole, ch);
  if (len(h) < 1e-6) h = cross([0, 0, 1], ch);
  h = unit(h);
  const cosA = (THIGH * THIGH + c * c - SHANK * SHANK) / (2 * THIGH * c);
  const cosG = (THIGH * THIGH + SHANK * SHANK - c * c) / (2 * THIGH * SHANK);
  const alpha = Math.acos(Math.min(1, Math.max(-1, cosA)));
  const knee = Math.PI - Math.acos(Math.min(1, Math.max(-1, cosG)));
  return { u: rotAbout(ch, h, -alpha), h, knee };
}

/** Encodes one frame into `out` (CHANNELS values: ASF units and degrees). */
function encodeFrame(f: Frame, out: Float64Array): void {
  const G_root = eulerQ(f.pelvis);
  const limit = rootHeightLimit(f, G_root);
  const rootY = Number.isFinite(limit) ? softMin(f.root[1], limit) : f.root[1];

  // Root: world position and rotation (heading ∘ pelvis).
  const c = Math.cos(f.heading);
  const s = Math.sin(f.heading);
  out[0] = (f.originX + c * f.root[0] + s * f.root[2]) * UNITS_PER_METRE;
  out[1] = rootY * UNITS_PER_METRE;
  out[2] = (f.originZ - s * f.root[0] + c * f.root[2]) * UNITS_PER_METRE;
  const rootWorld = qmul(qaxis(1, f.heading), G_root);
  const e = eulerXYZ(rootWorld);
  out[3] = e[0] / DEG; out[4] = e[1] / DEG; out[5] = e[2] / DEG;

  // Spine chain (bone axes are zero, so L is the dof rotation itself).
  let G = G_root;
  let G_thorax = G_root;
  SPINE_NAMES.forEach((name, k) => {
    G = qmul(G, setDofs(out, name, f.spine[k]!));
    if (name === 'thorax') G_thorax = G;
  });

  for (const side of SIDES) {
    const arm = side === 'l' ? f.armL : f.armR;
    const G_clav = qmul(G_thorax, setDofs(out, `${side}clavicle`, arm.clav));
    const hum = B[`${side}humerus`]!;
    const G_hum = frameRotation(hum.rest, B[`${side}radius`]!.hinge, arm.u, cross(arm.u, arm.bend));
    writeBone(out, `${side}humerus`, qmul(qconj(G_clav), G_hum));
    setDofs(out, `${side}radius`, [arm.elbow]);
    setDofs(out, `${side}wrist`, [arm.wrist]);
    setDofs(out, `${side}hand`, arm.hand);
    setDofs(out, `${side}fingers`, [arm.fingers]);
    setDofs(out, `${side}thumb`, arm.thumb);

    let leg = side === 'l' ? f.legL : f.legR;
    const hip = add([f.root[0], rootY, f.root[2]], hipOffset(side, G_root));
    if (leg.pivotBall) leg = { ...leg, ...reachOnBall(side, hip, leg) };
    const ik = solveLeg(hip, leg.ankle, leg.pole);
    const fem = B[`${side}femur`]!;
    const G_fem = frameRotation(fem.rest, B[`${side}tibia`]!.hinge, ik.u, ik.h);
    writeBone(out, `${side}femur`, qmul(qconj(G_root), G_fem));
    const G_tib = qmul(G_fem, setDofs(out, `${side}tibia`, [ik.knee / DEG]));
    const flat = footFlat(leg.pitch, leg.yaw);
    const footWanted = leg.follow <= 0 ? flat : leg.follow >= 1 ? G_tib : nlerpQ(flat, G_tib, leg.follow);
    writeBone(out, `${side}foot`, qmul(qconj(G_tib), footWanted));
    // A ball-pivoting foot keeps its toes on the floor however far the heel rises.
    setDofs(out, `${side}toes`, [leg.pivotBall ? -leg.pitch : leg.toes]);
  }
}

// ───────────────────────── building blocks of the motions ─────────────────────────

const RELAXED_HAND = { wrist: 0, hand: [-6, 0] as [number, number], fingers: 12, thumb: [8, 0] as [number, number] };

/** Left arm hanging, swung forward by `swing` degrees about the shoulder's x axis. */
function hangingArm(swing: number, abduct: number, elbow: number): ArmPose {
  const down: Vec3 = [Math.sin(abduct * DEG), -Math.cos(abduct * DEG), 0];
  return {
    u: rotX(down, -swing), bend: rotX(unit([-0.25, 0, 1]), -swing), elbow,
    clav: [0, 0], ...RELAXED_HAND,
  };
}

/** Ankle when the left foot, pitched by `pitch`, pivots on floor contact `contact` (foot vector `local`). */
function ankleOnPivot(contact: Vec3, local: Vec3, pitch: number, yaw = 0): Vec3 {
  return sub(contact, qrotate(qmul(qaxis(1, yaw * DEG), qaxis(0, pitch * DEG)), local));
}

/** Left leg standing flat with the ball of the foot at floor point (x, z). */
function plantedLeg(x: number, z: number, pole: Vec3 = [0.1, 0, 1], yaw = 0): LegPose {
  return { ankle: ankleOnPivot([x, 0, z], FOOT.ball, 0, yaw), pitch: 0, yaw, follow: 0, slack: 0, pivotBall: false, pole: unit(pole), toes: 0 };
}

/** Parameters of one foot in a gait cycle, left-foot convention. */
interface GaitFoot {
  /** Phase of this foot's initial contact. */
  offset: number;
  /** Stance fraction of the cycle. */
  stance: number;
  /** Phase since contact at which the foot is flat. */
  flatAt: number;
  /** Phase since contact at which the heel rises. */
  heelOff: number;
  /** Foot pitch at contact, degrees: < 0 heel first (rolls on the heel), > 0 ball first. */
  contactPitch: number;
  /** Foot pitch at toe-off, degrees. */
  offPitch: number;
  /** Swing clearance, metres. */
  lift: number;
  /** Swing path goes back then forward by about this (marching), metres. */
  loop: number;
  /** x of the ball contact, metres. */
  width: number;
  /** Outward swing (circumduction), metres. */
  circum: number;
  /** z of the ball contact at mid-stance relative to the body, metres. */
  zMid: number;
  pole: Vec3;
  /** Scale of the slack a lifting foot gives the root (the motion's amplitude: no lift, no slack). */
  slackScale: number;
}

/** Stance part of a gait foot: ankle, pitch and toes at phase ψ since contact. */
function gaitStance(p: GaitFoot, stride: number, psi: number): { ankle: Vec3; pitch: number; toes: number; onBall: boolean; slack: number } {
  const ball: Vec3 = [p.width, 0, p.zMid + stride * (p.stance / 2 - psi)];
  if (psi < p.flatAt && p.contactPitch !== 0) {
    const pitch = p.contactPitch * (1 - ease(psi / p.flatAt));
    if (p.contactPitch < 0) {
      const heel = add(sub(ball, FOOT.ball), FOOT.heel);
      return { ankle: ankleOnPivot(heel, FOOT.heel, pitch), pitch, toes: 0, onBall: false, slack: 0 };
    }
    return { ankle: ankleOnPivot(ball, FOOT.ball, pitch), pitch, toes: -pitch, onBall: false, slack: 0 };
  }
  if (psi < p.heelOff) return { ankle: sub(ball, FOOT.ball), pitch: 0, toes: 0, onBall: false, slack: 0 };
  // The heel rises ever faster until the toes leave: the swing takes over that speed.
  const u = (psi - p.heelOff) / (p.stance - p.heelOff);
  const pitch = p.offPitch * u * u;
  // Once the heel is up the leg no longer holds the body's height: its slack grows.
  return { ankle: ankleOnPivot(ball, FOOT.ball, pitch), pitch, toes: -pitch, onBall: p.offPitch > 0, slack: p.slackScale * TOE_OFF_SLACK * ease(u) };
}

/** Slack of a leg at toe-off (metres); it grows through the swing and returns to 0 at contact. */
const TOE_OFF_SLACK = 0.08;

function hermite(p0: number, m0: number, p1: number, m1: number, s: number): number {
  const s2 = s * s;
  const s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
}

/** s²(1 − s)^3.7 peaks at s = 2/5.7 (early swing); this scales its peak to 1. */
const RISE_NORM = 1 / ((2 / 5.7) ** 2 * (3.7 / 5.7) ** 3.7);

/** One gait foot (left convention) at cycle phase φ. */
function gaitLeg(p: GaitFoot, stride: number, phi: number): LegPose {
  const psi = wrap(phi - p.offset);
  if (psi < p.stance) {
    const st = gaitStance(p, stride, psi);
    return { ankle: st.ankle, pitch: st.pitch, yaw: 0, follow: 0, slack: st.slack, pivotBall: st.onBall, pole: p.pole, toes: st.toes };
  }
  // Swing: a Hermite curve leaving toe-off and arriving at the next contact with the stance
  // velocities, so the foot moves without jerks, plus clearance and optional loop/circumduction.
  const dPsi = 1e-4;
  const swing = 1 - p.stance;
  const a0 = gaitStance(p, stride, p.stance).ankle;
  const v0 = scale(sub(a0, gaitStance(p, stride, p.stance - dPsi).ankle), swing / dPsi);
  const a1 = gaitStance(p, stride, 0).ankle;
  const v1 = scale(sub(gaitStance(p, stride, dPsi).ankle, a1), swing / dPsi);
  const s = (psi - p.stance) / swing;
  const hump = Math.sin(Math.PI * s) ** 2;
  // The foot rises early in the swing (knee flexing) and comes down slowly to its contact.
  const rise = RISE_NORM * s * s * (1 - s) ** 3.7;
  const ankle: Vec3 = [
    hermite(a0[0], v0[0], a1[0], v1[0], s) + p.circum * hump,
    hermite(a0[1], v0[1], a1[1], v1[1], s) + p.lift * rise,
    hermite(a0[2], v0[2], a1[2], v1[2], s) - p.loop * Math.sin(TAU * s) * Math.sin(Math.PI * s),
  ];
  const pitchRate = (2 * p.offPitch / (p.stance - p.heelOff)) * swing;
  const pitch = s < 0.8 ? hermite(p.offPitch, pitchRate, p.contactPitch, 0, s / 0.8) : p.contactPitch;
  const toes = -p.offPitch * (1 - ease(s / 0.4));
  const slack = p.slackScale * (TOE_OFF_SLACK * (1 - s) ** 2 + 4 * (s * (1 - s)) ** 2);
  return { ankle, pitch, yaw: 0, follow: 0, slack, pivotBall: false, pole: p.pole, toes };
}

/** The neutral standing frame (symmetric), body frame at the origin. */
function standingFrame(): Frame {
  const arm = hangingArm(3, 7, 12);
  const leg = plantedLeg(0.1, 0.17);
  return {
    originX: 0, originZ: 0, heading: 0,
    root: [0, STAND_HEIGHT + 0.01, 0], pelvis: [2, 0, 0],
    spine: [[3, 0, 0], [1, 0, 0], [0, 0, 0], [-5, 0, 0], [3, 0, 0], [3, 0, 0]],
    armL: arm, armR: mirrorArm(arm), legL: leg, legR: mirrorLeg(leg),
  };
}

// ───────────────────────── the motions ─────────────────────────

interface Plan {
  frameAt(t: number): Frame;
  expected(fps: number, nFrames: number): Omit<SynthExpected, 'speed_mps' | 'headingChange_deg'>;
}

interface Resolved { period: number; amp: number; duration: number }

const noTurns = { palindromeFrames: [] as number[], antiPalindromeFrames: [] as number[], turnReachFrames: 0, mirrorPairs: [] as Array<[number, number]>, segments: [] as Array<{ label: string; from: number; to: number }> };

/** Times as frame positions t·fps (not rounded: a turning point may fall between frames). */
function framesAt(times: number[], fps: number, nFrames: number): number[] {
  return times.map((t) => t * fps).filter((f) => f >= 0 && f <= nFrames - 1);
}

/** Times k·step + first inside [lo, hi]. */
function timesEvery(first: number, step: number, lo: number, hi: number): number[] {
  const out: number[] = [];
  for (let k = Math.ceil((lo - first) / step); first + k * step <= hi + 1e-9; k++) out.push(first + k * step);
  return out;
}

function cyclicExpected(P: number, fps: number, extra: Partial<SynthExpected> = {}) {
  return { ...noTurns, periodFrames: P * fps, halfPeriodFrames: (P * fps) / 2, symmetric: false, cyclic: true, antiPhase: false, ...extra };
}

function still({ period: P, amp }: Resolved): Plan {
  const base = standingFrame();
  return {
    frameAt(t) {
      const b = Math.sin((TAU * t) / P);
      const f = { ...base, spine: base.spine.map((e) => [...e] as Vec3) };
      // Breathing: the chest lifts and the shoulders rise a little; the body sways fore-aft.
      f.spine[1]![0] -= 0.5 * amp * b;
      f.spine[2]![0] -= 0.7 * amp * b;
      f.spine[3]![0] += 0.6 * amp * b;
      f.root = [0, base.root[1] + 0.002 * amp * b, 0.003 * amp * Math.sin(TAU * 0.13 * t)];
      f.armL = { ...base.armL, clav: [0, 0.6 * amp * b] };
      f.armR = mirrorArm(f.armL);
      return f;
    },
    expected: (fps, n) => ({ ...noTurns, periodFrames: P * fps, halfPeriodFrames: (P * fps) / 2, symmetric: true, cyclic: true, antiPhase: false, segments: [{ label: 'still', from: 0, to: n }] }),
  };
}

function jumpingJacks({ period: P, amp, duration }: Resolved): Plan {
  // Every quantity is a function of the folded phase w ∈ [0, ½] (w = 0 closed, ½ open), so it
  // is even about both turning points: the path out is the path back (a palindrome). Ground
  // contact on w < 0.1 and w > 0.4, flight between; the root's height is C¹ across takeoff
  // (a parabola while the legs push, another in the air), like a bouncing body.
  const fold = (phi: number) => { const u = wrap(phi); return u <= 0.5 ? u : 1 - u; };
  const H = 0.1 * amp;
  const k = (4 * H) / 0.3;
  const base = standingFrame();
  return {
    frameAt(t) {
      const w = fold(t / P);
      const ground = w < 0.1 ? w : w > 0.4 ? 0.5 - w : -1;
      const u = (w - 0.1) / 0.3;
      const air = ground < 0 ? 4 * u * (1 - u) : 0;
      const height = ground < 0 ? H * air : 5 * k * (ground * ground - 0.01);
      const g = ease(u) * amp;
      const armUp = 0.5 * (1 - Math.cos(TAU * w)) * amp;
      const theta = 6 + 162 * armUp;
      const arm: ArmPose = {
        u: unit([Math.sin(theta * DEG), -Math.cos(theta * DEG), 0.08]), bend: [0, 0, 1], elbow: 10 + 12 * armUp,
        clav: [0, 16 * armUp], ...RELAXED_HAND, fingers: 8,
      };
      // The heel rises ever faster toward takeoff, so the ankle already moves up when the foot leaves.
      const pitch = 22 * amp * (ground < 0 ? 1 : (ground / 0.1) ** 2);
      const yaw = 12 * g;
      const leg: LegPose = {
        ankle: add(ankleOnPivot([0.085 + 0.23 * g, 0, 0.17], FOOT.ball, pitch, yaw), [0, 0.85 * H * air, 0]),
        pitch, yaw, follow: 0, slack: 0, pivotBall: ground >= 0 && amp > 0, pole: unit([0.3 + 0.5 * g, 0, 1]), toes: -pitch * (1 - air),
      };
      return {
        ...base,
        root: [0, STAND_HEIGHT - 0.005 + height + 0.05 * (pitch / 22), 0],
        pelvis: [2 - 2 * armUp, 0, 0],
        spine: [[3 - 3 * armUp, 0, 0], [1 - 2 * armUp, 0, 0], [-2 * armUp, 0, 0], [-5, 0, 0], [3 + 2 * armUp, 0, 0], [3 + 2 * armUp, 0, 0]],
        armL: arm, armR: mirrorArm(arm), legL: leg, legR: mirrorLeg(leg),
      };
    },
    expected: (fps, n) => {
      const turns = framesAt(timesEvery(0, P / 2, 0, duration), fps, n);
      return { ...cyclicExpected(P, fps), symmetric: true, palindromeFrames: turns, antiPalindromeFrames: turns, turnReachFrames: (P / 2) * fps };
    },
  };
}

interface GaitStyle {
  left: GaitFoot;
  right: GaitFoot; // left convention; mirrored onto the right foot
  /** Metres per cycle. */
  stride: number;
  body(phi: number): Pick<Frame, 'root' | 'pelvis' | 'spine' | 'armL' | 'armR'>;
}

function gaitPlan(style: GaitStyle, P: number, forward: boolean): (t: number) => Frame {
  const v = forward ? style.stride / P : 0;
  return (t) => {
    const phi = t / P;
    return {
      originX: 0, originZ: v * t, heading: 0,
      ...style.body(phi),
      legL: gaitLeg(style.left, style.stride, phi),
      legR: mirrorLeg(gaitLeg(style.right, style.stride, phi)),
    };
  };
}

/** Anti-phase walking body: sided parts of the right are the left's half a cycle earlier, mirrored. */
function walkingStyle(amp: number, stride: number, foot: Partial<GaitFoot>, armSwing: number, bob: number): GaitStyle {
  const left: GaitFoot = {
    offset: 0, stance: 0.62, flatAt: 0.09, heelOff: 0.34, contactPitch: -14 * amp, offPitch: 55 * amp,
    lift: 0.1 * amp, loop: 0, width: 0.085, circum: 0, zMid: 0.05, pole: unit([0.08, 0, 1]), slackScale: amp, ...foot,
  };
  const arm = (phi: number) => {
    const fwd = -Math.cos(TAU * phi); // left arm forward when the left leg is back (φ = ½)
    return hangingArm(4 + armSwing * amp * fwd, 7, 14 + 10 * amp * (1 + fwd) / 2);
  };
  return {
    left, right: { ...left, offset: left.offset + 0.5 }, stride,
    body(phi) {
      const c1 = Math.cos(TAU * phi);
      const sway = Math.sin(TAU * (phi - 0.06));
      const c2 = Math.cos(2 * TAU * (phi - 0.31));
      return {
        root: [0.02 * amp * sway, STAND_HEIGHT - bob * amp + bob * amp * c2, 0],
        pelvis: [3 + 1.2 * amp * c2, -4 * amp * c1, 3 * amp * sway],
        spine: [
          [4, 2.7 * amp * c1, -1.2 * amp * sway], [1, 2.7 * amp * c1, -0.8 * amp * sway], [0, 2.7 * amp * c1, -0.6 * amp * sway],
          [-6, -1.3 * amp * c1, 0.4 * amp * sway], [3, -1.3 * amp * c1, 0.3 * amp * sway], [3, -1.3 * amp * c1, 0.3 * amp * sway],
        ],
        armL: arm(phi), armR: mirrorArm(arm(phi - 0.5)),
      };
    },
  };
}

function antiPhaseExpected(P: number, fps: number) {
  return cyclicExpected(P, fps, { antiPhase: true });
}

function walking({ period: P, amp }: Resolved): Plan {
  const frameAt = gaitPlan(walkingStyle(amp, 1.3 * amp, {}, 17, 0.025), P, true);
  return { frameAt, expected: (fps) => antiPhaseExpected(P, fps) };
}

function walkingInPlace({ period: P, amp }: Resolved): Plan {
  // Marching on the spot: no stride; the foot lands on its ball, peels off heel first and
  // loops back, up and forward, so the cycle is not retraced (no palindrome).
  const style = walkingStyle(amp, 0, {
    stance: 0.56, flatAt: 0.08, heelOff: 0.3, contactPitch: 10 * amp, offPitch: 32 * amp,
    lift: 0.13 * amp, loop: 0.07 * amp, zMid: 0.17,
  }, 14, 0.006);
  return { frameAt: gaitPlan(style, P, false), expected: (fps) => antiPhaseExpected(P, fps) };
}

function limping({ period: P, amp }: Resolved): Plan {
  // The right leg hurts: short stance on it, a stiff knee swung outward (circumduction) with a
  // hip hike, the trunk lurching over it, and the right hand held on the hip. The cycle is
  // neither symmetric nor anti-phase.
  const stride = 1.0 * amp;
  const left: GaitFoot = {
    offset: 0, stance: 0.68, flatAt: 0.09, heelOff: 0.42, contactPitch: -12 * amp, offPitch: 50 * amp,
    lift: 0.09 * amp, loop: 0, width: 0.085, circum: 0, zMid: 0.06, pole: unit([0.08, 0, 1]), slackScale: amp,
  };
  const right: GaitFoot = {
    offset: 0.6, stance: 0.46, flatAt: 0.06, heelOff: 0.3, contactPitch: -4 * amp, offPitch: 24 * amp,
    lift: 0.045 * amp, loop: 0, width: 0.095, circum: 0.08 * amp, zMid: 0.08, pole: unit([0.35, 0, 1]), slackScale: amp,
  };
  const rightSwing = (phi: number) => bump(wrapC(phi - 0.33), 0.3);
  const rightStance = (phi: number) => bump(wrapC(phi - 0.83), 0.25);
  const handOnHip: ArmPose = {
    u: unit([0.5, -0.8, -0.3]), bend: unit([-0.55, -0.15, 0.8]), elbow: 100, clav: [4, 3],
    wrist: 0, hand: [20, 0], fingers: 10, thumb: [10, 0],
  };
  const style: GaitStyle = {
    left, right, stride,
    body(phi) {
      const hike = rightSwing(phi) * amp;
      const lurch = rightStance(phi) * amp;
      const c1 = Math.cos(TAU * phi);
      const fwd = -Math.cos(TAU * (phi - 0.05));
      return {
        root: [
          0.03 * amp * Math.cos(TAU * (phi - 0.34)) - 0.015 * lurch,
          STAND_HEIGHT - 0.005 - amp * (0.045 * bump(wrapC(phi - 0.02), 0.2) + 0.05 * bump(wrapC(phi - 0.57), 0.22)) + 0.015 * hike,
          0,
        ],
        pelvis: [3, -3 * amp * c1, -7 * hike + 2 * lurch],
        spine: [
          [5, 2 * amp * c1, 6 * lurch - 2 * hike], [2, 2 * amp * c1, 4 * lurch], [1, 2 * amp * c1, 3 * lurch],
          [-6, -1.5 * amp * c1, -4 * lurch], [3, -1, -3 * lurch], [4, -1, -2 * lurch],
        ],
        armL: hangingArm(4 + 20 * amp * fwd, 9, 16 + 10 * amp * (1 + fwd) / 2),
        armR: mirrorArm(blendArm(hangingArm(0, 9, 16), handOnHip, Math.min(1, amp))),
      };
    },
  };
  return { frameAt: gaitPlan(style, P, true), expected: (fps) => cyclicExpected(P, fps) };
}

function joggingInPlace({ period: P, amp, duration }: Resolved): Plan {
  // Everything is an even function of the phase about each knee lift (palindrome) and the
  // right side is the left half a cycle later, mirrored (anti-phase): together an
  // anti-palindrome about the moments both feet are down.
  const leg = (phi: number): LegPose => {
    const lift = bump(wrapC(phi), 0.22);
    const support = 7 * amp;
    const pitch = support + 22 * amp * lift;
    const ball: Vec3 = [0.09, 0, 0.16];
    const ankle = add(ankleOnPivot(ball, FOOT.ball, pitch), [0, 0.25 * amp * lift, -0.07 * amp * lift]);
    return { ankle, pitch, yaw: 0, follow: 0, slack: lift, pivotBall: false, pole: unit([0.06, 0, 1]), toes: -support * (1 - lift) };
  };
  const arm = (phi: number): ArmPose => {
    const back = Math.cos(TAU * phi); // left arm back while the left knee is up
    const swing = 8 - 28 * amp * back;
    return { u: rotX(unit([0.12, -1, 0]), -swing), bend: rotX([-0.2, 0, 1], -swing), elbow: 85 + 8 * amp * back, clav: [0, 0], ...RELAXED_HAND, fingers: 30 };
  };
  return {
    frameAt(t) {
      const phi = t / P;
      const c1 = Math.cos(TAU * phi);
      const c2 = Math.cos(2 * TAU * phi);
      return {
        originX: 0, originZ: 0, heading: 0,
        root: [-0.02 * amp * c1, STAND_HEIGHT + 0.02 - 0.04 * amp * (1 + c2) / 2, 0],
        pelvis: [4 + amp * c2, -3 * amp * c1, -2.5 * amp * c1],
        spine: [[5, 1.5 * amp * c1, 1.2 * amp * c1], [2, 1.5 * amp * c1, 0.8 * amp * c1], [1, 1.5 * amp * c1, 0.5 * amp * c1],
          [-6, -1.5 * amp * c1, -0.8 * amp * c1], [3, -1 * amp * c1, -0.5 * amp * c1], [3, -1 * amp * c1, -0.5 * amp * c1]].map((e) => [e[0]!, e[1]!, e[2]!] as Vec3),
        armL: arm(phi), armR: mirrorArm(arm(phi - 0.5)),
        legL: leg(phi), legR: mirrorLeg(leg(phi - 0.5)),
      };
    },
    expected: (fps, n) => ({
      ...antiPhaseExpected(P, fps),
      palindromeFrames: framesAt(timesEvery(0, P / 2, 0, duration), fps, n),
      antiPalindromeFrames: framesAt(timesEvery(P / 4, P / 2, 0, duration), fps, n),
      turnReachFrames: (P / 2) * fps,
    }),
  };
}

function butterfly({ period: P, amp }: Resolved): Plan {
  // Both arms circle together (down, back, up over the head, forward): a symmetric loop that
  // is never retraced. The spine undulates in the sagittal plane only.
  const a = 90 * Math.min(amp, 1);
  const centre = rotZ([0, -1, 0], a);
  const e1 = rotZ([-1, 0, 0], a);
  const e2: Vec3 = [0, 0, -1];
  const base = standingFrame();
  return {
    frameAt(t) {
      const th = (TAU * t) / P;
      const rho = (amp * (68 - 14 * Math.sin(th))) * DEG;
      const around = add(scale(e1, Math.cos(th)), scale(e2, Math.sin(th)));
      const u = unit(add(scale(centre, Math.cos(rho)), scale(around, Math.sin(rho))));
      const arm: ArmPose = {
        u, bend: unit([-1, 0, 0.3]), elbow: 15 + 15 * amp * (1 + Math.sin(th)) / 2,
        clav: [8 * amp * Math.cos(th), 8 * amp * (1 - Math.cos(th)) / 2], ...RELAXED_HAND, fingers: 6,
      };
      const leg = plantedLeg(0.1, 0.17, [0.15, 0, 1]);
      return {
        ...base,
        root: [0, STAND_HEIGHT - 0.01 - 0.035 * amp * (1 + Math.cos(th - 2.5)) / 2, 0.02 * amp * Math.sin(th)],
        pelvis: [2 + 4 * amp * Math.sin(th - 1.2), 0, 0],
        spine: [[4 + 6 * amp * Math.sin(th - 0.6), 0, 0], [1 + 3 * amp * Math.sin(th), 0, 0], [3 * amp * Math.sin(th + 0.4), 0, 0],
          [-5 - 3 * amp * Math.sin(th), 0, 0], [3 - 2 * amp * Math.sin(th), 0, 0], [3 - 2 * amp * Math.sin(th), 0, 0]],
        armL: arm, armR: mirrorArm(arm), legL: leg, legR: mirrorLeg(leg),
      };
    },
    expected: (fps) => cyclicExpected(P, fps, { symmetric: true }),
  };
}

/** Seconds of raising and of lowering the arm around the wave. */
const WAVE_RAISE = 0.9;

function armWave({ period: W, amp, duration }: Resolved): Plan {
  // Built with the LEFT arm waving and mirrored at the end, so the right arm waves. Every
  // quantity is an even function of t − T/2 (the envelope and cos of the wave): the whole clip
  // is a palindrome about its middle, and each turning point of the wave is one too.
  const tc = duration / 2;
  const base = standingFrame();
  const down = hangingArm(3, 7, 12);
  const upU = unit([0.92, 0.3, 0.25]);
  return {
    frameAt(t) {
      const r = ease(Math.min(t, duration - t) / WAVE_RAISE);
      const wave = Math.cos((TAU * (t - tc)) / W) * r;
      const raised: ArmPose = {
        u: rotZ(upU, 6 * amp * wave), bend: unit([-0.15, 1, 0.1]), elbow: 90 - 30 * amp * wave,
        clav: [0, 10], wrist: 0, hand: [5 * amp * wave, 0], fingers: 4, thumb: [6, 0],
      };
      const f = mirrorFrame({
        ...base,
        root: [-0.012 * r, base.root[1], 0],
        spine: [[3, 0, 1.5 * r], [1, 0, 1 * r], [0, -2 * r, 0.5 * r], [-5, 3 * r, -1 * r], [3, 3 * r, -1.5 * r], [3, 2 * r, -1 * r]],
        armL: blendArm(down, raised, r * Math.min(1, amp)),
      });
      return f;
    },
    expected: (fps, n) => {
      // A turning point reverses exactly as far as the envelope stays flat around it.
      const inner = timesEvery(tc, W / 2, WAVE_RAISE + W / 2, duration - WAVE_RAISE - W / 2);
      const turns = framesAt(inner.length > 0 ? inner : [tc], fps, n);
      return {
        ...cyclicExpected(W, fps), cyclic: false,
        palindromeFrames: turns, turnReachFrames: (W / 2) * fps,
        segments: [
          { label: 'raise', from: 0, to: Math.round(WAVE_RAISE * fps) },
          { label: 'wave', from: Math.round(WAVE_RAISE * fps), to: Math.round((duration - WAVE_RAISE) * fps) },
          { label: 'lower', from: Math.round((duration - WAVE_RAISE) * fps), to: n },
        ],
      };
    },
  };
}

/** Timing of the jump turn between the two sets of kicks (seconds). */
const KICK_SHIFT = 0.8;
const KICK_HOP = 0.9;
const KICK_FIXED = 2 * KICK_SHIFT + KICK_HOP;
/** Phase of the kick at its fullest extension. */
const KICK_PEAK = 0.46;

function sideKicks({ period: P, amp, duration }: Resolved): Plan {
  const n = Math.floor((duration - KICK_FIXED) / (2 * P) + 1e-9);
  if (n < 1) throw new Error(`synthesize: side-kicks: duration ${duration} s is too short (needs at least ${(KICK_FIXED + 2 * P).toFixed(2)} s for one kick each side)`);
  const pad = (duration - KICK_FIXED - 2 * n * P) / 2;
  const tKicksL = pad;
  const tShift1 = tKicksL + n * P;
  const tHop = tShift1 + KICK_SHIFT;
  const tb = tHop + KICK_HOP / 2;
  const tShift2 = tHop + KICK_HOP;
  const tKicksR = tShift2 + KICK_SHIFT;
  const tEnd = tKicksR + n * P;

  // Stance A: ready to kick to the left with the left leg; weight on the right leg, head turned
  // toward the target, guard up. Feet are placed symmetrically so blending A with its mirror
  // does not slide them.
  const feetX = 0.14;
  const A: Frame = {
    originX: 0, originZ: 0, heading: 0,
    root: [-0.05 * amp, STAND_HEIGHT - 0.02, -0.17],
    pelvis: [4, 5 * amp, 3 * amp],
    spine: [[5, -3 * amp, -2 * amp], [2, -3 * amp, -1 * amp], [0, -3 * amp, 0], [-4, 10 * amp, 0], [2, 10 * amp, 0], [3, 12 * amp, 0]],
    armL: { u: unit([0.45, -0.7, 0.55]), bend: unit([0, 1, 0.2]), elbow: 105, clav: [5, 3], wrist: 0, hand: [0, 0], fingers: 60, thumb: [20, 0] },
    armR: { u: unit([-0.35, -0.75, 0.5]), bend: unit([0.25, 1, 0.1]), elbow: 125, clav: [-5, -3], wrist: 0, hand: [0, 0], fingers: 60, thumb: [20, 0] },
    legL: plantedLeg(feetX, 0, [0.15, 0, 1]),
    legR: mirrorLeg(plantedLeg(feetX, 0, [0.15, 0, 1])),
  };
  const Astar = mirrorFrame(A);

  const kick = (tau: number): Frame => {
    // chamber c: floor → knee up; extension e: chamber → leg out to the side at hip height.
    const c = ease((tau - 0.08) / 0.22) * (1 - ease((tau - 0.64) / 0.22));
    const e = ease((tau - 0.3) / 0.12) * (1 - ease((tau - 0.5) / 0.14));
    const k = (0.35 * c + 0.65 * e) * amp;
    const f: Frame = {
      ...A,
      root: add(A.root, [-(0.04 * c + 0.03 * e) * amp, -0.01 * k, 0]),
      pelvis: add(A.pelvis, [0, 0, 24 * k]),
      spine: A.spine.map((s, i) => add(s, [0, 0, [-6, -4, -3, -3, -3, -3][i]! * k])),
      armL: blendArm(A.armL, { ...A.armL, u: unit([0.7, -0.55, 0.35]), elbow: 80 }, e * amp),
      armR: blendArm(A.armR, { ...A.armR, u: unit([-0.45, -0.8, 0.3]), elbow: 110 }, e * amp),
    };
    const hip = add(f.root, hipOffset('l', eulerQ(f.pelvis)));
    const floor = A.legL.ankle;
    const chamber = add(hip, [0.3, -0.08, 0.14]);
    const out = add(hip, scale(unit([1, 0.22, 0.04]), 0.97 * (THIGH + SHANK)));
    const target = lerp3(lerp3(floor, chamber, c), out, e);
    f.legL = {
      ankle: lerp3(floor, target, Math.min(1, amp)), pitch: 0, yaw: 0, follow: c,
      slack: c, pivotBall: false, pole: unit(lerp3([0.15, 0, 1], [0, 1, 0.35], c)), toes: 0,
    };
    return f;
  };

  /** s: seconds since the hop began (0 … KICK_HOP = 0.9). */
  const hop = (s: number): Frame => {
    // Symmetric in time about the middle of the hop: crouch, push off, turn in the air, land,
    // crouch, stand. Only the heading (which Ψ removes) runs one way. The push-off is an ease-in
    // whose final speed is the takeoff speed of the flight parabola, so the root moves smoothly.
    const X = blendFrames(A, Astar, 0.5);
    const H = 0.11 * amp;
    const push = 0.12;
    const depth = (H * 4 / 0.3) * push / 2;
    const m = Math.min(s, 0.9 - s);
    const crouch = m < 0.3 - push ? ease(m / (0.3 - push)) : m < 0.3 ? 1 - ((m - (0.3 - push)) / push) ** 2 : 0;
    const heel = m < 0.3 - push ? 0 : m < 0.3 ? ((m - (0.3 - push)) / push) ** 2 : 1;
    const u = (s - 0.3) / 0.3;
    const air = u > 0 && u < 1 ? 4 * u * (1 - u) : 0;
    const contact = add(X.legL.ankle, qrotate(qaxis(1, X.legL.yaw * DEG), FOOT.ball));
    const pitch = 20 * amp * heel;
    const legL: LegPose = {
      ...X.legL, pitch, ankle: add(ankleOnPivot(contact, FOOT.ball, pitch, X.legL.yaw), [0, 0.9 * H * air, 0]),
      slack: 0, pivotBall: air === 0 && amp > 0, toes: -pitch * (1 - air),
    };
    return {
      ...X,
      heading: Math.PI * ease(u),
      root: add(X.root, [0, -depth * crouch + H * air, 0]),
      pelvis: add(X.pelvis, [8 * crouch * amp, 0, 0]),
      spine: X.spine.map((e, i) => add(e, [i < 3 ? 6 * crouch * amp : -5 * crouch * amp, 0, 0])),
      legL, legR: mirrorLeg(legL),
    };
  };

  return {
    frameAt(t) {
      if (t < tKicksL) return A;
      if (t < tShift1) return kick((t - tKicksL) / P - Math.floor((t - tKicksL) / P));
      if (t < tHop) return blendFrames(A, Astar, ease((t - tShift1) / KICK_SHIFT) / 2);
      if (t < tShift2) return hop(t - tHop);
      const turned = (f: Frame): Frame => ({ ...f, heading: Math.PI });
      if (t < tKicksR) return turned(blendFrames(A, Astar, 0.5 + ease((t - tShift2) / KICK_SHIFT) / 2));
      if (t < tEnd) return turned(mirrorFrame(kick((t - tKicksR) / P - Math.floor((t - tKicksR) / P))));
      return turned(Astar);
    },
    expected: (fps, nFrames) => {
      const fr = (t: number) => Math.min(nFrames, Math.max(0, Math.round(t * fps)));
      const pairs: Array<[number, number]> = [];
      for (let j = 0; j < n; j++) pairs.push([fr(tKicksL + (j + KICK_PEAK) * P), fr(tKicksR + (j + KICK_PEAK) * P)]);
      return {
        ...cyclicExpected(P, fps), cyclic: false,
        antiPalindromeFrames: [tb * fps], turnReachFrames: (KICK_SHIFT + KICK_HOP / 2) * fps,
        mirrorPairs: pairs,
        segments: [
          { label: 'kicks-left', from: fr(tKicksL), to: fr(tShift1) },
          { label: 'turn', from: fr(tShift1), to: fr(tKicksR) },
          { label: 'kicks-right', from: fr(tKicksR), to: fr(tEnd) },
        ],
      };
    },
  };
}

const BUILDERS: Record<SynthMotionName, (r: Resolved) => Plan> = {
  'still': still,
  'jumping-jacks': jumpingJacks,
  'walking': walking,
  'walking-in-place': walkingInPlace,
  'jogging-in-place': joggingInPlace,
  'limping': limping,
  'side-kicks': sideKicks,
  'butterfly': butterfly,
  'arm-wave': armWave,
  'walking-turns': (r) => walkingWithTurns(walking(r), r),
};

// ───────────────────────── noise and text ─────────────────────────

/**
 * Smooth noise per channel: a few sinusoids of random frequency (0.25–3 Hz) and phase. A
 * function of time, not of the frame index, so changing fps resamples the same motion.
 */
function makeNoise(seed: number, sigma: number): (channel: number, t: number) => number {
  const K = 6;
  const rand = mulberry32(seed);
  const a = sigma * Math.sqrt(2 / K);
  const freq = new Float64Array(CHANNELS * K);
  const phase = new Float64Array(CHANNELS * K);
  for (let i = 0; i < CHANNELS * K; i++) {
    freq[i] = TAU * Math.exp(Math.log(0.25) + rand() * Math.log(3 / 0.25));
    phase[i] = TAU * rand();
  }
  return (ch, t) => {
    let v = 0;
    for (let k = 0; k < K; k++) v += Math.sin(freq[ch * K + k]! * t + phase[ch * K + k]!);
    return a * v;
  };
}

const fmt = (x: number) => {
  const r = Number(x.toPrecision(6));
  return Object.is(r, -0) ? '0' : String(r);
};

function check(name: string, v: number | undefined, def: number, lo: number, hi: number, loOpen = false): number {
  const x = v ?? def;
  if (!Number.isFinite(x) || (loOpen ? x <= lo : x < lo) || x > hi) {
    throw new Error(`synthesize: ${name} must be a number in ${loOpen ? '(' : '['}${lo}, ${hi}], got ${v}`);
  }
  return x;
}

export const SYNTH_MOTION_NAMES: readonly SynthMotionName[] = SYNTH_MOTIONS.map((m) => m.name);

/**
 * ASF + AMC text of a named motion. Deterministic for a given seed; the seed only changes the
 * noise, never the ground truth in `meta.expected`.
 */
export function synthesize(name: string, params: SynthParams = {}): SynthResult {
  const info = SYNTH_MOTIONS.find((m) => m.name === name);
  if (!info) throw new Error(`synthesize: unknown motion "${name}" (known: ${SYNTH_MOTION_NAMES.join(', ')})`);
  const period = check('period', params.period, info.defaultPeriod, 0.05, 60, true);
  const amp = check('amplitude', params.amplitude, 1, 0, 1.5);
  const duration = check('duration', params.duration, info.defaultDuration, 0, 600, true);
  const fps = check('fps', params.fps, 120, 0, 1000, true);
  const noise = check('noise', params.noise, 0.3, 0, 30);
  const seed = Math.floor(check('seed', params.seed, 1, -(2 ** 31), 2 ** 32));
  if (name === 'arm-wave' && duration < 2 * WAVE_RAISE + period) {
    throw new Error(`synthesize: arm-wave needs a duration of at least ${(2 * WAVE_RAISE + period).toFixed(2)} s (raise, one wave, lower)`);
  }
  const nFrames = Math.max(1, Math.round(duration * fps));
  const plan = BUILDERS[info.name]({ period, amp, duration });
  const noiseAt = makeNoise(seed, noise);

  const values = new Float64Array(CHANNELS);
  const lines: string[] = ['#!OML:ASF synth', ':FULLY-SPECIFIED', ':DEGREES'];
  let x0 = 0, z0 = 0, x1 = 0, z1 = 0;
  let heading0 = 0, heading1 = 0;
  for (let i = 0; i < nFrames; i++) {
    const t = i / fps;
    const frame = plan.frameAt(t);
    encodeFrame(frame, values);
    if (noise > 0) for (const ch of ROTATION_CHANNELS) values[ch] = values[ch]! + noiseAt(ch, t);
    const x = values[0]! / UNITS_PER_METRE;
    const z = values[2]! / UNITS_PER_METRE;
    if (i === 0) { x0 = x; z0 = z; heading0 = frame.heading; }
    x1 = x; z1 = z; heading1 = frame.heading;
    lines.push(String(i + 1));
    lines.push(`root ${fmt(values[0]!)} ${fmt(values[1]!)} ${fmt(values[2]!)} ${fmt(values[3]!)} ${fmt(values[4]!)} ${fmt(values[5]!)}`);
    for (const bone of AMC_ORDER) {
      const off = CHANNEL_OFFSET.get(bone)!;
      let line = bone;
      for (let k = 0; k < B[bone]!.bone.dof.length; k++) line += ` ${fmt(values[off + k]!)}`;
      lines.push(line);
    }
  }
  const elapsed = (nFrames - 1) / fps;
  return {
    name: info.name,
    asf: synthSkeletonAsf(),
    amc: lines.join('\n') + '\n',
    fps,
    nFrames,
    meta: {
      title: info.title, period_s: period, motif: info.motif, duration_s: duration, amplitude: amp, noise_deg: noise, seed,
      expected: {
        ...plan.expected(fps, nFrames),
        speed_mps: elapsed > 0 ? Math.hypot(x1 - x0, z1 - z0) / elapsed : 0,
        headingChange_deg: (heading1 - heading0) / DEG,
      },
    },
  };
}
