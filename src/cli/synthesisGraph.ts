/**
 * The motion graph a synthesis walks on, built as the analysis builds it (docs/synthesis.md §2):
 * D and D* from the WebAssembly kernel on the frames the plot is read at (every k-th frame,
 * about 60 per second: the reader would subsample to that anyway), then analyzeMotion on the
 * one analysis input, with the root track and heading so every traversal has its displacement.
 */
import type { MotionGraph } from '../graph/types';
import { ANALYSIS_FPS, analyzeMotion, type GraphThresholds } from '../graph/index';
import { analysisInput } from '../graph/input';
import { selectFrames, type BodyState } from '../mocap/state';
import type { Clip } from '../mocap/types';
import { distanceMatrices } from '../node/kernelNode';

export function graphOfClip(clip: Clip, state: BodyState, thresholds: Partial<GraphThresholds> = {}): MotionGraph {
  const step = Math.max(1, Math.round(state.fps / ANALYSIS_FPS));
  const rows = selectFrames(state, 0, state.nFrames, step);
  const m = distanceMatrices({ psi: Float32Array.from(rows.psi), twin: rows.twin, weights: rows.weights });
  const a = analyzeMotion(analysisInput(
    { D: m.D, Dstar: m.Dstar, n: rows.nFrames, fps: rows.fps },
    { frameOffset: clip.frameNumbers[0]!, frameStep: step },
    { rootXZ: state.rootXZ, heading: state.heading, step },
  ), thresholds);
  return a.graph;
}
