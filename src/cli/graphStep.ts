/**
 * Motion-graph part of the CLI report (issue 4): motifs, classification, graph, DOT, GraphML.
 * Returns null until the graph module is in place.
 */
import type { BodyState } from '../mocap/state';

export interface GraphStepInput {
  D: Float32Array;
  Dstar: Float32Array;
  n: number;
  fps: number;
  state: BodyState;
  ovStep: number;
  fileFrames: number[];
  thetaHalf?: number;
  thetaSymmetric?: number;
}

export async function analyzeClipGraph(_input: GraphStepInput): Promise<{ json: Record<string, unknown>; dot: string; graphml: string } | null> {
  return null;
}
