/**
 * The one place an analysis's input is put together (docs/motion-graphs.md §1): the graph job of
 * the page, the CLI and the camera all hand analyzeMotion the same shape, built here.
 *
 *   // mocap, every ovStep-th frame of the used frames:
 *   analyzeMotion(analysisInput({ D, Dstar, n, fps }, { frameOffset, frameStep }, { ...state, step: ovStep }));
 *   // body images (similarities, not distances):
 *   analyzeMotion(analysisInput({ ...distancesOfSimilarities(Z, Zstar), n, fps }, { frameOffset: 1, frameStep }));
 */
import type { MotionInput } from './index';

export interface AnalysisMatrices {
  /** Full n × n D and D*, row-major. */
  D: Float32Array;
  Dstar: Float32Array;
  n: number;
  /** Rows per second. */
  fps: number;
}

export interface AnalysisFrames {
  /** 1-based file frame of row 0. */
  frameOffset: number;
  /** File frames between consecutive rows. */
  frameStep: number;
}

/** Per-frame tracks of the recording (not of the rows): root on the floor (x, z) and heading. */
export interface RecordingTracks {
  rootXZ: Float64Array;
  heading: Float64Array;
}

/** The tracks at rows r = 0 … rows − 1, i.e. at frames first + r · step. */
export function rowTracks(tracks: RecordingTracks, rows: number, step: number, first = 0): RecordingTracks {
  const rootXZ = new Float64Array(2 * rows);
  const heading = new Float64Array(rows);
  for (let r = 0; r < rows; r++) {
    const f = first + r * step;
    rootXZ[2 * r] = tracks.rootXZ[2 * f]!;
    rootXZ[2 * r + 1] = tracks.rootXZ[2 * f + 1]!;
    heading[r] = tracks.heading[f]!;
  }
  return { rootXZ, heading };
}

/**
 * An analysis input: the matrices, which file frames their rows are, and (optionally) the
 * recording's tracks, sampled at the rows (every `step`-th frame from `first`) so that each path
 * traversal gets its root displacement.
 */
export function analysisInput(
  m: AnalysisMatrices, frames: AnalysisFrames, tracks?: RecordingTracks & { step: number; first?: number },
): MotionInput {
  if (m.D.length !== m.n * m.n || m.Dstar.length !== m.n * m.n) {
    throw new RangeError(`analysis input: D and D* must hold n × n = ${m.n * m.n} values, not ${m.D.length} and ${m.Dstar.length}`);
  }
  const rows = tracks ? rowTracks(tracks, m.n, tracks.step, tracks.first ?? 0) : {};
  return { D: m.D, Dstar: m.Dstar, n: m.n, fps: m.fps, ...rows, frameOffset: frames.frameOffset, frameStep: frames.frameStep };
}

/** Distances of similarities in [0, 1] (body images): D = 1 − Z, D* = 1 − Z*, so Z_ii = 1 is D_ii = 0. */
export function distancesOfSimilarities(z: Float32Array, zStar: Float32Array): { D: Float32Array; Dstar: Float32Array } {
  const D = new Float32Array(z.length);
  const Dstar = new Float32Array(zStar.length);
  for (let k = 0; k < z.length; k++) D[k] = 1 - z[k]!;
  for (let k = 0; k < zStar.length; k++) Dstar[k] = 1 - zStar[k]!;
  return { D, Dstar };
}
