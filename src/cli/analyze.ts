/**
 * `npm run analyze`: a motion file to its Z/Z* numbers, picture and matrices; two files against
 * each other (--compare-*); a whole corpus (--corpus); or shard outputs merged (--merge).
 * Exit code 2 with one line on stderr for bad input or usage (no stack trace).
 */
import { writeFileSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { pathToFileURL } from 'node:url';
import { parseArgs, USAGE, UsageError, type AnalyzeArgs } from './args';
import { estimateFrames, loadAsfAmc, loadBvh, type LoadedClip } from './loadInput';
import { encodePng } from './png';
import { reportFailure } from './failure';
import { rasterTriangle } from '../similarity/picture';
import { inputNames, runCompare } from './compare';
import { runCorpus } from './corpus';
import { mergeOutputs } from './corpusOutput';
import { createDistanceEngine, resultBytes, type DistanceEngine } from './engine';
import { writeSymmetricNpy, writeWholeNpy } from './npyWriter';
import { analyzeTrial, overviewStep, OVERVIEW_MAX } from './trial';

export { OVERVIEW_MAX };

export interface AnalyzeResult {
  report: Record<string, unknown>;
}

type Log = (msg: string) => void;

function now(): number {
  return performance.now();
}

/**
 * Below this many computed pairs one thread is quicker than starting a pool of workers (each
 * worker loads the kernel and its modules: a few hundred milliseconds).
 */
const POOL_MIN_PAIRS = 2_000_000;

/**
 * The engine, started at once so its workers load while the file is parsed: `--jobs` threads,
 * by default one per core when the estimated work is worth it. A pool that cannot start
 * falls back to one thread.
 */
function startEngine(args: AnalyzeArgs, pairs: number | null, log: Log): DistanceEngine {
  const jobs = args.jobs ?? (pairs === null || pairs >= POOL_MIN_PAIRS ? availableParallelism() : 1);
  return createDistanceEngine(jobs, (why) => log(`worker pool unavailable (${why}): computing on one thread`));
}

/** Frames used of a file, estimated before parsing it (null: unknown). */
function usedFramesEstimate(path: string, args: AnalyzeArgs): number | null {
  const frames = estimateFrames(path);
  if (!frames) return null;
  const first = args.from ?? 1;
  const last = Math.min(frames, args.to ?? frames);
  return Math.max(1, Math.ceil((last - first + 1) / args.step));
}

/** Pairs the kernel will compute for one file: the overview's upper triangle, and the NPY's. */
function pairsEstimate(used: number | null, args: AnalyzeArgs): number | null {
  if (used === null) return null;
  const n = Math.ceil(used / overviewStep(used));
  return (n * n) / 2 + (args.npy && n < used ? (used * used) / 2 : 0);
}

function loadMain(args: AnalyzeArgs, log: Log): Promise<LoadedClip> {
  return args.bvh
    ? Promise.resolve().then(() => loadBvh(args.bvh!, { from: args.from, to: args.to }))
    : loadAsfAmc(args.asf!, args.amc!, (f) => log(`parsing ${Math.round(f * 100)}%`));
}

export async function runAnalyze(args: AnalyzeArgs, log: Log = () => {}): Promise<AnalyzeResult> {
  const timings: Record<string, number> = {};
  const used = usedFramesEstimate((args.bvh ?? args.amc)!, args);
  const engine = startEngine(args, pairsEstimate(used, args), log);
  if (used !== null) {
    // With a pool, another thread maps the overview's memory while this one parses.
    const n = Math.ceil(used / overviewStep(used));
    void engine.reserve(resultBytes(n * n, used, 15));
  }
  try {
    let t = now();
    const loaded = await loadMain(args, log);
    timings.parse_ms = now() - t;
    const a = await analyzeTrial(loaded, args, engine, timings);
    log(`${loaded.clip.name}: ${a.state.nFrames} frames used at ${a.state.fps} fps, ${a.state.joints.length} joints`);

    // The picture and the graph files first: the matrices below reuse the overview's memory.
    t = now();
    const n = a.overview.rows;
    if (args.png) {
      const img = rasterTriangle(a.overview.D, a.overview.Dstar, n, a.beta, args.width);
      writeFileSync(args.png, encodePng(img.width, img.height, img.rgba));
    }
    if (args.dot) writeFileSync(args.dot, a.dot);
    if (args.graphml) writeFileSync(args.graphml, a.graphml);
    if (args.npy) {
      // Full resolution: the overview itself when it is, else streamed in bands.
      if (a.ovStep === 1) await writeWholeNpy(`${args.npy}.D.npy`, `${args.npy}.Dstar.npy`, a.overview);
      else await writeSymmetricNpy(`${args.npy}.D.npy`, `${args.npy}.Dstar.npy`, a.state.nFrames, engine);
    }
    timings.write_ms = now() - t;

    const { kernel, ...numbers } = a.report;
    const report: Record<string, unknown> = { input: inputNames(args.asf, args.amc, args.bvh), ...numbers, kernel, timings };
    if (args.json) writeFileSync(args.json, JSON.stringify(report, null, 1) + '\n');
    return { report };
  } finally {
    await engine.dispose();
  }
}

/** Two recordings against each other: the rectangle, its picture and matrices, the warp. */
export async function runCompareFiles(args: AnalyzeArgs, log: Log = () => {}): Promise<AnalyzeResult> {
  const timings: Record<string, number> = {};
  const nA = usedFramesEstimate((args.bvh ?? args.amc)!, args);
  const nB = usedFramesEstimate((args.compareBvh ?? args.compareAmc)!, args);
  const engine = startEngine(args, nA === null || nB === null ? null : nA * nB * (args.npy ? 2 : 1), log);
  if (nA !== null && nB !== null) {
    const ov = Math.max(1, Math.ceil(Math.max(nA, nB) / OVERVIEW_MAX));
    void engine.reserve(resultBytes(Math.ceil(nA / ov) * Math.ceil(nB / ov), nA + nB, 15));
  }
  try {
    const t = now();
    const a = await loadMain(args, log);
    const compareAsf = args.compareAsf ?? args.asf;
    const b = args.compareBvh ? loadBvh(args.compareBvh) : await loadAsfAmc(compareAsf!, args.compareAmc!);
    timings.parse_ms = now() - t;
    const report = await runCompare(args, {
      a, b,
      inputA: inputNames(args.asf, args.amc, args.bvh),
      inputB: inputNames(compareAsf, args.compareAmc, args.compareBvh),
    }, engine, timings);
    report.timings = timings;
    if (args.json) writeFileSync(args.json, JSON.stringify(report, null, 1) + '\n');
    return { report };
  } finally {
    await engine.dispose();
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
    if (args.merge.length > 0) {
      const r = mergeOutputs(args.merge, args.out!);
      log(`merged ${r.trials} trials (${r.errors} errors) into ${args.out}`);
      return 0;
    }
    if (args.corpus) {
      const t0 = now();
      const s = await runCorpus(args, args.quiet ? null : process.stderr);
      log(`${s.found} trials in ${args.corpus}${args.shard ? `, ${s.inShard} in shard ${args.shard.index}/${args.shard.count}` : ''}: `
        + `${s.analysed - s.errors} analysed, ${s.errors} errors, ${s.skipped} already in ${args.out} (${((now() - t0) / 1000).toFixed(1)} s)`);
      return 0;
    }
    if (args.compareAmc || args.compareBvh) {
      const { report } = await runCompareFiles(args, log);
      const w = report.dtw as { meanCost: number; meanAngle: number; mirroredFraction: number };
      log(`time warp: mean D ${w.meanCost.toFixed(4)} along the path (${w.meanAngle.toFixed(1)}° per joint), mirror side on ${(w.mirroredFraction * 100).toFixed(0)}% of it`);
      return 0;
    }
    const { report } = await runAnalyze(args, log);
    if (!args.quiet) {
      const r = report as { framesUsed: number; fps: number; thetaHalf: number; beta: number; medianD: number; symmetricFraction: number; classification?: { labels: string[]; period_s: number | null } };
      const cls = r.classification ? ` — ${r.classification.labels.join(', ') || 'no motif'}${r.classification.period_s ? ` (period ${r.classification.period_s.toFixed(2)} s)` : ''}` : '';
      process.stderr.write(`θ½ ${r.thetaHalf.toFixed(1)}° (β ${r.beta.toFixed(1)}), median D ${r.medianD.toFixed(4)}, symmetric frames ${(r.symmetricFraction * 100).toFixed(0)}%${cls}\n`);
    }
    return 0;
  } catch (e) {
    return reportFailure('analyze', e);
  }
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) {
  main(process.argv.slice(2)).then((code) => process.exit(code));
}
