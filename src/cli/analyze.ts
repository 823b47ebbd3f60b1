/**
 * `npm run analyze`: a motion file to its Z/Z* numbers, picture and matrices.
 * Exit code 2 with one line on stderr for bad input or usage (no stack trace).
 */
import { closeSync, openSync, writeFileSync, writeSync } from 'node:fs';
import { basename } from 'node:path';
import { pathToFileURL } from 'node:url';
import { parseArgs, USAGE, UsageError, type AnalyzeArgs } from './args';
import { loadAsfAmc, loadBvh, type LoadedClip } from './loadInput';
import { encodePng } from './png';
import { InputError } from '../mocap/errors';
import { bodyState, mirrorState, selectFrames, type BodyState } from '../mocap/state';
import { npyHeader, float32Bytes } from '../similarity/npy';
import { autoSensitivity, autoThetaRequest, betaFromThetaHalf, symmetricThreshold, THETA_SYMMETRIC_DEFAULT } from '../similarity/sensitivity';
import { tileShape } from '../similarity/tile';
import { stateDistance } from '../similarity/reference';
import { rasterTriangle } from '../similarity/triangleRaster';
import { createDistanceEngine, type DistanceEngine } from './engine';
import { analyzeClipGraph } from './graphStep';

/** Above this many frames the statistics, picture and graph use a subsampled overview. */
export const OVERVIEW_MAX = 4000;

export interface AnalyzeResult {
  report: Record<string, unknown>;
}

type Log = (msg: string) => void;

function now(): number {
  return performance.now();
}

/** Selects the frames the user asked for: AMC frame numbers or BVH rows (already ranged). */
function rangeIndices(loaded: LoadedClip, args: AnalyzeArgs): { i0: number; i1: number } {
  const fn = loaded.clip.frameNumbers;
  if (loaded.clip.source === 'bvh') return { i0: 0, i1: fn.length };
  const from = args.from ?? fn[0]!;
  const to = args.to ?? fn[fn.length - 1]!;
  let i0 = 0;
  while (i0 < fn.length && fn[i0]! < from) i0++;
  let i1 = fn.length;
  while (i1 > i0 && fn[i1 - 1]! > to) i1--;
  if (i1 <= i0) throw new InputError(loaded.clip.name, 0, `no frames in ${from}..${to} (the file has frames ${fn[0]}..${fn[fn.length - 1]})`);
  return { i0, i1 };
}

export async function runAnalyze(args: AnalyzeArgs, log: Log = () => {}): Promise<AnalyzeResult> {
  const timings: Record<string, number> = {};
  let t = now();
  const loaded = args.bvh
    ? loadBvh(args.bvh, { from: args.from, to: args.to })
    : await loadAsfAmc(args.asf!, args.amc!, (f) => log(`parsing ${Math.round(f * 100)}%`));
  timings.parse_ms = now() - t;

  t = now();
  const { i0, i1 } = rangeIndices(loaded, args);
  const full = bodyState(loaded.clip);
  const state: BodyState = i0 === 0 && i1 === full.nFrames && args.step === 1 ? full : selectFrames(full, i0, i1, args.step);
  const fileFrames: number[] = [];
  for (let f = i0; f < i1; f += args.step) fileFrames.push(loaded.clip.frameNumbers[f]!);
  const psi = Float32Array.from(state.psi);
  const psiMirror = mirrorState(state.psi, state.twin, new Float32Array(state.psi.length)) as Float32Array;
  timings.state_ms = now() - t;
  const N = state.nFrames;
  log(`${basename(loaded.clip.name)}: ${N} frames used at ${state.fps} fps, ${state.joints.length} joints`);

  t = now();
  const engine: DistanceEngine = await createDistanceEngine({ psi, twin: state.twin, weights: state.weights });
  timings.kernel_init_ms = now() - t;

  // Overview: the full matrix when it is small enough, else every k-th frame.
  t = now();
  const ovStep = Math.max(1, Math.ceil(N / OVERVIEW_MAX));
  const n = Math.ceil(N / ovStep);
  const D = new Float32Array(n * n);
  const Dstar = new Float32Array(n * n);
  engine.tile({ i0: 0, i1: N, j0: 0, j1: N, step: ovStep }, D, Dstar);
  timings.similarity_ms = now() - t;

  // Automatic θ½ on the same grid of pairs the page reads (src/similarity/sensitivity.ts).
  const autoGrid = autoThetaRequest(N);
  const autoRows = tileShape(autoGrid).rows;
  const gridD = new Float32Array(autoRows * autoRows);
  engine.tile(autoGrid, gridD, new Float32Array(autoRows * autoRows));
  const { medianD, thetaHalf: thetaHalfOfMedian } = autoSensitivity(gridD, autoRows);
  const thetaHalfAuto = args.thetaHalf === undefined;
  const thetaHalf = args.thetaHalf ?? thetaHalfOfMedian;
  const beta = betaFromThetaHalf(thetaHalf);
  const thetaS = args.thetaSymmetric ?? THETA_SYMMETRIC_DEFAULT;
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
    D, Dstar, n, fps: state.fps / ovStep, state, ovStep, fileFrames, thetaSymmetric: args.thetaSymmetric,
  });
  timings.analysis_ms = now() - t;

  t = now();
  if (args.npy) {
    writeNpyStreamed(`${args.npy}.D.npy`, `${args.npy}.Dstar.npy`, N, engine);
  }
  if (args.png) {
    const img = rasterTriangle(D, Dstar, n, beta, args.width);
    writeFileSync(args.png, encodePng(img.width, img.height, img.rgba));
  }
  if (args.dot) writeFileSync(args.dot, graphPart.dot);
  if (args.graphml) writeFileSync(args.graphml, graphPart.graphml);
  timings.write_ms = now() - t;

  const report: Record<string, unknown> = {
    input: args.bvh ? { bvh: basename(args.bvh) } : { asf: basename(args.asf!), amc: basename(args.amc!) },
    framesInFile: loaded.framesInFile,
    restPoseTrimmed: loaded.trimmed,
    framesUsed: N,
    frameRange: { from: fileFrames[0], to: fileFrames[fileFrames.length - 1], step: args.step },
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
    timings,
    ...graphPart.json,
  };
  if (args.json) writeFileSync(args.json, JSON.stringify(report, null, 1) + '\n');
  engine.dispose?.();
  return { report };
}

/** Full-resolution D and D* streamed to disk in row blocks: memory stays O(block × N). */
function writeNpyStreamed(pathD: string, pathDs: string, N: number, engine: DistanceEngine): void {
  const block = Math.max(1, Math.min(N, Math.floor((8 << 20) / Math.max(1, N))));
  const bufD = new Float32Array(block * N);
  const bufDs = new Float32Array(block * N);
  const fd = openSync(pathD, 'w');
  const fds = openSync(pathDs, 'w');
  try {
    writeSync(fd, npyHeader([N, N]));
    writeSync(fds, npyHeader([N, N]));
    for (let i = 0; i < N; i += block) {
      const i1 = Math.min(N, i + block);
      const rows = i1 - i;
      const d = bufD.subarray(0, rows * N);
      const ds = bufDs.subarray(0, rows * N);
      engine.tile({ i0: i, i1, j0: 0, j1: N }, d, ds);
      writeSync(fd, float32Bytes(d));
      writeSync(fds, float32Bytes(ds));
    }
  } finally {
    closeSync(fd);
    closeSync(fds);
  }
}

export async function main(argv: string[]): Promise<number> {
  let args: AnalyzeArgs;
  try {
    args = parseArgs(argv);
  } catch (e) {
    if (e instanceof UsageError) {
      process.stderr.write(`analyze: ${e.message}\n${USAGE}\n`);
      return 2;
    }
    throw e;
  }
  if (args.help) {
    process.stdout.write(`${USAGE}\n`);
    return 0;
  }
  const log: Log = args.quiet ? () => {} : (m) => { if (!m.startsWith('parsing')) process.stderr.write(`${m}\n`); };
  try {
    const { report } = await runAnalyze(args, log);
    if (!args.quiet) {
      const r = report as { framesUsed: number; fps: number; thetaHalf: number; beta: number; medianD: number; symmetricFraction: number; classification?: { labels: string[]; period_s: number | null } };
      const cls = r.classification ? ` — ${r.classification.labels.join(', ') || 'no motif'}${r.classification.period_s ? ` (period ${r.classification.period_s.toFixed(2)} s)` : ''}` : '';
      process.stderr.write(`θ½ ${r.thetaHalf.toFixed(1)}° (β ${r.beta.toFixed(1)}), median D ${r.medianD.toFixed(4)}, symmetric frames ${(r.symmetricFraction * 100).toFixed(0)}%${cls}\n`);
    }
    return 0;
  } catch (e) {
    if (e instanceof InputError) {
      process.stderr.write(`analyze: ${e.message}\n`);
      return 2;
    }
    const msg = e instanceof Error ? e.message : String(e);
    process.stderr.write(`analyze: ${msg.split('\n')[0]}\n`);
    return 2;
  }
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) {
  main(process.argv.slice(2)).then((code) => process.exit(code));
}
