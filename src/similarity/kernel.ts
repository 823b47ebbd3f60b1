/**
 * Loader and driver of the WebAssembly similarity kernel (workers/wasm/similarity.ts), usable
 * in Node and in the browser (no DOM, no fs). It lays out the kernel's linear memory, packs
 * each tile's columns once and calls the kernel in row chunks: V8 does not tier a WASM
 * function up in the middle of a call, and short calls let a worker notice a cancel.
 *
 * Two modes:
 * - own memory (similarity.wasm): `setState` copies Ψ in, `tile` fills caller arrays.
 * - shared memory (similarity.shared.wasm + a shared WebAssembly.Memory): several kernels, one
 *   per worker, read one Ψ and write straight into one output region (`attachState`,
 *   `prepare` + `computeRows`); the pool decides where everything lives.
 */
import { firstUpperColumn, tileShape, type TileRequest } from './tile';
import { align64 } from '../lib/constants';

export type { TileRequest } from './tile';

/** What the kernel needs of a body state (docs/conventions.md §2–3). */
export interface KernelState {
  /** nFrames × nJoints × 4 quaternions (w, x, y, z). */
  psi: Float32Array | Float64Array;
  /** Mirror twin of each joint (itself for axial joints); must be an involution. */
  twin: Int32Array | ArrayLike<number>;
  /** Per-joint weights, ≥ 0 (normally summing to 1). */
  weights: Float64Array | Float32Array | ArrayLike<number>;
  /** Defaults to weights.length. */
  nJoints?: number;
}

interface KernelExports {
  memory: WebAssembly.Memory;
  heapBase(): number;
  packColumns(psi: number, J: number, order: number, nTerms: number, j0: number, step: number, cols: number, dst: number): void;
  packRows(psi: number, J: number, order: number, weights: number, nTerms: number, i0: number, step: number, rows: number, dst: number): void;
  tileRows(rowBuf: number, nAxial: number, nPairs: number, rows: number, colBuf: number, cols: number, outD: number, outS: number, outStride: number, wsum: number, diag: number): void;
  tileRowsD(rowBuf: number, nTerms: number, rows: number, colBuf: number, cols: number, outD: number, outStride: number, wsum: number, diag: number): void;
  mirrorRows(m: number, n: number, stride: number, r0: number, r1: number): void;
}

const PAGE = 65536;
/** Rows per kernel call are capped so the row buffer stays in L1/L2. */
const MAX_CHUNK_ROWS = 256;
/** Packed columns per panel: 128 KiB, a quarter of a small L2. */
const PANEL_BYTES = 128 << 10;
/** Pairs per chunk for callers that check for cancellation between chunks (~2 ms of work). */
const CHUNK_PAIRS = 1 << 18;
/** Pairs per call when results are copied out: the chunk output then stays in L2. */
const COPY_CHUNK_PAIRS = 1 << 16;

/** `diag` for whole rows: far left of any column. */
const ALL_COLUMNS = -(2 ** 30);

/** The joint visiting order of the kernel: axial joints, then each limb joint and its twin. */
export interface TermPlan {
  nJoints: number;
  nAxial: number;
  nPairs: number;
  /** Joint index of each term. */
  order: Int32Array;
  /** Weight of each term's joint (applied to the row side). */
  termWeights: Float32Array;
  /** Σ weights. */
  wsum: number;
}

export function planTerms(twin: ArrayLike<number>, weights: ArrayLike<number>, nJoints = weights.length): TermPlan {
  const J = nJoints;
  if (!Number.isInteger(J) || J <= 0) throw new Error(`similarity kernel: nJoints must be a positive integer, got ${J}`);
  if (twin.length !== J) throw new Error(`similarity kernel: twin has ${twin.length} entries, expected ${J} (one per joint)`);
  if (weights.length !== J) throw new Error(`similarity kernel: weights has ${weights.length} entries, expected ${J} (one per joint)`);
  const axial: number[] = [];
  const pairs: number[] = [];
  let wsum = 0;
  for (let k = 0; k < J; k++) {
    const t = twin[k]!;
    if (!Number.isInteger(t) || t < 0 || t >= J) throw new Error(`similarity kernel: twin[${k}] = ${t} is not a joint index (0..${J - 1})`);
    if (twin[t] !== k) throw new Error(`similarity kernel: twin is not an involution (twin[${k}] = ${t} but twin[${t}] = ${twin[t]})`);
    const w = weights[k]!;
    if (!(w >= 0) || !Number.isFinite(w)) throw new Error(`similarity kernel: weight of joint ${k} is ${w}; weights must be finite and ≥ 0`);
    wsum += w;
    if (t === k) axial.push(k);
    else if (k < t) pairs.push(k, t);
  }
  const order = Int32Array.from([...axial, ...pairs]);
  const termWeights = Float32Array.from(order, (k) => weights[k]!);
  return { nJoints: J, nAxial: axial.length, nPairs: pairs.length / 2, order, termWeights, wsum };
}

/** Bytes of per-kernel scratch (plan, packed columns, packed rows) for tiles `cols` wide. */
export function kernelScratchBytes(cols: number, nJoints: number): number {
  return align64(nJoints * 8) + align64(Math.ceil(cols / 4) * nJoints * 64) + align64(MAX_CHUNK_ROWS * nJoints * 16);
}

/** Rows per kernel call for tiles `cols` wide. */
export function chunkRowsFor(cols: number, pairs = CHUNK_PAIRS): number {
  const r = Math.floor(pairs / Math.max(1, cols));
  return Math.max(2, Math.min(MAX_CHUNK_ROWS, r - (r & 1)));
}

function checkTile(req: TileRequest, nFrames: number): { rows: number; cols: number; step: number } {
  const step = req.step ?? 1;
  if (!Number.isInteger(step) || step < 1) throw new Error(`tile: step must be a positive integer, got ${step}`);
  for (const k of ['i0', 'i1', 'j0', 'j1'] as const) {
    const v = req[k];
    if (!Number.isInteger(v)) throw new Error(`tile: ${k} must be an integer, got ${v}`);
  }
  if (req.i0 < 0 || req.j0 < 0 || req.i1 > nFrames || req.j1 > nFrames || req.i1 < req.i0 || req.j1 < req.j0) {
    throw new Error(`tile [${req.i0}, ${req.i1}) × [${req.j0}, ${req.j1}) is outside the ${nFrames} frames of the state`);
  }
  return { ...tileShape(req), step };
}

/** A tile whose columns are packed in a scratch area (from SimilarityKernel.prepare). */
export interface PreparedTile {
  i0: number;
  step: number;
  rows: number;
  cols: number;
  /** Upper requests: row r needs columns ≥ r + shift (firstUpperColumn); null: whole rows. */
  shift: number | null;
  plan: TermPlan;
  scratch: number;
  colBuf: number;
  rowBuf: number;
  /** First byte after the scratch. */
  end: number;
}

export class SimilarityKernel {
  readonly memory: WebAssembly.Memory;
  /** True when the memory is a shared one imported from the host. */
  readonly shared: boolean;
  private readonly x: KernelExports;
  private readonly base: number;
  private plan: TermPlan | null = null;
  private psiPtr = 0;
  private frames = 0;
  /** Where the plan/columns/rows scratch lives (own mode: after Ψ; shared mode: per call). */
  private scratchPtr = 0;

  constructor(instance: WebAssembly.Instance, memory: WebAssembly.Memory, shared: boolean) {
    this.x = instance.exports as unknown as KernelExports;
    this.memory = memory;
    this.shared = shared;
    this.base = align64(this.x.heapBase());
  }

  /** First byte of memory not used by the module's static data. */
  get heapBase(): number { return this.base; }
  get nFrames(): number { return this.frames; }
  get nJoints(): number { return this.plan?.nJoints ?? 0; }

  private ensure(bytes: number): void {
    const have = this.memory.buffer.byteLength;
    if (bytes > have) this.memory.grow(Math.ceil((bytes - have) / PAGE));
  }

  /** Copies Ψ into the kernel's memory (own-memory mode, or into a shared memory at `base`). */
  setState(s: KernelState): void {
    const plan = planTerms(s.twin, s.weights, s.nJoints ?? s.weights.length);
    const J = plan.nJoints;
    if (s.psi.length % (J * 4) !== 0) throw new Error(`similarity kernel: psi has ${s.psi.length} values, not a multiple of ${J} joints × 4`);
    const n = s.psi.length / (J * 4);
    this.psiPtr = this.base;
    this.ensure(this.psiPtr + s.psi.length * 4);
    new Float32Array(this.memory.buffer, this.psiPtr, s.psi.length).set(s.psi);
    this.plan = plan;
    this.frames = n;
    this.scratchPtr = align64(this.psiPtr + s.psi.length * 4);
  }

  /** Uses a Ψ (nFrames × J × 4 f32) that is already in the (shared) memory at `psiPtr`. */
  attachState(psiPtr: number, nFrames: number, twin: ArrayLike<number>, weights: ArrayLike<number>): void {
    if (psiPtr % 16 !== 0 || psiPtr < this.base) throw new Error(`similarity kernel: psi pointer ${psiPtr} must be 16-aligned and ≥ ${this.base}`);
    const plan = planTerms(twin, weights);
    if (psiPtr + nFrames * plan.nJoints * 16 > this.memory.buffer.byteLength) throw new Error('similarity kernel: psi lies outside the memory');
    this.plan = plan;
    this.psiPtr = psiPtr;
    this.frames = nFrames;
    this.scratchPtr = 0; // the caller (a pool) lays out the rest
  }

  /**
   * Packs a tile's columns (and the term plan) into `scratch` (kernelScratchBytes(cols, J)
   * bytes; default: the kernel's own area after Ψ). The result stays valid until this kernel's
   * next prepare/setState or until someone else writes the scratch.
   */
  prepare(req: TileRequest, scratch = this.scratchPtr): PreparedTile {
    const plan = this.plan;
    if (!plan) throw new Error('similarity kernel: no state (call setState or attachState first)');
    if (this.shared && scratch === 0) throw new Error('similarity kernel: with a shared memory the caller must give a scratch area');
    if (scratch % 64 !== 0) throw new Error(`similarity kernel: scratch pointer ${scratch} must be 64-aligned`);
    const { rows, cols, step } = checkTile(req, this.frames);
    const J = plan.nJoints;
    const bytes = kernelScratchBytes(cols, J);
    this.ensure(scratch + bytes);
    const buf = this.memory.buffer;
    new Int32Array(buf, scratch, J).set(plan.order);
    new Float32Array(buf, scratch + J * 4, J).set(plan.termWeights);
    const colBuf = scratch + align64(J * 8);
    const rowBuf = colBuf + align64(Math.ceil(cols / 4) * J * 64);
    if (cols > 0) this.x.packColumns(this.psiPtr, J, scratch, J, req.j0, step, cols, colBuf);
    const shift = req.upper ? firstUpperColumn(req, 0) : null;
    return { i0: req.i0, step, rows, cols, shift, plan, scratch, colBuf, rowBuf, end: scratch + bytes };
  }

  /**
   * Rows [r0, r1) of a prepared tile straight into memory: D at `outD`, D* at `outS` (0: D
   * only); tile row r lands at out + (r − r0)·outStride floats. Upper requests fill each row
   * from its first wanted column on and never write the cells further left. The kernel is
   * called in bands of at most MAX_CHUNK_ROWS rows and one L2-sized panel of columns: short
   * calls pick up V8's optimised code as soon as it exists, and callers wanting cancellation
   * points pass short ranges.
   */
  computeRows(p: PreparedTile, r0: number, r1: number, outD: number, outS: number, outStride = p.cols): void {
    if (r0 < 0 || r1 > p.rows || r1 < r0) throw new Error(`tile rows [${r0}, ${r1}) outside 0..${p.rows}`);
    if (outD % 4 !== 0 || outS % 4 !== 0) throw new Error('similarity kernel: output pointers must be 4-aligned');
    if (p.cols === 0) return;
    const { plan } = p;
    const J = plan.nJoints;
    const strideBytes = outStride * 4;
    // Column panels small enough to stay in L2 while every row of the chunk passes over them:
    // without them each row streams all packed columns (2.4 MB for N = 10 000).
    const panel = Math.max(4, PANEL_BYTES / (J * 16)) & ~3;
    for (let r = r0; r < r1; r += MAX_CHUNK_ROWS) {
      const n = Math.min(MAX_CHUNK_ROWS, r1 - r);
      const first = p.shift === null ? 0 : Math.max(0, r + p.shift);
      if (first >= p.cols) break; // upper: this row and all below want nothing
      this.x.packRows(this.psiPtr, J, p.scratch, p.scratch + J * 4, J, p.i0 + r * p.step, p.step, n, p.rowBuf);
      const od = outD + (r - r0) * strideBytes;
      const os = outS + (r - r0) * strideBytes;
      // Panels start on a multiple of 4 so each call's blocks line up with the packed blocks.
      for (let c = first & ~3; c < p.cols; c += panel) {
        const w = Math.min(panel, p.cols - c);
        const cb = p.colBuf + (c >> 2) * J * 64;
        const diag = p.shift === null ? ALL_COLUMNS : r + p.shift - c;
        if (outS !== 0) this.x.tileRows(p.rowBuf, plan.nAxial, plan.nPairs, n, cb, w, od + c * 4, os + c * 4, outStride, plan.wsum, diag);
        else this.x.tileRowsD(p.rowBuf, J, n, cb, w, od + c * 4, outStride, plan.wsum, diag);
      }
    }
  }

  /**
   * `bytes` of output space right after a prepared tile's scratch (a 64-aligned pointer), the
   * memory grown to hold it; valid until the next prepare or setState. For results read in
   * place (`view`): a memory reused from call to call costs no fresh page faults.
   */
  outputArea(p: PreparedTile, bytes: number): number {
    const ptr = align64(p.end);
    this.ensure(ptr + bytes);
    return ptr;
  }

  /**
   * D and D* are symmetric: copies the upper parts of rows [r0, r1) of the square n × n f32
   * matrix at `ptr` (this kernel's memory, row stride `stride` floats) into the lower
   * triangle, M[x][c] = M[c][x] for c in [r0, r1), x > c. Reads those rows only and writes
   * cells nobody else writes, so each worker mirrors its own rows when it has them; rows
   * [0, n) fill the whole lower triangle.
   */
  mirrorRows(ptr: number, n: number, r0 = 0, r1 = n, stride = n): void {
    if (ptr % 4 !== 0 || r0 < 0 || r1 > n || ptr + n * stride * 4 > this.memory.buffer.byteLength) {
      throw new Error(`similarity kernel: mirrorRows of rows [${r0}, ${r1}) of an ${n} × ${n} matrix at ${ptr} is outside the memory`);
    }
    if (r1 > r0) this.x.mirrorRows(ptr, n, stride, r0, r1);
  }

  /** Float32 view of the kernel's memory (make a new one after the memory grew). */
  view(ptr: number, length: number): Float32Array {
    return new Float32Array(this.memory.buffer, ptr, length);
  }

  /**
   * Rows [r0, r1) of a prepared tile (own memory) into JS arrays at element `offset`, through
   * a chunk buffer placed after the scratch: memory use is O(cols), never O(rows × cols).
   */
  computeRowsInto(p: PreparedTile, r0: number, r1: number, outD: Float32Array, outDstar: Float32Array | null, offset = 0): void {
    const cols = p.cols;
    if (cols === 0 || r1 <= r0) return;
    const need = offset + (r1 - r0) * cols;
    if (outD.length < need || (outDstar && outDstar.length < need)) throw new Error(`tile: output arrays hold fewer than the ${need} values needed`);
    const chunk = chunkRowsFor(cols, COPY_CHUNK_PAIRS);
    const ptrD = align64(p.end);
    const ptrS = ptrD + align64(chunk * cols * 4);
    this.ensure(ptrS + chunk * cols * 4);
    for (let r = r0; r < r1; r += chunk) {
      const n = Math.min(chunk, r1 - r);
      this.computeRows(p, r, r + n, ptrD, outDstar ? ptrS : 0, cols);
      const buf = this.memory.buffer;
      const at = offset + (r - r0) * cols;
      if (p.shift === null) {
        outD.set(new Float32Array(buf, ptrD, n * cols), at);
        if (outDstar) outDstar.set(new Float32Array(buf, ptrS, n * cols), at);
        continue;
      }
      // Upper: copy each row from its first wanted column (the rest of the buffer is stale).
      for (let k = 0; k < n; k++) {
        const from = Math.min(cols, Math.max(0, r + k + p.shift));
        const len = cols - from;
        if (len === 0) break;
        outD.set(new Float32Array(buf, ptrD + (k * cols + from) * 4, len), at + k * cols + from);
        if (outDstar) outDstar.set(new Float32Array(buf, ptrS + (k * cols + from) * 4, len), at + k * cols + from);
      }
    }
  }

  /**
   * Fills outD (and outDstar unless null) with the tile, row-major rows × cols
   * (tileShape(req)). Own memory only; memory use is O(cols).
   */
  tile(req: TileRequest, outD: Float32Array, outDstar: Float32Array | null, onProgress?: (rowsDone: number, rows: number) => void): void {
    if (this.shared) throw new Error('similarity kernel: tile() needs own memory; with a shared memory use prepare/computeRows');
    const p = this.prepare(req);
    const n = p.rows * p.cols;
    if (outD.length < n) throw new Error(`tile: outD holds ${outD.length} values, the tile has ${p.rows} × ${p.cols}`);
    if (outDstar && outDstar.length < n) throw new Error(`tile: outDstar holds ${outDstar.length} values, the tile has ${p.rows} × ${p.cols}`);
    if (n === 0) return;
    // Progress granularity: about 64 reports per tile, each at least a chunk of rows.
    const step = Math.max(chunkRowsFor(p.cols, COPY_CHUNK_PAIRS), Math.ceil(p.rows / 64));
    for (let r = 0; r < p.rows; r += step) {
      const r1 = Math.min(p.rows, r + step);
      this.computeRowsInto(p, r, r1, outD, outDstar, r * p.cols);
      onProgress?.(r1, p.rows);
    }
  }

  /**
   * Runs the kernel on a small tile until V8 has had reason to optimise it, so timed or
   * latency-sensitive calls do not run on the baseline compiler.
   */
  warmUp(rounds = 30): void {
    // With a shared memory laid out by a pool (attachState) there is no scratch of its own:
    // the pool's workers warm up on their first chunks.
    if (!this.plan || this.frames === 0 || this.scratchPtr === 0) return;
    const n = Math.min(this.frames, 64);
    const p = this.prepare({ i0: 0, i1: n, j0: 0, j1: n });
    const out = align64(p.end);
    this.ensure(out + n * n * 8);
    const upper = this.prepare({ i0: 0, i1: n, j0: 0, j1: n, upper: true }, align64(out + n * n * 8));
    this.ensure(upper.end);
    for (let k = 0; k < rounds; k++) {
      this.computeRows(p, 0, n, out, out + n * n * 4);
      this.computeRows(p, 0, n, out, 0);
      this.computeRows(upper, 0, n, out, out + n * n * 4);
      this.mirrorRows(out, n);
    }
  }
}

/**
 * Runs every kernel function of `module` (similarity.wasm or similarity.shared.wasm) on a
 * throwaway instance with a small memory of its own, so that V8 has optimised code for the
 * module's real instances before their first request: what an idle worker does at start.
 */
export function warmUpModule(module: WebAssembly.Module): void {
  const shared = importsMemory(module);
  // The shared module declares a maximum; a smaller one is a valid import.
  const memory = shared ? new WebAssembly.Memory({ initial: 8, maximum: 64, shared: true }) : undefined;
  const k = instantiateFromModule(module, memory);
  // One axial joint and one twin pair: both loops of the D + D* kernel run.
  const frames = 64;
  const psi = new Float32Array(frames * 3 * 4);
  for (let i = 0; i < frames * 3; i++) {
    const a = 0.05 * i;
    psi.set([Math.cos(a), Math.sin(a), 0, 0], i * 4);
  }
  k.setState({ psi, twin: [0, 2, 1], weights: [1 / 3, 1 / 3, 1 / 3] });
  k.warmUp();
}

function importsMemory(module: WebAssembly.Module): boolean {
  return WebAssembly.Module.imports(module).some((i) => i.kind === 'memory');
}

function importsFor(module: WebAssembly.Module, memory?: WebAssembly.Memory): WebAssembly.Imports {
  const wantsMemory = importsMemory(module);
  if (wantsMemory && !memory) throw new Error('similarity kernel: this module (similarity.shared.wasm) imports its memory; pass a shared WebAssembly.Memory');
  if (!wantsMemory && memory) throw new Error('similarity kernel: a memory was given but this module has its own; use similarity.shared.wasm');
  return wantsMemory ? { env: { memory: memory! } } : {};
}

function wrap(instance: WebAssembly.Instance, memory?: WebAssembly.Memory): SimilarityKernel {
  return new SimilarityKernel(instance, memory ?? (instance.exports as unknown as KernelExports).memory, memory !== undefined);
}

/**
 * Instantiates the kernel. `source`: the bytes or a compiled module of similarity.wasm, or,
 * with `memory` (a shared WebAssembly.Memory), of similarity.shared.wasm.
 */
export async function instantiateSimilarityKernel(source: BufferSource | WebAssembly.Module, memory?: WebAssembly.Memory): Promise<SimilarityKernel> {
  const module = source instanceof WebAssembly.Module ? source : await WebAssembly.compile(source);
  // Asynchronous instantiation: browsers restrict the synchronous one on the main thread.
  return wrap(await WebAssembly.instantiate(module, importsFor(module, memory)), memory);
}

/** Synchronous variant for a compiled module (Node, workers). */
export function instantiateFromModule(module: WebAssembly.Module, memory?: WebAssembly.Memory): SimilarityKernel {
  return wrap(new WebAssembly.Instance(module, importsFor(module, memory)), memory);
}
