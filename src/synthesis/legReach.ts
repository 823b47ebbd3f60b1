/**
 * Holding a second planted foot while a transition blends (docs/synthesis.md §5.2): the root
 * can keep only one foot where it stands, so the other leg is bent to reach its foothold — a
 * two-bone solve on thigh and shin (the hip stays, the knee bends in the leg's own plane, then
 * the leg swings about the hip onto the target) with the foot's orientation in the world kept,
 * so the whole foot moves with its ankle.
 */
import type { Clip } from '../mocap/types';
import { qconj, qmul, qnormalize, qrotate, readQuat, writeQuat, type Quat, type Vec3 } from '../mocap/quat';

/** The joints of one leg: `upper` turns the knee about the hip, `lower` the ankle about the knee, `feet` hang below it. */
export interface Leg {
  upper: number;
  lower: number;
  /** The joints whose parent is `lower` (their world rotation is kept). */
  feet: number[];
  /** Joints whose positions are the hip, the knee and the ankle (by the clip's segment convention). */
  hip: number;
  knee: number;
  ankle: number;
}

/** The two legs (left, right) of a clip, or null for a side without thigh and shin. */
export function legsOf(clip: Clip): [Leg | null, Leg | null] {
  const find = (name: string) => clip.joints.findIndex((j) => j.canonical === name);
  return (['l', 'r'] as const).map((side) => {
    const upper = find(`${side}femur`);
    const lower = find(`${side}tibia`);
    if (upper < 0 || lower < 0 || clip.joints[lower]!.parent !== upper) return null;
    const feet = clip.joints.flatMap((j, i) => (j.parent === lower ? [i] : []));
    // ASF ('self'): a bone's rotation turns its own segment, so the thigh joint's position is the knee.
    // BVH ('parent'): a joint sits at its offset, turned by its parent: the thigh joint is the hip.
    if (clip.segmentConvention === 'self') return { upper, lower, feet, hip: clip.joints[upper]!.parent, knee: upper, ankle: lower };
    if (feet.length === 0) return null;
    return { upper, lower, feet, hip: upper, knee: lower, ankle: feet[0]! };
  }) as [Leg | null, Leg | null];
}

/** World rotations of every joint of one frame's local rotations (joints × 4 each). */
export function worldRotations(clip: Clip, rotations: ArrayLike<number>): Quat[] {
  const G: Quat[] = new Array(clip.joints.length);
  clip.joints.forEach((j, i) => {
    const L = readQuat(rotations, i * 4);
    G[i] = j.parent < 0 ? L : qmul(G[j.parent]!, L);
  });
  return G;
}

const sub = (a: Vec3, b: Vec3): Vec3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a: Vec3, b: Vec3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a: Vec3, b: Vec3): Vec3 => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const len = (a: Vec3) => Math.hypot(a[0], a[1], a[2]);

/** The rotation about unit axis n by angle φ. */
function about(n: Vec3, phi: number): Quat {
  const s = Math.sin(phi / 2);
  return [Math.cos(phi / 2), n[0] * s, n[1] * s, n[2] * s];
}

/** An angle in (−π, π]. */
const wrap = (a: number) => a - 2 * Math.PI * Math.ceil((a - Math.PI) / (2 * Math.PI));

/** The shortest rotation taking direction u to direction v. */
function between(u: Vec3, v: Vec3): Quat {
  const a = len(u), b = len(v);
  if (a < 1e-12 || b < 1e-12) return [1, 0, 0, 0];
  const c = cross(u, v);
  const w = a * b + dot(u, v);
  if (w < 1e-9 * a * b) return [1, 0, 0, 0]; // opposite: no leg folds back on itself in a frame
  return qnormalize([w, c[0], c[1], c[2]]);
}

/**
 * The hip-to-ankle length a leg of thigh a and shin b is bent to for a wish of `wanted`: as
 * wished, but short of full stretch, which it nears along a smooth curve (at full stretch the
 * knee angle changes without bound for a millimetre of reach, and a foot held just out of reach
 * would snap the knee straight).
 */
export function reachable(wanted: number, a: number, b: number): number {
  const full = a + b;
  const soft = 0.95 * full;
  const most = 0.995 * full;
  const c = wanted <= soft ? wanted : soft + (most - soft) * (1 - Math.exp(-(wanted - soft) / (most - soft)));
  return Math.max(Math.abs(a - b) + 1e-6, c);
}

/**
 * Bends `leg` so that its ankle moves by `shift` (metres, world), the hip staying where it is
 * and the foot keeping its world orientation; rewrites the leg's local rotations in `rotations`.
 * `positions` are the frame's joint positions (metres). A target out of the leg's reach is
 * approached as far as the leg goes.
 */
export function reachWithLeg(clip: Clip, leg: Leg, rotations: Float64Array, positions: ArrayLike<number>, shift: Vec3): void {
  const at = (j: number): Vec3 => [positions[3 * j]!, positions[3 * j + 1]!, positions[3 * j + 2]!];
  const H = at(leg.hip), K = at(leg.knee), A = at(leg.ankle);
  const T: Vec3 = [A[0] + shift[0], A[1] + shift[1], A[2] + shift[2]];
  const a = len(sub(K, H)), b = len(sub(A, K));
  // Measured from the leg's own stretch, so that no shift leaves the pose as it is.
  const now = len(sub(A, H));
  const c = Math.min(a + b - 1e-6, now + reachable(len(sub(T, H)), a, b) - reachable(now, a, b));
  const G = worldRotations(clip, rotations);
  // Knee: turn the shin about the knee's hinge (normal to the leg's plane) to the length c. A leg
  // all but straight has no plane of its own, so the hinge leans toward the one across the
  // body's facing with the knee forward, as knees bend; where either way reaches alike, the knee
  // goes forward (a guess could flip from frame to frame).
  const forward = qrotate(G[clip.joints.findIndex((j) => j.parent < 0)]!, [0, 0, 1]);
  const plane = cross(sub(K, H), sub(A, K));
  const natural = cross(forward, sub(A, H));
  const lean = (0.05 * a * b) / Math.max(1e-12, len(natural));
  const n: Vec3 = [plane[0] + lean * natural[0], plane[1] + lean * natural[1], plane[2] + lean * natural[2]];
  let bend: Quat = [1, 0, 0, 0];
  if (len(n) > 1e-12) {
    // Turning the shin v by φ about the unit hinge: |u + v∥ + cos φ v⊥ + sin φ (n × v)|² = c²,
    // that is α cos φ + β sin φ = γ, solved exactly; of its two roots, the nearer to the pose.
    const axis: Vec3 = [n[0] / len(n), n[1] / len(n), n[2] / len(n)];
    const u = sub(K, H), v = sub(A, K);
    const along: Vec3 = [axis[0] * dot(axis, v), axis[1] * dot(axis, v), axis[2] * dot(axis, v)];
    const across = sub(v, along);
    const w = cross(axis, v);
    const alpha = 2 * dot(u, across), beta = 2 * dot(u, w);
    const ua: Vec3 = [u[0] + along[0], u[1] + along[1], u[2] + along[2]];
    const gamma = c * c - dot(ua, ua) - dot(across, across);
    const r = Math.hypot(alpha, beta);
    if (r > 1e-12) {
      const psi = Math.atan2(beta, alpha);
      const d = Math.acos(Math.max(-1, Math.min(1, gamma / r)));
      const roots = [wrap(psi + d), wrap(psi - d)];
      const shin = roots.map((phi) => qrotate(about(axis, phi), v));
      const pick = Math.abs(Math.abs(roots[0]!) - Math.abs(roots[1]!)) < 0.1
        ? (dot(shin[0]!, forward) <= dot(shin[1]!, forward) ? 0 : 1)
        : Math.abs(roots[0]!) < Math.abs(roots[1]!) ? 0 : 1;
      bend = about(axis, roots[pick]!);
    }
  }
  const bent = qrotate(bend, sub(A, K));
  const swing = between([K[0] - H[0] + bent[0], K[1] - H[1] + bent[1], K[2] - H[2] + bent[2]], sub(T, H));
  const gUpper = qmul(swing, G[leg.upper]!);
  const gLower = qmul(qmul(swing, bend), G[leg.lower]!);
  const parent = clip.joints[leg.upper]!.parent;
  writeQuat(rotations, leg.upper * 4, parent < 0 ? gUpper : qmul(qconj(G[parent]!), gUpper));
  writeQuat(rotations, leg.lower * 4, qmul(qconj(gUpper), gLower));
  for (const f of leg.feet) writeQuat(rotations, f * 4, qmul(qconj(gLower), G[f]!));
}
