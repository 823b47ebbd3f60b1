/**
 * `npm run bench`: throughput of D + D* (TS reference, WASM on one thread, the worker pool on
 * Node worker_threads with the same .wasm) for N = 2000, 5000, 10000, and AMC parse speed, all
 * in one process on the same data. Ratios matter more than absolute numbers: the machine is
 * shared. The last line is the one-thread WASM/reference speedup.
 *
 * Outputs are written into reused buffers: fresh memory's page faults would otherwise be what
 * is measured (on this machine about 2.5 ms per MB, more than the kernel needs to fill it).
 */
import { existsSync, readFileSync } from 'node:fs';
import { availableParallelism, cpus } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { AmcParser, parseAmc } from '../src/mocap/amc';
import { parseAsf } from '../src/mocap/asf';
import { clipFromAmc } from '../src/mocap/clip';
import { bodyState, mirrorState } from '../src/mocap/state';
import { createSimilarityPoolNode, loadSimilarityKernelNodeSync } from '../src/similarity/kernelNode';
import { distanceTileReference } from '../src/similarity/reference';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const DATA = process.env.PP_DATA_DIR ? resolve(process.env.PP_DATA_DIR) : join(ROOT, '..', 'shared', 'data');
const HAS_DATA = existsSync(join(DATA, 'cmu', 'amc'));
const SIZES = [2000, 5000, 10000];
/** Pairs the reference computes per size at most; larger sizes run a subset of rows. */
const REFERENCE_PAIRS = 4_000_000;
/** Rows per kernel band (reused output buffers) and per pool request. */
const BAND_PAIRS = 4_000_000;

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
  wasm: number;
  wasmD: number;
  pool: number;
}

async function similarityBench(): Promise<{ rows: Row[]; source: string; workers: number }> {
  const all = makeState(Math.max(...SIZES));
  const workers = Math.max(1, availableParallelism());
  const pool = await createSimilarityPoolNode({ workers, shared: true });
  const kernel = loadSimilarityKernelNodeSync();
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

      // WASM, one thread: the whole N × N in bands of rows through reused buffers.
      kernel.setState({ psi: psi32, twin: all.twin, weights: all.weights });
      kernel.warmUp();
      const band = Math.max(2, Math.floor(BAND_PAIRS / N));
      const bandD = new Float32Array(band * N).fill(0);
      const bandS = new Float32Array(band * N).fill(0);
      const full = { i0: 0, i1: N, j0: 0, j1: N };
      const runWasm = (withStar: boolean) => {
        const p = kernel.prepare(full);
        for (let r = 0; r < N; r += band) kernel.computeRowsInto(p, r, Math.min(N, r + band), bandD, withStar ? bandS : null, 0);
      };
      runWasm(true);
      const wasm = pairs / best(3, () => runWasm(true));
      const wasmD = pairs / best(3, () => runWasm(false));

      // The pool on worker_threads, shared memory: requests of ≤ BAND_PAIRS rows, reused outputs.
      pool.setState({ psi: psi32, twin: all.twin, weights: all.weights });
      const reqRows = Math.max(2, Math.floor(BAND_PAIRS / N));
      const out = { D: new Float32Array(reqRows * N).fill(0), Dstar: new Float32Array(reqRows * N).fill(0) };
      const runPool = async () => {
        for (let r = 0; r < N; r += reqRows) await pool.compute({ i0: r, i1: Math.min(N, r + reqRows), j0: 0, j1: N }, { out });
      };
      await runPool();
      const poolRate = pairs / (await bestAsync(3, runPool));

      rows.push({ N, ref, refNote: refRows < N ? `${refRows} of ${N} rows, extrapolated` : 'all rows', wasm, wasmD, pool: poolRate });
    }
  } finally {
    pool.dispose();
  }
  return { rows, source: all.source, workers };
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
  log(`Performance Physics bench — Node ${process.version}, ${cpu}, ${availableParallelism()} cores`);
  const { rows, source, workers } = await similarityBench();
  log('');
  log('D + D* together over the full N × N rectangle (every ordered pair), pairs per second (best of 3; TS reference best of 2)');
  log(`Ψ: ${source}, 15 joints`);
  const head = ['N', 'TS reference', 'WASM 1 thread', `pool ${workers} workers (shared)`, 'wasm/ref', 'pool/wasm', 'WASM D only'];
  const table = rows.map((r) => [
    String(r.N), `${fmtM(r.ref)} (${r.refNote})`, fmtM(r.wasm), fmtM(r.pool),
    `${(r.wasm / r.ref).toFixed(1)}×`, `${(r.pool / r.wasm).toFixed(2)}×`, fmtM(r.wasmD),
  ]);
  const widths = head.map((h, c) => Math.max(h.length, ...table.map((t) => t[c]!.length)));
  const line = (cells: string[]) => cells.map((s, c) => (c === 0 ? s.padStart(widths[c]!) : s.padEnd(widths[c]!))).join(' │ ');
  log(line(head));
  log(widths.map((w) => '─'.repeat(w)).join('─┼─'));
  for (const t of table) log(line(t));

  const amc = amcBench();
  log('');
  if (amc) log(`AMC parse (AmcParser): ${amc.mbps.toFixed(1)} MB/s on ${amc.mb.toFixed(1)} MB (${amc.note}; best of 3)`);
  else log('AMC parse: skipped (no data folder; set PP_DATA_DIR)');

  // One number for the README: the geometric mean of the per-N one-thread ratios.
  const speedup = Math.exp(rows.reduce((a, r) => a + Math.log(r.wasm / r.ref), 0) / rows.length);
  log(`(last line: geometric mean over N = ${rows.map((r) => r.N).join(', ')} of WASM one thread / TS reference, D and D* together)`);
  log(`similarity speedup wasm/reference: ${speedup.toFixed(1)}`);
}

await main();
