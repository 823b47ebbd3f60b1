/**
 * Shared helpers of the motion-graph tests: analyse a synthesised gallery motion or a real
 * trial end to end (text → parser → Ψ → D, D* → analyzeMotion).
 */
import { loadSynth, loadTrial, matricesInput } from '../../bench/graphData';
import { readMotion, type MotionReading } from '../../src/graph/index';
import type { GraphEdge, GraphNode, MotionGraph } from '../../src/graph/types';
import type { SynthParams, SynthResult } from '../../src/mocap/synth';
import { DATA_DIR } from '../dataDir';

/**
 * A gallery motion analysed at every `step`-th frame (the analysis reads the plot at 60 fps
 * anyway, so step 2 of a 120 fps clip gives it the same rows at a quarter of the D work).
 */
export function analyseSynth(name: string, params: SynthParams = {}, step = 2): { r: MotionReading; synth: SynthResult; n: number } {
  const m = loadSynth(name, params, step);
  const r = readMotion(matricesInput(m));
  return { r, synth: m.synth, n: m.synth.nFrames };
}

export function analyseTrial(trial: string, step: number): { r: MotionReading; fps: number; nFrames: number } {
  const m = loadTrial(DATA_DIR, trial, step);
  const r = readMotion(matricesInput(m));
  return { r, fps: m.fps * step, nFrames: m.n * step };
}

export const node = (g: MotionGraph, id: string): GraphNode => {
  const nd = g.nodes.find((x) => x.id === id);
  if (!nd) throw new Error(`no node ${id}`);
  return nd;
};

export const loops = (g: MotionGraph, id: string): GraphEdge[] => g.edges.filter((e) => e.from === id && e.to === id);

/** Is there a path from a to b whose inner states are all symmetric (ignoring directions)? */
export function joinedThroughSymmetric(g: MotionGraph, a: string, b: string): boolean {
  const sym = new Set(g.nodes.filter((x) => x.symmetric).map((x) => x.id));
  const seen = new Set<string>([a]);
  const queue = [a];
  while (queue.length) {
    const u = queue.shift()!;
    for (const e of g.edges) {
      const v = e.from === u ? e.to : e.to === u ? e.from : null;
      if (v === null || seen.has(v)) continue;
      if (v === b && u !== a) return true;
      if (sym.has(v)) { seen.add(v); queue.push(v); }
    }
  }
  return false;
}
