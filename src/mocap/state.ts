/**
 * The body state Ψ (docs/conventions.md §2): the chosen joints' quaternions with the extrinsic part
 * (heading and horizontal position) removed, and its mirror W Ψ (§3).
 */
import type { Clip, Side } from './types';
import { THESIS_JOINTS } from './names';
import { qconj, qhemisphere, qmul, readQuat, twistAboutY, twistAngle, writeQuat, type Quat } from './quat';

export interface BodyModel {
  /** Canonical joint names (CMU bone names), in state order. */
  joints: string[];
  /** Relative weights, same order; equal by default. */
  weights?: number[];
}

export const THESIS_MODEL: BodyModel = { joints: [...THESIS_JOINTS] };

export interface BodyState {
  name: string;
  fps: number;
  nFrames: number;
  /** Joints actually present in the clip, in state order. */
  joints: string[];
  /** Normalised weights (sum 1), per joint. */
  weights: Float64Array;
  /** Index of each joint's mirror twin inside `joints`. */
  twin: Int32Array;
  side: Side[];
  /** nFrames × joints × 4: Ψ, hemisphere w ≥ 0, heading removed from the root. */
  psi: Float64Array;
  /** Root heading about +y, radians, per frame (unwrapped). */
  heading: Float64Array;
  /** Horizontal root position (x, z) in metres, per frame. */
  rootXZ: Float64Array;
  /** Root height in metres, per frame. */
  rootY: Float64Array;
  /** Joints of the model that the clip lacks (e.g. Daz BVH: thorax, upperneck). */
  missing: string[];
}

/**
 * Computes Ψ for a clip. Joints of the model missing from the clip are skipped (and listed),
 * the weights running over those present.
 */
export function bodyState(clip: Clip, model: BodyModel = THESIS_MODEL): BodyState {
  const byCanonical = new Map<string, number>();
  clip.joints.forEach((j, i) => { if (j.canonical && !byCanonical.has(j.canonical)) byCanonical.set(j.canonical, i); });
  const present: number[] = [];
  const names: string[] = [];
  const weightsRaw: number[] = [];
  const missing: string[] = [];
  model.joints.forEach((name, k) => {
    const idx = byCanonical.get(name);
    if (idx === undefined) { missing.push(name); return; }
    present.push(idx);
    names.push(name);
    weightsRaw.push(model.weights?.[k] ?? 1);
  });
  if (present.length === 0) throw new Error(`${clip.name}: none of the model's joints (${model.joints.join(', ')}) are in the clip`);
  const rootIdx = 0;
  if (names[0] !== 'root' && names.includes('root')) throw new Error('the root must come first in the model');
  const total = weightsRaw.reduce((a, b) => a + b, 0);
  if (!(total > 0)) throw new Error('joint weights must sum to a positive number');
  const weights = Float64Array.from(weightsRaw, (w) => w / total);

  // Twins inside the selection, by canonical name.
  const J = present.length;
  const twin = new Int32Array(J);
  const side: Side[] = [];
  for (let k = 0; k < J; k++) {
    const joint = clip.joints[present[k]!]!;
    const twinName = clip.joints[joint.twin]!.canonical;
    const t = twinName === null ? -1 : names.indexOf(twinName);
    if (t < 0 && joint.twin !== present[k]) {
      throw new Error(`${clip.name}: joint "${names[k]}" is in the model but its mirror twin "${twinName ?? clip.joints[joint.twin]!.name}" is not`);
    }
    twin[k] = t < 0 ? k : t;
    side.push(t < 0 || t === k ? 'axial' : joint.side);
  }

  const N = clip.nFrames;
  const nj = clip.joints.length;
  const psi = new Float64Array(N * J * 4);
  const heading = new Float64Array(N);
  const rootXZ = new Float64Array(N * 2);
  const rootY = new Float64Array(N);
  let lastTwist: Quat = [1, 0, 0, 0];
  let lastAngle = 0;
  const hasRoot = names[0] === 'root';
  for (let f = 0; f < N; f++) {
    const qRoot = readQuat(clip.rotations, (f * nj + rootIdx) * 4);
    const t = twistAboutY(qRoot) ?? lastTwist;
    lastTwist = t;
    // unwrap heading so it is continuous over the clip
    let a = twistAngle(t);
    if (f > 0) a = lastAngle + wrapPi(a - lastAngle);
    heading[f] = a;
    lastAngle = a;
    rootXZ[f * 2] = clip.rootPosition[f * 3]! * clip.metresPerUnit;
    rootXZ[f * 2 + 1] = clip.rootPosition[f * 3 + 2]! * clip.metresPerUnit;
    rootY[f] = clip.rootPosition[f * 3 + 1]! * clip.metresPerUnit;
    for (let k = 0; k < J; k++) {
      let q = readQuat(clip.rotations, (f * nj + present[k]!) * 4);
      if (k === 0 && hasRoot) q = qmul(qconj(t), q);
      writeQuat(psi, (f * J + k) * 4, qhemisphere(q));
    }
  }
  return { name: clip.name, fps: clip.fps, nFrames: N, joints: names, weights, twin, side, psi, heading, rootXZ, rootY, missing };
}

function wrapPi(a: number): number {
  return a - 2 * Math.PI * Math.round(a / (2 * Math.PI));
}

/**
 * The body reflection W (docs/conventions.md §3): mirrors every quaternion, (w, x, y, z) → (w, x, −y, −z),
 * and swaps each left joint with its right twin. W W = identity.
 */
export function mirrorState(psi: ArrayLike<number>, twin: Int32Array, out?: Float64Array | Float32Array): Float64Array | Float32Array {
  const J = twin.length;
  const N = psi.length / (J * 4);
  const o = out ?? new Float64Array(psi.length);
  for (let f = 0; f < N; f++) {
    for (let k = 0; k < J; k++) {
      const src = (f * J + twin[k]!) * 4;
      const dst = (f * J + k) * 4;
      o[dst] = psi[src]!;
      o[dst + 1] = psi[src + 1]!;
      o[dst + 2] = -psi[src + 2]!;
      o[dst + 3] = -psi[src + 3]!;
    }
  }
  return o;
}

/** Keeps frames [from, to) with a step: a new state sharing nothing with the old. */
export function selectFrames(s: BodyState, from: number, to: number, step = 1): BodyState {
  const idx: number[] = [];
  for (let f = from; f < to; f += step) idx.push(f);
  const J = s.joints.length;
  const pick = (a: Float64Array, w: number) => {
    const o = new Float64Array(idx.length * w);
    idx.forEach((f, i) => o.set(a.subarray(f * w, f * w + w), i * w));
    return o;
  };
  return { ...s, fps: s.fps / step, nFrames: idx.length, psi: pick(s.psi, J * 4), heading: pick(s.heading, 1), rootXZ: pick(s.rootXZ, 2), rootY: pick(s.rootY, 1) };
}
