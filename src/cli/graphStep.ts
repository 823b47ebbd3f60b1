/**
 * Motion-graph part of the CLI report: motifs (each with its score), classification, graph,
 * DOT and GraphML (both carrying the motifs).
 */
import type { BodyState } from '../mocap/state';
import { analyzeMotion, toDot, toGraphML, type GraphThresholds } from '../graph';
import { analysisInput } from '../graph/input';

export interface GraphStepInput {
  D: Float32Array;
  Dstar: Float32Array;
  /** Rows of D (the overview's frames). */
  n: number;
  /** Frame rate of the overview's rows. */
  fps: number;
  state: BodyState;
  /** Overview step over the used frames. */
  ovStep: number;
  /** File frame number of every used frame. */
  fileFrames: number[];
  thetaSymmetric?: number;
}

export async function analyzeClipGraph(input: GraphStepInput): Promise<{ json: Record<string, unknown>; dot: string; graphml: string }> {
  const { fileFrames, ovStep, state } = input;
  // Rows of the overview are every ovStep-th used frame; used frames are evenly spaced in the file.
  const frameStep = fileFrames.length > 1 ? (fileFrames[1]! - fileFrames[0]!) * ovStep : 1;
  const options: Partial<GraphThresholds> = input.thetaSymmetric !== undefined ? { thetaS: input.thetaSymmetric } : {};
  const a = analyzeMotion(analysisInput(
    { D: input.D, Dstar: input.Dstar, n: input.n, fps: input.fps },
    { frameOffset: fileFrames[0]!, frameStep },
    { rootXZ: state.rootXZ, heading: state.heading, step: ovStep },
  ), options);
  return {
    json: { motifs: a.motifs, classification: a.classification, graph: a.graph },
    dot: toDot(a.graph, 'motion_graph', a.motifs),
    graphml: toGraphML(a.graph, a.motifs),
  };
}
