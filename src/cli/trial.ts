/**
 * One loaded motion file to its numbers: Ψ, the Z/Z* overview, θ½/β, the symmetric share, the
 * motifs and the motion graph. Shared by the one-file CLI and the corpus workers; writes
 * nothing.
 */
import { InputError } from '../mocap/errors';
import { bodyState, mirrorState, selectFrames, type BodyState } from '../mocap/state';
import { autoSensitivity, autoThetaRequest, betaFromThetaHalf, symmetricThreshold, THETA_SYMMETRIC_DEFAULT } from '../similarity/sensitivity';
import { stateDistance } from '../similarity/reference';
import type { DistanceEngine, EngineResult } from './engine';
import { analyzeClipGraph } from './graphStep';
import type { LoadedClip } from './loadInput';

/** Above this many frames the statistics, picture and graph use a subsampled overview. */
export const OVERVIEW_MAX = 4000;

export interface TrialOptions {
  from?: number;
  to?: number;
  step: number;
  thetaHalf?: number;
  thetaSymmetric?: number;
}

export interface TrialAnalysis {
  state: BodyState;
  /** File frame number of every used frame. */
  fileFrames: number[];
  /** Ψ as float32, for the kernel. */
  psi: Float32Array;
  /** The symmetric overview (n × n, every ovStep-th used frame); engine views. */
  overview: EngineResult;
  ovStep: number;
  beta: number;
  /** The JSON report's numbers (without input names and timings). */
  report: Record<string, unknown>;
  dot: string;
  graphml: string;
}

function now(): number {
  return performance.now();
}

/** The used frames: AMC frame numbers or BVH rows (already ranged by the BVH loader). */
export function rangeIndices(loaded: LoadedClip, opts: Pick<TrialOptions, 'from' | 'to'>): { i0: number; i1: number } {
  const fn = loaded.clip.frameNumbers;
  if (loaded.clip.source === 'bvh') return { i0: 0, i1: fn.length };
  const from = opts.from ?? fn[0]!;
  const to = opts.to ?? fn[fn.length - 1]!;
  let i0 = 0;
  while (i0 < fn.length && fn[i0]! < from) i0++;
  let i1 = fn.length;
  while (i1 > i0 && fn[i1 - 1]! > to) i1--;
  if (i1 <= i0) throw new InputError(loaded.clip.name, 0, `no frames in ${from}..${to} (the file has frames ${fn[0]}..${fn[fn.length - 1]})`);
  return { i0, i1 };
}

/** Ψ of the used frames (range and step) and their file frame numbers. */
export function usedState(loaded: LoadedClip, opts: Pick<TrialOptions, 'from' | 'to' | 'step'>): { state: BodyState; fileFrames: number[] } {
  const { i0, i1 } = rangeIndices(loaded, opts);
  const full = bodyState(loaded.clip);
  const state = i0 === 0 && i1 === full.nFrames && opts.step === 1 ? full : selectFrames(full, i0, i1, opts.step);
  const fileFrames: number[] = [];
  for (let f = i0; f < i1; f += opts.step) fileFrames.push(loaded.clip.frameNumbers[f]!);
  return { state, fileFrames };
}

/** Overview step for N used frames. */
export function overviewStep(N: number): number {
  return Math.max(1, Math.ceil(N / OVERVIEW_MAX));
}

export async function analyzeTrial(
  loaded: LoadedClip, opts: TrialOptions, engine: DistanceEngine, timings: Record<string, number>,
): Promise<TrialAnalysis> {
  let t = now();
  const { state, fileFrames } = usedState(loaded, opts);
  const psi = Float32Array.from(state.psi);
  const psiMirror = mirrorState(state.psi, state.twin, new Float32Array(state.psi.length)) as Float32Array;
  timings.state_ms = now() - t;
  const N = state.nFrames;

  t = now();
  engine.setState({ psi, twin: state.twin, weights: state.weights });
  // Automatic θ½ on the same grid of pairs the page reads (src/similarity/sensitivity.ts),
  // first: an engine's result is valid only until its next call.
  const grid = await engine.rect(autoThetaRequest(N));
  const auto = autoSensitivity(grid.D, grid.rows);
  // Overview: the full matrix when it is small enough, else every k-th frame.
  const ovStep = overviewStep(N);
  const overview = await engine.square(ovStep);
  const n = overview.rows;
  timings.similarity_ms = now() - t;

  const medianD = auto.medianD;
  const thetaHalfAuto = opts.thetaHalf === undefined;
  const thetaHalf = opts.thetaHalf ?? auto.thetaHalf;
  const beta = betaFromThetaHalf(thetaHalf);
  const thetaS = opts.thetaSymmetric ?? THETA_SYMMETRIC_DEFAULT;
  const symThreshold = symmetricThreshold(thetaS);
  // D*_ii on every used frame (not only the overview's).
  const J = state.joints.length;
  let symmetric = 0;
  for (let f = 0; f < N; f++) {
    const a = psi.subarray(f * J * 4, (f + 1) * J * 4);
    const m = psiMirror.subarray(f * J * 4, (f + 1) * J * 4);
    if (stateDistance(a, m, state.weights) <= symThreshold) symmetric++;
  }
  const symmetricFraction = symmetric / N;

  t = now();
  const graphPart = await analyzeClipGraph({
    D: overview.D, Dstar: overview.Dstar, n, fps: state.fps / ovStep, state, ovStep, fileFrames, thetaSymmetric: opts.thetaSymmetric,
  });
  timings.analysis_ms = now() - t;

  const report: Record<string, unknown> = {
    framesInFile: loaded.framesInFile,
    restPoseTrimmed: loaded.trimmed,
    framesUsed: N,
    frameRange: { from: fileFrames[0], to: fileFrames[fileFrames.length - 1], step: opts.step },
    fps: state.fps,
    joints: state.joints,
    missingJoints: state.missing,
    weights: Array.from(state.weights),
    thetaHalf,
    thetaHalfAuto,
    beta,
    medianD,
    thetaSymmetric: thetaS,
    symmetricThreshold: symThreshold,
    symmetricFraction,
    overviewStep: ovStep,
    kernel: engine.name,
    ...graphPart.json,
  };
  return { state, fileFrames, psi, overview, ovStep, beta, report, dot: graphPart.dot, graphml: graphPart.graphml };
}
