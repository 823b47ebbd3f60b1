/**
 * `npm run bench`: throughput of D + D* (TS reference, WASM on one thread, the worker pool on
 * Node worker_threads with the same .wasm) for N = 2000, 5000, 10000; D alone; the upper
 * triangle mirrored; the pool of 2 workers against one thread; the CLI's end-to-end similarity
 * stage in a fresh process; and AMC parse speed. Ratios matter more than absolute numbers: the
 * machine is shared. The last line is the one-thread WASM/reference speedup.
 *
 * Kernel outputs are written in place into memory reused from run to run: fresh memory's page
 * faults would otherwise be what is measured (on this machine about 3 ms per MB, more than the
 * kernel needs to fill it). The CLI figure is the opposite: a first run, faults and all.
 */
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg, tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { AmcParser, parseAmc } from '../src/mocap/amc';
import { parseAsf } from '../src/mocap/asf';
import { clipFromAmc } from '../src/mocap/clip';
import { bodyState, mirrorState } from '../src/mocap/state';
import { createSimilarityPoolNode, loadSimilarityKernelNodeSync } from '../src/node/kernelNode';
import type { SimilarityKernel } from '../src/similarity/kernel';
import type { SimilarityPool } from '../src/similarity/pool';
import { distanceTileReference } from '../src/similarity/reference';
import { createKernelEngine } from '../src/cli/engine';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const DATA = process.env.PP_DATA_DIR ? resolve(process.env.PP_DATA_DIR) : join(ROOT, '..', 'shared', 'data');
const HAS_DATA = existsSync(join(DATA, 'cmu', 'amc'));
const SIZES = [2000, 5000, 10000];
/** Pairs the reference computes per size at most; larger sizes run a subset of rows. */
const REFERENCE_PAIRS = 4_000_000;
/** Rows per kernel band (reused output memory) and per pool request. */
const BAND_PAIRS = 4_000_000;
/** The CLI's case: CMU 135_02 at --step 2 (2601 frames, 60 fps). */
const CLI_TRIAL = { asf: '135.asf', amc: '135_02.amc', step: 2 };

const log = (s = '') => process.stdout.write(s + '\n');
const fmtM = (pairsPerSec: number) => `${(pairsPerSec / 1e6).toFixed(1)} M`;

/** Ψ of N frames: real CMU subject-135 trials end to end, or seeded random unit quaternions. */
function makeState(N: number): { psi64: Float64Array; twin: Int32Array; weights: Float64Array; source: string } {
  if (HAS_DATA) {
    const sk = parseAsf(readFileSync(join(DATA, 'cmu', 'asf', '135.asf'), 'utf8'), '135.asf');
    const trials = ['135_02', '135_03', '135_05', '135_09', '135_10'];
    const parts: Float64Array[] = [];
    let frames = 0;
    let J = 0;
    let twin: Int32Array = new Int32Array(0);
    let weights: Float64Array = new Float64Array(0);
    for (const t of trials) {
      if (frames >= N) break;
      const file = `${t}.amc`;
      const st = bodyState(clipFromAmc(sk, parseAmc(readFileSync(join(DATA, 'cmu', 'amc', file), 'utf8'), sk, file)));
      J = st.joints.length;
      twin = st.twin;
      weights = st.weights;
      parts.push(st.psi);
      frames += st.nFrames;
    }
    if (frames >= N) {
      const psi64 = new Float64Array(N * J * 4);
      let at = 0;
      for (const p of parts) {
        const n = Math.min(p.length, psi64.length - at);
        psi64.set(p.subarray(0, n), at);
        at += n;
      }
      return { psi64, twin, weights, source: `CMU ${trials.slice(0, parts.length).join('+')} (first ${N} frames)` };
    }
  }
  const J = 15;
  const twin = Int32Array.from([0, 1, 2, 3, 4, 5, 6, 11, 12, 13, 14, 7, 8, 9, 10]);
  let s = 12345;
  const rnd = () => { s = (Math.imul(s, 1664525) + 1013904223) >>> 0; return s / 2 ** 32 - 0.5; };
  const psi64 = new Float64Array(N * J * 4);
  for (let q = 0; q < N * J; q++) {
    const v = [Math.abs(rnd()) + 0.7, rnd() * 0.5, rnd() * 0.5, rnd() * 0.5];
    const n = Math.hypot(...v);
    for (let c = 0; c < 4; c++) psi64[q * 4 + c] = v[c]! / n;
  }
  return { psi64, twin, weights: new Float64Array(J).fill(1 / J), source: 'random unit quaternions (no data folder)' };
}

function best<T>(reps: number, f: () => T): number {
  let t = Infinity;
  for (let k = 0; k < reps; k++) {
    const t0 = performance.now();
    f();
    t = Math.min(t, performance.now() - t0);
  }
  return t / 1000;
}

async function bestAsync(reps: number, f: () => Promise<unknown>): Promise<number> {
  let t = Infinity;
  for (let k = 0; k < reps; k++) {
    const t0 = performance.now();
    await f();
    t = Math.min(t, performance.now() - t0);
  }
  return t / 1000;
}

interface Row {
  N: number;
  ref: number;
  refNote: string;
  /** One thread, D + D* over the full rectangle. */
  wasm: number;
  /** One thread, D alone. */
  wasmD: number;
  /** One thread, the upper triangle mirrored into the lower: ordered pairs delivered per second. */
  wasmSym: number;
  /** The pool, all cores, D + D*, full rectangle. */
  pool: number;
  /** A pool of 2 workers, same work. */
  pool2: number;
}

/**
 * One thread over the whole N × N in bands of rows written in place into the kernel's memory
 * (reused from band to band): D + D* (withStar) or D alone.
 */
function runKernel(kernel: SimilarityKernel, N: number, withStar: boolean): void {
  const band = Math.max(2, Math.floor(BAND_PAIRS / N));
  const p = kernel.prepare({ i0: 0, i1: N, j0: 0, j1: N });
  const ptr = kernel.outputArea(p, 8 * band * N + 64);
  const ptrS = ptr + Math.ceil((4 * band * N) / 64) * 64;
  for (let r = 0; r < N; r += band) kernel.computeRows(p, r, Math.min(N, r + band), ptr, withStar ? ptrS : 0, N);
}

/** The pool over the whole N × N in requests of ≤ BAND_PAIRS, results in place. */
async function runPool(pool: SimilarityPool, N: number): Promise<void> {
  const reqRows = Math.max(2, Math.floor(BAND_PAIRS / N));
  for (let r = 0; r < N; r += reqRows) await pool.compute({ i0: r, i1: Math.min(N, r + reqRows), j0: 0, j1: N }, { inPlace: true });
}

async function similarityBench(): Promise<{ rows: Row[]; source: string; workers: number }> {
  const all = makeState(Math.max(...SIZES));
  const workers = Math.max(1, availableParallelism());
  const pool = await createSimilarityPoolNode({ workers, shared: true });
  const pool2 = workers === 2 ? pool : await createSimilarityPoolNode({ workers: 2, shared: true });
  const kernel = loadSimilarityKernelNodeSync();
  const symmetric = createKernelEngine();
  const rows: Row[] = [];
  try {
    for (const N of SIZES) {
      const J = all.weights.length;
      const psi64 = all.psi64.subarray(0, N * J * 4);
      const psi32 = Float32Array.from(psi64);
      const pairs = N * N;

      // TS reference, on the Float64 Ψ it is normally given (faster for it than Float32).
      const mirror = mirrorState(psi64, all.twin) as Float64Array;
      const refRows = Math.min(N, Math.max(2, Math.floor(REFERENCE_PAIRS / N)));
      const refD = new Float32Array(refRows * N);
      const refS = new Float32Array(refRows * N);
      distanceTileReference(psi64, mirror, all.weights, { i0: 0, i1: Math.min(N, 200), j0: 0, j1: Math.min(N, 200) }, refD, refS);
      const tRef = best(2, () => distanceTileReference(psi64, mirror, all.weights, { i0: 0, i1: refRows, j0: 0, j1: N }, refD, refS));
      const ref = (refRows * N) / tRef;

      // WASM, one thread (the first runs map the output memory and compile the kernel).
      kernel.setState({ psi: psi32, twin: all.twin, weights: all.weights });
      kernel.warmUp();
      runKernel(kernel, N, true);
      const wasm = pairs / best(3, () => runKernel(kernel, N, true));
      const wasmD = pairs / best(3, () => runKernel(kernel, N, false));
      // The upper triangle mirrored, as the CLI's one-thread engine computes a clip's overview.
      symmetric.setState({ psi: psi32, twin: all.twin, weights: all.weights });
      await symmetric.square(1);
      const wasmSym = pairs / (await bestAsync(3, () => symmetric.square(1)));

      // The pools on worker_threads, shared memory, results in place.
      const poolRate = async (p: SimilarityPool) => {
        p.setState({ psi: psi32, twin: all.twin, weights: all.weights });
        await runPool(p, N);
        return pairs / (await bestAsync(3, () => runPool(p, N)));
      };
      const rate = await poolRate(pool);
      const rate2 = pool2 === pool ? rate : await poolRate(pool2);

      rows.push({ N, ref, refNote: refRows < N ? `${refRows} of ${N} rows, extrapolated` : 'all rows', wasm, wasmD, wasmSym, pool: rate, pool2: rate2 });
    }
  } finally {
    pool.dispose();
    if (pool2 !== pool) pool2.dispose();
  }
  return { rows, source: all.source, workers };
}

interface CliFigure {
  frames: number;
  /** timings.similarity_ms of a fresh `npm run analyze` process. */
  ms: number;
  kernel: string;
}

/** The CLI's similarity stage as a user meets it: a fresh process, its first (and only) run. */
function cliRun(jobs: number | null): CliFigure | null {
  if (!HAS_DATA) return null;
  const out = join(mkdtempSync(join(tmpdir(), 'pp-bench-')), 'r.json');
  const args = ['--import', 'tsx', join(ROOT, 'src/cli/analyze.ts'),
    '--asf', join(DATA, 'cmu', 'asf', CLI_TRIAL.asf), '--amc', join(DATA, 'cmu', 'amc', CLI_TRIAL.amc),
    '--step', String(CLI_TRIAL.step), '--json', out, '--quiet', ...(jobs ? ['--jobs', String(jobs)] : [])];
  const r = spawnSync(process.execPath, args, { cwd: ROOT, encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`bench: the CLI failed: ${r.stderr}`);
  const j = JSON.parse(readFileSync(out, 'utf8')) as { framesUsed: number; overviewStep: number; kernel: string; timings: { similarity_ms: number } };
  return { frames: Math.ceil(j.framesUsed / j.overviewStep), ms: j.timings.similarity_ms, kernel: j.kernel };
}

/** Best of `reps` fresh CLI processes (the machine is shared: the best is the least disturbed). */
function cliBench(jobs: number | null, reps = 3): CliFigure | null {
  let bestRun: CliFigure | null = null;
  for (let k = 0; k < reps; k++) {
    const r = cliRun(jobs);
    if (r && (!bestRun || r.ms < bestRun.ms)) bestRun = r;
  }
  return bestRun;
}

/** The one-thread kernel's steady rate (D + D*, full rectangle, warm) on the CLI's frames. */
function kernelOnCliFrames(): { N: number; rate: number } | null {
  if (!HAS_DATA) return null;
  const sk = parseAsf(readFileSync(join(DATA, 'cmu', 'asf', CLI_TRIAL.asf), 'utf8'), CLI_TRIAL.asf);
  const st = bodyState(clipFromAmc(sk, parseAmc(readFileSync(join(DATA, 'cmu', 'amc', CLI_TRIAL.amc), 'utf8'), sk, CLI_TRIAL.amc)));
  const J = st.joints.length;
  const N = Math.ceil(st.nFrames / CLI_TRIAL.step);
  const psi = new Float32Array(N * J * 4);
  for (let f = 0; f < N; f++) psi.set(st.psi.subarray(f * CLI_TRIAL.step * J * 4, (f * CLI_TRIAL.step + 1) * J * 4), f * J * 4);
  const kernel = loadSimilarityKernelNodeSync();
  kernel.setState({ psi, twin: st.twin, weights: st.weights });
  kernel.warmUp();
  runKernel(kernel, N, true);
  return { N, rate: (N * N) / best(5, () => runKernel(kernel, N, true)) };
}

/** AMC parse speed on a large text made of a real trial's frames repeated (renumbered). */
function amcBench(): { mbps: number; mb: number; note: string } | null {
  if (!HAS_DATA) return null;
  const sk = parseAsf(readFileSync(join(DATA, 'cmu', 'asf', '135.asf'), 'utf8'), '135.asf');
  const text = readFileSync(join(DATA, 'cmu', 'amc', '135_02.amc'), 'utf8');
  const first = text.search(/^\d+\s*$/m);
  const header = text.slice(0, first);
  const body = text.slice(first);
  const nFrames = parseAmc(text, sk, '135_02.amc').nFrames;
  const copies = 12;
  const pieces = [header];
  for (let k = 0; k < copies; k++) {
    const offset = k * nFrames;
    pieces.push(offset === 0 ? body : body.replace(/^(\d+)(?=\s*$)/gm, (m) => String(Number(m) + offset)));
  }
  const big = pieces.join('');
  const CHUNK = 1 << 20;
  const parse = () => {
    const p = new AmcParser(sk, 'big.amc', big.length);
    for (let at = 0; at < big.length; at += CHUNK) p.push(big.slice(at, at + CHUNK));
    const m = p.finish();
    if (m.nFrames !== nFrames * copies) throw new Error(`bench: parsed ${m.nFrames} frames, expected ${nFrames * copies}`);
  };
  parse();
  const t = best(3, parse);
  const mb = Buffer.byteLength(big, 'latin1') / 1e6;
  return { mbps: mb / t, mb, note: `135_02.amc ×${copies}, ${(nFrames * copies).toLocaleString('en')} frames, pushed in 1 MiB chunks` };
}

async function main(): Promise<void> {
  const cpu = cpus()[0]?.model ?? 'unknown CPU';
  const load = loadavg().map((x) => x.toFixed(2)).join(' ');
  log(`Performance Physics bench — Node ${process.version}, ${cpu}, ${availableParallelism()} cores, load average ${load} at the start`);
  const { rows, source, workers } = await similarityBench();
  log('');
  log('D + D* over the full N × N rectangle (every ordered pair), pairs per second (best of 3; TS reference best of 2)');
  log(`Ψ: ${source}, 15 joints; WASM results written in place into reused memory`);
  const head = ['N', 'TS reference', 'WASM 1 thread', 'WASM D only', 'D+D* / D', 'upper + mirror', `pool ${workers} (shared)`, 'wasm/ref', 'pool/wasm'];
  const table = rows.map((r) => [
    String(r.N), `${fmtM(r.ref)} (${r.refNote})`, fmtM(r.wasm), fmtM(r.wasmD), `${(r.wasmD / r.wasm).toFixed(2)}×`, fmtM(r.wasmSym), fmtM(r.pool),
    `${(r.wasm / r.ref).toFixed(1)}×`, `${(r.pool / r.wasm).toFixed(2)}×`,
  ]);
  const widths = head.map((h, c) => Math.max(h.length, ...table.map((t) => t[c]!.length)));
  const line = (cells: string[]) => cells.map((s, c) => (c === 0 ? s.padStart(widths[c]!) : s.padEnd(widths[c]!))).join(' │ ');
  log(line(head));
  log(widths.map((w) => '─'.repeat(w)).join('─┼─'));
  for (const t of table) log(line(t));
  log('  D+D* / D: the time of D and D* together over the time of D alone (one thread).');
  log('  upper + mirror: D and D* of every ordered pair from the upper triangle copied across, as the CLI does.');

  const geo = (f: (r: Row) => number) => Math.exp(rows.reduce((a, r) => a + Math.log(f(r)), 0) / rows.length);

  const amc = amcBench();
  log('');
  if (amc) log(`AMC parse (AmcParser): ${amc.mbps.toFixed(1)} MB/s on ${amc.mb.toFixed(1)} MB (${amc.note}; best of 3)`);
  else log('AMC parse: skipped (no data folder; set PP_DATA_DIR)');

  // The CLI, end to end, against the kernel on the same frames.
  const kernelCli = kernelOnCliFrames();
  const cli = cliBench(null);
  const cli1 = cliBench(1);
  log('');
  if (kernelCli && cli && cli1) {
    const rate = (f: CliFigure) => (f.frames * f.frames) / (f.ms / 1000);
    log(`CLI similarity stage, ${CLI_TRIAL.amc} at --step ${CLI_TRIAL.step} (${cli.frames} frames), a fresh process each time (best of 3):`);
    log(`  default (${cli.kernel}): ${cli.ms.toFixed(1)} ms = ${fmtM(rate(cli))} ordered pairs/s`);
    log(`  --jobs 1 (${cli1.kernel}): ${cli1.ms.toFixed(1)} ms = ${fmtM(rate(cli1))} ordered pairs/s`);
    log(`  kernel, one thread, D + D* over the full ${kernelCli.N} × ${kernelCli.N}, warm: ${fmtM(kernelCli.rate)} pairs/s`);
    log(`  (the CLI computes the upper triangle and mirrors it; its figure includes starting the kernel and mapping fresh memory)`);
    log(`cli similarity / kernel, one thread: ${(rate(cli1) / kernelCli.rate).toFixed(2)}`);
    log(`cli similarity / kernel: ${(rate(cli) / kernelCli.rate).toFixed(2)}`);
  } else {
    log('CLI similarity stage: skipped (no data folder; set PP_DATA_DIR)');
  }

  log('');
  log(`D + D* / D alone, one thread (geometric mean over N): ${geo((r) => r.wasmD / r.wasm).toFixed(2)}`);
  log(`D + D* one thread (geometric mean over N): ${fmtM(geo((r) => r.wasm))} ordered pairs/s`);
  log(`pool speedup 2 workers / 1 thread: ${geo((r) => r.pool2 / r.wasm).toFixed(1)}`);
  // One number for the README: the geometric mean of the per-N one-thread ratios.
  const speedup = geo((r) => r.wasm / r.ref);
  log(`(last line: geometric mean over N = ${rows.map((r) => r.N).join(', ')} of WASM one thread / TS reference, D and D* together)`);
  log(`similarity speedup wasm/reference: ${speedup.toFixed(1)}`);
}

await main();
