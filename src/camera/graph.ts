/**
 * The motion graph of a body-image sequence (thesis §4.3, docs/camera.md §7), read by the
 * motion-graph module (src/graph). That module reads distances: D = 1 − Z and D* = 1 − Z*
 * here, so Z_ii = 1 is D_ii = 0 and the plot reads the same. Its thresholds are joint angles
 * (d = 1 − cos(θ/2), docs/motion-graphs.md §2); for masks they are set from overlaps instead,
 * converted to the angle that gives the same distance.
 *
 * The page builds the input here and runs the analysis in the graph worker; Node (tests, CLI)
 * can call bodyImageGraph, which is the same two steps in one thread.
 */
import { analyzeMotion, type GraphThresholds, type MotionAnalysis, type MotionInput } from '../graph';
import { angleOfDistance } from '../similarity/sensitivity';
import { analysisInput, distancesOfSimilarities } from '../graph/input';
import type { MaskSession } from './session';

/** Overlap levels that play the roles of the mocap thresholds for masks. */
export interface MaskGraphLevels {
  /** Two body images are "proximate" (a light pixel) when Z ≥ this. */
  proximity: number;
  /** A body image is symmetric when Z*_ii ≥ this. */
  symmetric: number;
  /** During stillness every pair of body images overlaps at least this much. */
  stillness: number;
  /** Key states and paths overlapping at least this much are the same. */
  cluster: number;
}

/**
 * Chosen on the synthetic performer (tests/unit/camera-graph.test.ts) and the fake-webcam
 * clip: masks of one pose seen twice overlap ≥ 0.97 (grid quantisation, sensor noise), a
 * symmetric pose has Z*_ii ≥ 0.95 while raising one arm drops it to ≈ 0.7, and arms up
 * against arms down overlap ≈ 0.75.
 */
export const DEFAULT_MASK_LEVELS: Readonly<MaskGraphLevels> = Object.freeze({
  proximity: 0.88,
  symmetric: 0.93,
  stillness: 0.97,
  cluster: 0.9,
});

/** Frames a recording's graph is read on at most; longer recordings are sampled evenly. */
export const GRAPH_FRAMES = 900;

export function maskThresholds(levels: MaskGraphLevels = DEFAULT_MASK_LEVELS): Partial<GraphThresholds> {
  for (const [k, v] of Object.entries(levels)) {
    if (!(v > 0 && v < 1)) throw new RangeError(`mask graph: level ${k} must be in (0, 1), not ${v}`);
  }
  return {
    thetaHalf: angleOfDistance(1 - levels.proximity),
    thetaS: angleOfDistance(1 - levels.symmetric),
    stillnessAngle: angleOfDistance(1 - levels.stillness),
    clusterTolerance: angleOfDistance(1 - levels.cluster),
  };
}

/**
 * The analysis input of n body images from their full Z and Z* (row-major n × n), every
 * `frameStep`-th recorded frame. Frames are 1-based in the result, as everywhere in src/graph.
 */
export function bodyImageInput(z: Float32Array, zStar: Float32Array, n: number, fps: number, frameStep = 1): MotionInput {
  if (z.length !== n * n || zStar.length !== n * n) throw new RangeError(`mask graph: Z and Z* must hold n × n = ${n * n} values`);
  return analysisInput({ ...distancesOfSimilarities(z, zStar), n, fps }, { frameOffset: 1, frameStep });
}

/** A recording's analysis input: every frame, or every k-th when it is longer than `maxFrames`. */
export function recordingGraphInput(session: MaskSession, maxFrames = GRAPH_FRAMES): MotionInput {
  const n0 = session.length;
  const step = Math.ceil(n0 / maxFrames);
  const n = Math.ceil(n0 / step);
  const z = new Float32Array(n * n), zs = new Float32Array(n * n);
  session.tile({ i0: 0, i1: n0, j0: 0, j1: n0, step }, z, zs);
  return bodyImageInput(z, zs, n, session.fps() / step, step);
}

/** Motifs, classification and motion graph of n body images, in this thread. */
export function bodyImageGraph(z: Float32Array, zStar: Float32Array, n: number, fps: number, levels?: MaskGraphLevels, frameStep = 1): MotionAnalysis {
  return analyzeMotion(bodyImageInput(z, zStar, n, fps, frameStep), maskThresholds(levels));
}
