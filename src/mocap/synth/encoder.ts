/**
 * The encoder: a body-frame description (body.ts) → the CMU channels of one AMC frame. Two-bone
 * leg IK keeps planted feet where they are, the root is kept low enough for planted feet to be
 * reached, and each bone's rotation L becomes M = C⁻¹ L C and then the Euler angles of its dofs
 * (docs/conventions.md §1). Every step commutes with the body reflection W (§3), which is
 * what makes the motions' ground truth exact.
 */
import { qaxis, qconj, qeuler, qmul, qnormalize, qrotate, type Quat, type Vec3 } from '../quat';
import { DEG } from '../../lib/constants';
import { add, cross, dot, eulerQ, len, mirrorV, nlerpQ, rotAbout, scale, sub, unit } from './math';
import { FOOT, SHANK, SYNTH_BONES, THIGH, UNITS_PER_METRE, synthBone, textNumber, type SynthBone } from './skeleton';
import type { BodyFrame, LegPose } from './body';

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
 * (docs/conventions.md §1). At gimbal lock (b = ±90°) c is set to 0.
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

/** Planted legs are kept at most this extended (knee ≈ 9°), as people walk. */
const REACH = 0.997 * (THIGH + SHANK);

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
/** Channels of one frame. */
export const CHANNELS = AMC_ORDER.reduce((k, name) => { CHANNEL_OFFSET.set(name, k); return k + B[name]!.bone.dof.length; }, 6);
export const ROTATION_CHANNELS = Array.from({ length: CHANNELS }, (_, k) => k).filter((k) => k >= 3);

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
export function hipOffset(side: 'l' | 'r', G_root: Quat): Vec3 {
  return qrotate(G_root, B[`${side}hipjoint`]!.bone.segment);
}

/** The highest root that lets every constrained leg touch its ankle target (within its slack). */
function rootHeightLimit(f: BodyFrame, G_root: Quat): number {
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
export function solveLeg(hip: Vec3, ankle: Vec3, pole: Vec3): { u: Vec3; h: Vec3; knee: number } {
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
export function encodeFrame(f: BodyFrame, out: Float64Array): void {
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

/** One frame's channels as AMC lines (after its frame number): the root, then every bone in AMC order. */
export function amcFrameLines(values: Float64Array, lines: string[]): void {
  lines.push(`root ${textNumber(values[0]!)} ${textNumber(values[1]!)} ${textNumber(values[2]!)} ${textNumber(values[3]!)} ${textNumber(values[4]!)} ${textNumber(values[5]!)}`);
  for (const bone of AMC_ORDER) {
    const off = CHANNEL_OFFSET.get(bone)!;
    let line = bone;
    for (let k = 0; k < B[bone]!.bone.dof.length; k++) line += ` ${textNumber(values[off + k]!)}`;
    lines.push(line);
  }
}
