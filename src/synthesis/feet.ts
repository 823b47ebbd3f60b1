/**
 * The feet of a recording (docs/synthesis.md §5): which joints make up each foot, where the
 * floor is, and frame by frame where each foot stands and how firmly (low and still) — the
 * footholds a transition keeps and an added steering turn pivots about.
 */
import type { Clip } from '../mocap/types';
import { jointPositions } from '../mocap/kinematics';

/** The joints whose positions make up each foot: everything below the shin (and, for ASF, the ankle where the shin ends). */
export function footJoints(clip: Clip): [number[], number[]] {
  const feet: [number[], number[]] = [[], []];
  clip.joints.forEach((j, i) => {
    for (const [side, shin] of [[0, 'ltibia'], [1, 'rtibia']] as const) {
      let p = clip.segmentConvention === 'self' ? i : j.parent;
      while (p >= 0) {
        if (clip.joints[p]!.canonical === shin) { feet[side].push(i); break; }
        p = clip.joints[p]!.parent;
      }
    }
  });
  return feet;
}

/** The foot's joint nearest the floor in frame f. */
export function lowestJoint(positions: Float32Array, nj: number, f: number, foot: readonly number[]): number {
  let low = -1;
  for (const j of foot) if (low < 0 || positions[(f * nj + j) * 3 + 1]! < positions[(f * nj + low) * 3 + 1]!) low = j;
  return low;
}

/** Height of the floor under a clip: the 1st percentile of its feet's lowest points (a glitch or two cannot move it). */
export function floorHeight(clip: Clip, positions: Float32Array = jointPositions(clip)): number {
  const feet = footJoints(clip).flat();
  if (feet.length === 0) return 0;
  const nj = clip.joints.length;
  const lows = new Float64Array(clip.nFrames);
  for (let f = 0; f < clip.nFrames; f++) lows[f] = positions[(f * nj + lowestJoint(positions, nj, f, feet)) * 3 + 1]!;
  lows.sort();
  return lows[Math.floor(0.01 * (lows.length - 1))]!;
}

/** A foot bears weight fully within 3 cm of its own floor and not 8 cm above it, and only while slower than 0.5 m/s. */
const FIRM_M = 0.03;
const LIFTED_M = 0.08;
const SLIDING_MPS = 0.5;

/** The lowest point's height of each foot, frame by frame (nFrames × 2). */
function footHeights(clip: Clip, positions: Float32Array): { heights: Float64Array; lowest: Int32Array } {
  const nj = clip.joints.length;
  const feet = footJoints(clip);
  const heights = new Float64Array(2 * clip.nFrames);
  const lowest = new Int32Array(2 * clip.nFrames).fill(-1);
  for (let f = 0; f < clip.nFrames; f++) {
    feet.forEach((foot, side) => {
      const j = lowestJoint(positions, nj, f, foot);
      lowest[2 * f + side] = j;
      heights[2 * f + side] = j < 0 ? Infinity : positions[(f * nj + j) * 3 + 1]!;
    });
  }
  return { heights, lowest };
}

/**
 * Per frame and foot, where the foot stands relative to the root, in the root's heading frame
 * (sideways x, forward z; metres), and how firmly it is on the floor (0–1): near its own lowest
 * level over the clip (a real subject's two feet never read the same floor: markers,
 * calibration) and still. nFrames × 6: left x, z, weight, right x, z, weight.
 */
export function footholds(clip: Clip, heading: Float64Array, positions: Float32Array = jointPositions(clip)): Float64Array {
  const nj = clip.joints.length;
  const N = clip.nFrames;
  const { heights, lowest } = footHeights(clip, positions);
  const floors = [0, 1].map((side) => {
    const h = Float64Array.from({ length: N }, (_, f) => heights[2 * f + side]!).sort();
    return h[Math.floor(0.02 * (N - 1))]!;
  });
  const root = clip.joints.findIndex((j) => j.parent < 0);
  const out = new Float64Array(6 * N);
  for (let f = 0; f < N; f++) {
    const c = Math.cos(heading[f]!);
    const s = Math.sin(heading[f]!);
    for (const side of [0, 1]) {
      const j = lowest[2 * f + side]!;
      if (j < 0) continue;
      const o = (f * nj + j) * 3;
      const g = (Math.min(N - 1, f + 1) * nj + j) * 3;
      const b = (Math.max(0, f - 1) * nj + j) * 3;
      const span = Math.max(1, Math.min(N - 1, f + 1) - Math.max(0, f - 1));
      const speed = (Math.hypot(positions[g]! - positions[b]!, positions[g + 2]! - positions[b + 2]!) * clip.fps) / span;
      const h = heights[2 * f + side]! - floors[side]!;
      const r = (f * nj + root) * 3;
      const x = positions[o]! - positions[r]!;
      const z = positions[o + 2]! - positions[r + 2]!;
      // World offset → the root's heading frame.
      out[6 * f + 3 * side] = c * x - s * z;
      out[6 * f + 3 * side + 1] = s * x + c * z;
      out[6 * f + 3 * side + 2] = Math.max(0, Math.min(1, (LIFTED_M - h) / (LIFTED_M - FIRM_M))) * Math.max(0, 1 - speed / SLIDING_MPS);
    }
  }
  return out;
}
