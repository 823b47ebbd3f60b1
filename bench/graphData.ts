/**
 * Node-side helpers for the motion-graph bench, the docs table and the real-data tests: read a
 * CMU trial, compute Ψ, and the full D and D* matrices. D/D* come from the plain-TS reference
 * (docs/conventions.md §4.1) so these helpers depend on nothing but the parsers; the kernels are faster but
 * give the same numbers.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseAsf } from '../src/mocap/asf';
import { parseAmc } from '../src/mocap/amc';
import { clipFromAmc } from '../src/mocap/clip';
import { bodyState, mirrorState, selectFrames, type BodyState } from '../src/mocap/state';
import { distanceTileReference } from '../src/similarity/reference';
import { distanceMatrices } from '../src/node/kernelNode';
import { clipFromSynth, synthesize, type SynthParams, type SynthResult } from '../src/mocap/synth';
import { analysisInput } from '../src/graph/input';
import type { MotionInput } from '../src/graph/index';

export interface TrialMatrices {
  state: BodyState;
  D: Float32Array;
  Dstar: Float32Array;
  n: number;
  fps: number;
  /** 1-based AMC frame number of row 0. */
  frameOffset: number;
  step: number;
}

/** The subject's skeleton file for an AMC name (`135_08` → `135.asf`; unverified-* by name). */
export function asfFor(trial: string): string {
  if (trial === 'unverified-05_pirouette') return '05.asf';
  if (trial.startsWith('unverified-')) return trial.replace(/\d+$/, '') + '.asf';
  return trial.split('_')[0] + '.asf';
}

export function loadTrialState(dataDir: string, trial: string): BodyState {
  const asfFile = join(dataDir, 'cmu', 'asf', asfFor(trial));
  const amcFile = join(dataDir, 'cmu', 'amc', trial + '.amc');
  const sk = parseAsf(readFileSync(asfFile, 'utf8'), asfFile);
  const motion = parseAmc(readFileSync(amcFile, 'utf8'), sk, amcFile);
  return bodyState(clipFromAmc(sk, motion, trial));
}

/**
 * Full n×n D and D* (row-major) of a body state: the WASM kernel when it is built, else the
 * plain-TS reference (same numbers to 1e-6).
 */
export function fullMatrices(state: BodyState): { D: Float32Array; Dstar: Float32Array } {
  try {
    const { D, Dstar } = distanceMatrices(state);
    return { D, Dstar };
  } catch {
    return referenceMatrices(state);
  }
}

export function referenceMatrices(state: BodyState): { D: Float32Array; Dstar: Float32Array } {
  const n = state.nFrames;
  const mirror = mirrorState(state.psi, state.twin);
  const D = new Float32Array(n * n);
  const Dstar = new Float32Array(n * n);
  // Row blocks of the upper triangle, mirrored into the lower: half the work.
  const rows = 64;
  const bufD = new Float32Array(rows * n);
  const bufS = new Float32Array(rows * n);
  for (let i0 = 0; i0 < n; i0 += rows) {
    const i1 = Math.min(n, i0 + rows);
    const cols = n - i0;
    distanceTileReference(state.psi, mirror, state.weights, { i0, i1, j0: i0, j1: n }, bufD, bufS);
    for (let r = 0; r < i1 - i0; r++) {
      const i = i0 + r;
      for (let c = r; c < cols; c++) {
        const j = i0 + c;
        const d = bufD[r * cols + c]!;
        const s = bufS[r * cols + c]!;
        D[i * n + j] = d; D[j * n + i] = d;
        Dstar[i * n + j] = s; Dstar[j * n + i] = s;
      }
    }
  }
  return { D, Dstar };
}

/** A real trial, every `step`-th frame, with its full D and D*. */
export function loadTrial(dataDir: string, trial: string, step = 1): TrialMatrices {
  let state = loadTrialState(dataDir, trial);
  if (step > 1) state = selectFrames(state, 0, state.nFrames, step);
  const { D, Dstar } = fullMatrices(state);
  return { state, D, Dstar, n: state.nFrames, fps: state.fps, frameOffset: 1, step };
}

/** Every real AMC trial in the data folder, by file stem. */
export const REAL_TRIALS = [
  '01_01', '02_01', '05_01', '05_02', '05_04', '07_03', '07_05', '09_06', '11_01', '13_30', '13_31', '13_39',
  '14_14', '14_20', '16_15',
  '49_18', '55_02', '131_01', '131_02', '131_03', '131_04', '131_07', '135_02', '135_03', '135_04',
  '135_05', '135_07', '135_08', '135_09', '135_10', 'unverified-05_pirouette', 'unverified-backflip',
  'unverified-charleston1', 'unverified-zombie',
] as const;

/** A synthesised gallery motion read through the real parser path, with its D and D*. */
export function loadSynth(name: string, params: SynthParams = {}, step = 1): TrialMatrices & { synth: SynthResult } {
  const synth = synthesize(name, params);
  let state = bodyState(clipFromSynth(synth));
  if (step > 1) state = selectFrames(state, 0, state.nFrames, step);
  const { D, Dstar } = fullMatrices(state);
  return { state, D, Dstar, n: state.nFrames, fps: state.fps, frameOffset: 1, step, synth };
}

/** The analysis input (src/graph/input.ts) of loaded matrices: row r is file frame frameOffset + r · step. */
export function matricesInput(m: TrialMatrices): MotionInput {
  return analysisInput(m, { frameOffset: m.frameOffset, frameStep: m.step });
}
