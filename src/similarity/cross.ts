/**
 * Cross-recording similarity (docs/compare.md §1): D and D* between the frames of two
 * recordings, a full rectangle with the frames of A across and those of B up. The kernel sees
 * one state, A's frames followed by B's, and is asked for rows of B against columns of A.
 *
 * Two skeletons are compatible when they share joints of the body model: the comparison runs
 * over the joints both have (a Daz BVH lacks thorax and upperneck), weighted alike.
 */
import type { BodyState } from '../mocap/state';
import { dynamicTimeWarp, type WarpPath } from './dtw';
import { angleOfDistance, autoThetaHalf, betaFromThetaHalf, median } from './sensitivity';
import type { TileRequest } from './tile';

/** What a comparison reads of each recording: its joints and Ψ (float64 or float32). */
export type CrossInput = Pick<BodyState, 'name' | 'nFrames' | 'joints' | 'twin' | 'weights'> & { psi: ArrayLike<number> };

export interface CrossState {
  /** Joints both recordings have, in A's order. */
  joints: string[];
  /** Normalised over the shared joints. */
  weights: Float64Array;
  twin: Int32Array;
  /** (nA + nB) × joints × 4, float32: A's frames, then B's. */
  psi: Float32Array;
  nA: number;
  nB: number;
  /** Joints of A (of B) left out because the other recording lacks them or their twin. */
  droppedA: string[];
  droppedB: string[];
}

/** The shared joints of A and B and Ψ of both over them. Throws when nothing is shared. */
export function crossState(a: CrossInput, b: CrossInput): CrossState {
  const inB = new Map(b.joints.map((j, k) => [j, k] as const));
  let shared = a.joints.filter((j) => inB.has(j));
  // A limb joint counts only with its twin: D* swaps them.
  const twinName = (s: CrossInput, j: string) => s.joints[s.twin[s.joints.indexOf(j)]!]!;
  shared = shared.filter((j) => shared.includes(twinName(a, j)) && twinName(a, j) === twinName(b, j));
  if (shared.length === 0) {
    throw new Error(`${a.name} and ${b.name} share no joint of the body model (${a.joints.join(', ')} vs ${b.joints.join(', ')})`);
  }
  const ka = shared.map((j) => a.joints.indexOf(j));
  const kb = shared.map((j) => inB.get(j)!);
  const norm = (s: CrossInput, ks: number[]) => {
    const w = Float64Array.from(ks, (k) => s.weights[k]!);
    const total = w.reduce((x, y) => x + y, 0);
    return w.map((x) => x / total);
  };
  const weights = norm(a, ka);
  const wb = norm(b, kb);
  if (weights.some((w, k) => Math.abs(w - wb[k]!) > 1e-9)) {
    throw new Error(`${a.name} and ${b.name} weight their shared joints differently; compare recordings made with one body model`);
  }
  const J = shared.length;
  const twin = Int32Array.from(shared, (j) => shared.indexOf(twinName(a, j)));
  const psi = new Float32Array((a.nFrames + b.nFrames) * J * 4);
  const copy = (s: CrossInput, ks: number[], frame0: number) => {
    const Js = s.joints.length;
    for (let f = 0; f < s.nFrames; f++) {
      for (let k = 0; k < J; k++) {
        const src = (f * Js + ks[k]!) * 4;
        const dst = ((frame0 + f) * J + k) * 4;
        for (let c = 0; c < 4; c++) psi[dst + c] = s.psi[src + c]!;
      }
    }
  };
  copy(a, ka, 0);
  copy(b, kb, a.nFrames);
  return {
    joints: shared, weights, twin, psi, nA: a.nFrames, nB: b.nFrames,
    droppedA: a.joints.filter((j) => !shared.includes(j)),
    droppedB: b.joints.filter((j) => !shared.includes(j)),
  };
}

/**
 * The kernel request for the rectangle at a sampling step: rows are B's frames 0, step, …
 * (state frames nA + r·step), columns A's frames 0, step, …
 */
export function crossRequest(s: Pick<CrossState, 'nA' | 'nB'>, step = 1): TileRequest {
  return { i0: s.nA, i1: s.nA + s.nB, j0: 0, j1: s.nA, step };
}

/** Pairs sampled for the median D of a large rectangle. */
const MEDIAN_SAMPLES = 400_000;

/** What a rectangle of D and D* says (docs/compare.md §2, §3): the warp, the sensitivity, the mirror side. */
export interface CrossReading {
  path: WarpPath;
  /** The warp's mean distance as a joint angle, degrees. */
  meanAngle: number;
  /** Median D over (a sample of) the rectangle, and the θ½ and β it gives (unless θ½ was given). */
  medianD: number;
  thetaHalf: number;
  beta: number;
  /** Share of the warp's cells where D* < D: near 1 for a mirror-side performance. */
  mirroredFraction: number;
}

/** Reads a rows × cols rectangle (rows = B's frames, columns = A's): the CLI and the page alike. */
export function readCrossRectangle(D: Float32Array, Dstar: Float32Array, rows: number, cols: number, thetaHalf?: number): CrossReading {
  const path = dynamicTimeWarp(D, rows, cols);
  const stride = Math.max(1, Math.floor(D.length / MEDIAN_SAMPLES));
  const values: number[] = [];
  for (let k = 0; k < rows * cols; k += stride) values.push(D[k]!);
  const medianD = median(values);
  const th = thetaHalf ?? autoThetaHalf(medianD);
  let mirrored = 0;
  for (let k = 0; k < path.a.length; k++) {
    const idx = path.b[k]! * cols + path.a[k]!;
    if (Dstar[idx]! < D[idx]!) mirrored++;
  }
  return {
    path, meanAngle: angleOfDistance(path.meanCost), medianD, thetaHalf: th, beta: betaFromThetaHalf(th),
    mirroredFraction: mirrored / path.a.length,
  };
}
