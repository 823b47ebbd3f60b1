/**
 * Joint names: the thesis's 15-link model, BVH releases mapped onto it, and left/right twins
 * found by name (docs/conventions.md §2, §3).
 */
import type { Side } from './types';

/** The thesis's model, in the order used by the reference vectors. */
export const THESIS_JOINTS = [
  'root', 'lowerback', 'upperback', 'thorax', 'lowerneck', 'upperneck', 'head',
  'lfemur', 'ltibia', 'lhumerus', 'lradius', 'rfemur', 'rtibia', 'rhumerus', 'rradius',
] as const;

/** All CMU ASF bone names, so an ASF or IMUSim BVH maps onto itself. */
export const CMU_BONES = [
  'root', 'lhipjoint', 'lfemur', 'ltibia', 'lfoot', 'ltoes', 'rhipjoint', 'rfemur', 'rtibia', 'rfoot', 'rtoes',
  'lowerback', 'upperback', 'thorax', 'lowerneck', 'upperneck', 'head',
  'lclavicle', 'lhumerus', 'lradius', 'lwrist', 'lhand', 'lfingers', 'lthumb',
  'rclavicle', 'rhumerus', 'rradius', 'rwrist', 'rhand', 'rfingers', 'rthumb',
];

/** cgspeed "Hips" release. */
const CGSPEED: Record<string, string> = {
  Hips: 'root', LowerBack: 'lowerback', Spine: 'upperback', Spine1: 'thorax', Neck: 'lowerneck',
  Neck1: 'upperneck', Head: 'head',
  LeftUpLeg: 'lfemur', LeftLeg: 'ltibia', LeftFoot: 'lfoot', LeftToeBase: 'ltoes', LHipJoint: 'lhipjoint',
  LeftShoulder: 'lclavicle', LeftArm: 'lhumerus', LeftForeArm: 'lradius', LeftHand: 'lwrist',
  LeftFingerBase: 'lhand', LeftHandIndex1: 'lfingers', LThumb: 'lthumb',
  RightUpLeg: 'rfemur', RightLeg: 'rtibia', RightFoot: 'rfoot', RightToeBase: 'rtoes', RHipJoint: 'rhipjoint',
  RightShoulder: 'rclavicle', RightArm: 'rhumerus', RightForeArm: 'rradius', RightHand: 'rwrist',
  RightFingerBase: 'rhand', RightHandIndex1: 'rfingers', RThumb: 'rthumb',
};

/** Daz-friendly "hip" release: 13 of the model's joints (no thorax, no upperneck). */
const DAZ: Record<string, string> = {
  hip: 'root', abdomen: 'lowerback', chest: 'upperback', neck: 'lowerneck', head: 'head',
  lThigh: 'lfemur', lShin: 'ltibia', lFoot: 'lfoot', lShldr: 'lhumerus', lForeArm: 'lradius', lHand: 'lwrist', lCollar: 'lclavicle',
  rThigh: 'rfemur', rShin: 'rtibia', rFoot: 'rfoot', rShldr: 'rhumerus', rForeArm: 'rradius', rHand: 'rwrist', rCollar: 'rclavicle',
};

/**
 * cgspeed's 3ds Max-friendly release: joints named after where they sit (LeftHip, LeftKnee …),
 * so `LeftShoulder` is the upper arm here, while in the "Hips" release it is the clavicle.
 */
const MAX3DS: Record<string, string> = {
  Hips: 'root', lowerback: 'lowerback', Chest: 'upperback', Chest2: 'thorax', lowerneck: 'lowerneck', Neck: 'upperneck', Head: 'head',
  LHipJoint: 'lhipjoint', LeftHip: 'lfemur', LeftKnee: 'ltibia', LeftAnkle: 'lfoot', LeftToe: 'ltoes',
  LeftCollar: 'lclavicle', LeftShoulder: 'lhumerus', LeftElbow: 'lradius', LeftWrist: 'lwrist', lhand: 'lhand', LFingers: 'lfingers', LThumb: 'lthumb',
  RHipJoint: 'rhipjoint', RightHip: 'rfemur', RightKnee: 'rtibia', RightAnkle: 'rfoot', RightToe: 'rtoes',
  RightCollar: 'rclavicle', RightShoulder: 'rhumerus', RightElbow: 'rradius', RightWrist: 'rwrist', rhand: 'rhand', RFingers: 'rfingers', RThumb: 'rthumb',
};

/**
 * The release a file's joint names come from: the same name means different bones in
 * different releases, so the whole list decides.
 */
function releaseOf(names: readonly string[]): Record<string, string> {
  if (names.includes('LeftCollar') || names.includes('LeftHip')) return MAX3DS;
  if (names.includes('lThigh') || names.includes('hip')) return DAZ;
  return CGSPEED;
}

/**
 * Canonical (CMU ASF) names for a file's joints, or null for those the model does not know.
 * The first joint is the root, whatever it is called.
 */
export function canonicalNames(names: readonly string[]): (string | null)[] {
  const release = releaseOf(names);
  return names.map((name, i) => {
    if (i === 0) return 'root';
    return release[name] ?? (CMU_BONES.includes(name) ? name : null);
  });
}

const SIDE_PATTERNS: Array<{ re: RegExp; side: Side; swap: (m: RegExpExecArray, s: string) => string }> = [
  { re: /^Left(.+)$/, side: 'left', swap: (m) => `Right${m[1]}` },
  { re: /^Right(.+)$/, side: 'right', swap: (m) => `Left${m[1]}` },
  { re: /^left(.+)$/, side: 'left', swap: (m) => `right${m[1]}` },
  { re: /^right(.+)$/, side: 'right', swap: (m) => `left${m[1]}` },
  { re: /^L_(.+)$/, side: 'left', swap: (m) => `R_${m[1]}` },
  { re: /^R_(.+)$/, side: 'right', swap: (m) => `L_${m[1]}` },
  { re: /^l_(.+)$/, side: 'left', swap: (m) => `r_${m[1]}` },
  { re: /^r_(.+)$/, side: 'right', swap: (m) => `l_${m[1]}` },
  { re: /^(.+)_L$/, side: 'left', swap: (m) => `${m[1]}_R` },
  { re: /^(.+)_R$/, side: 'right', swap: (m) => `${m[1]}_L` },
  { re: /^(.+)Left$/, side: 'left', swap: (m) => `${m[1]}Right` },
  { re: /^(.+)Right$/, side: 'right', swap: (m) => `${m[1]}Left` },
  { re: /^L(.+)$/, side: 'left', swap: (m) => `R${m[1]}` },
  { re: /^R(.+)$/, side: 'right', swap: (m) => `L${m[1]}` },
  { re: /^l(.+)$/, side: 'left', swap: (m) => `r${m[1]}` },
  { re: /^r(.+)$/, side: 'right', swap: (m) => `l${m[1]}` },
];

/**
 * Pairs left and right twins by name: a joint is sided only when its twin exists (so
 * `lowerback` stays axial, `lfemur` pairs with `rfemur`). Returns twin indices and sides.
 */
export function findTwins(names: readonly string[]): { twin: Int32Array; side: Side[] } {
  const index = new Map(names.map((n, i) => [n, i] as const));
  const twin = new Int32Array(names.length);
  const side: Side[] = [];
  names.forEach((name, i) => {
    twin[i] = i;
    side.push('axial');
    for (const p of SIDE_PATTERNS) {
      const m = p.re.exec(name);
      if (!m) continue;
      const j = index.get(p.swap(m, name));
      if (j !== undefined && j !== i) { twin[i] = j; side[i] = p.side; break; }
    }
  });
  return { twin, side };
}
