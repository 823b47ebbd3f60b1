/**
 * The CLI's source of D and D*: the WebAssembly kernel (the same .wasm the page runs), either
 * as a pool of worker_threads (one per core by default) or as one kernel on the calling
 * thread (a corpus worker, or `--jobs 1`).
 *
 * Results are views of the kernel's memory, valid until the engine's next call: a memory that
 * is reused from call to call (and from trial to trial) costs no fresh page faults, which on
 * some machines cost more than the arithmetic (docs/similarity-kernel.md §3).
 */
import { instantiateFromModule, type SimilarityKernel } from '../similarity/kernel';
import { createSimilarityPoolNode, loadSimilarityKernelNodeSync, prefaultMemory, similarityModuleNode } from '../node/kernelNode';
import { sharedSimilarityMemory, type SimilarityPool } from '../similarity/pool';
import type { TileRequest } from '../similarity/tile';

export interface EngineState {
  psi: Float32Array;
  twin: Int32Array;
  weights: Float64Array;
}

/** Row-major rows × cols views, valid until the engine's next call. */
export interface EngineResult {
  D: Float32Array;
  Dstar: Float32Array;
  rows: number;
  cols: number;
}

export interface DistanceEngine {
  /** What computes, for the report: `wasm-simd` or `wasm-simd, 2 workers`. */
  readonly name: string;
  setState(s: EngineState): void;
  /**
   * D and D* of frames 0, step, 2·step, … against each other: n × n and symmetric. Only the
   * upper triangle is computed; the lower one is copied from it.
   */
  square(step: number): Promise<EngineResult>;
  /** A rectangle of frame pairs (`upper` honoured). */
  rect(req: TileRequest): Promise<EngineResult>;
  /**
   * Maps `bytes` of result memory ahead of time on another thread, in parallel with whatever
   * the caller does meanwhile (not createKernelEngine's own memory, which no other thread sees).
   */
  reserve(bytes: number): Promise<void>;
  /**
   * Stops its threads; resolves once they are stopped (a pool still starting is stopped when
   * it is up, so that the process does not end in the middle of its start).
   */
  dispose(): Promise<void>;
}

/** Bytes of kernel memory for a result of `cells` D and D* cells over a state (and scratch). */
export function resultBytes(cells: number, nFrames: number, nJoints: number): number {
  return 8 * cells + 16 * nFrames * nJoints + (4 << 20);
}

/** How long dispose() waits at most for a pool that is still starting. */
const DISPOSE_WAIT_MS = 10_000;

/** Rows per band of a square result on one thread: what was just computed is mirrored while in cache. */
const MIRROR_BAND = 256;

/** One kernel on this thread; its memory grows to the largest result and is reused. */
export function createKernelEngine(kernel: SimilarityKernel = loadSimilarityKernelNodeSync()): DistanceEngine {
  let frames = 0;
  let warm = false;
  const run = (req: TileRequest, symmetric: boolean): EngineResult => {
    const p = kernel.prepare(symmetric ? { ...req, upper: true } : req);
    const n = p.rows * p.cols;
    const ptr = kernel.outputArea(p, 8 * n + 64);
    const ptrS = ptr + Math.ceil((4 * n) / 64) * 64;
    if (!symmetric) kernel.computeRows(p, 0, p.rows, ptr, ptrS, p.cols);
    for (let r = 0; symmetric && r < p.rows; r += MIRROR_BAND) {
      const e = Math.min(p.rows, r + MIRROR_BAND);
      kernel.computeRows(p, r, e, ptr + r * p.cols * 4, ptrS + r * p.cols * 4, p.cols);
      kernel.mirrorRows(ptr, p.rows, r, e);
      kernel.mirrorRows(ptrS, p.rows, r, e);
    }
    return { D: kernel.view(ptr, n), Dstar: kernel.view(ptrS, n), rows: p.rows, cols: p.cols };
  };
  return {
    name: 'wasm-simd',
    setState(s) {
      kernel.setState({ psi: s.psi, twin: s.twin, weights: s.weights });
      frames = kernel.nFrames;
      // The first call into a WASM function compiles it; do that on a small tile.
      if (!warm) { kernel.warmUp(); warm = true; }
    },
    square: async (step) => run({ i0: 0, i1: frames, j0: 0, j1: frames, step }, true),
    rect: async (req) => run(req, false),
    reserve: async () => {},
    dispose: async () => {},
  };
}

/**
 * A shared memory whose pages another thread maps ahead of time (`reserve`), while this one
 * parses. `settle` stops that thread where it is and waits for it: pages being mapped must
 * not be written meanwhile, and the pages it did not reach fault in as the kernels write them.
 */
function mappedMemory(): { memory: WebAssembly.Memory; reserve(bytes: number): Promise<void>; settle(): Promise<void> } {
  const memory = sharedSimilarityMemory();
  let mapped: Promise<void> = Promise.resolve();
  let mapping: AbortController | null = null;
  return {
    memory,
    reserve(bytes) {
      mapping = new AbortController();
      mapped = prefaultMemory(memory, bytes, mapping.signal);
      return mapped;
    },
    settle() {
      mapping?.abort();
      return mapped;
    },
  };
}

/** A kernel on this thread over `memory` (shared, so that another thread can map it). */
function kernelOnMemory(memory: WebAssembly.Memory): DistanceEngine {
  return createKernelEngine(instantiateFromModule(similarityModuleNode(true), memory));
}

/**
 * One kernel on this thread, as createKernelEngine, on a memory that `reserve` has mapped on
 * another thread while the caller parses: the one-thread command line (docs/similarity-kernel.md §3).
 */
export function createMappedKernelEngine(): DistanceEngine {
  const m = mappedMemory();
  const here = kernelOnMemory(m.memory);
  return {
    name: here.name,
    setState: (s) => here.setState(s),
    square: async (step) => { await m.settle(); return here.square(step); },
    rect: async (req) => { await m.settle(); return here.rect(req); },
    reserve: (bytes) => m.reserve(bytes),
    dispose: () => here.dispose(),
  };
}

/**
 * A pool of `workers` worker_threads sharing one memory. Returned at once: the workers load
 * while the caller parses. A call made before they are all up does not wait for them: it runs
 * on this thread, with a kernel on the same (mapped) memory, which is quicker than waiting for
 * threads still starting (docs/similarity-kernel.md §5). If they cannot start, that kernel
 * takes over for good (`onFallback` says why).
 */
export function createPoolEngine(workers: number, onFallback: (why: string) => void = () => {}): DistanceEngine {
  const m = mappedMemory();
  let pool: SimilarityPool | null = null;
  let failed = false;
  const starting = createSimilarityPoolNode({ workers, shared: true, memory: m.memory }).then(
    (p) => { pool = p; },
    (e: unknown) => { failed = true; onFallback(e instanceof Error ? e.message : String(e)); },
  );
  let here: DistanceEngine | null = null;
  let state: EngineState | null = null;
  let poolState: EngineState | null = null;
  let hereState: EngineState | null = null;
  let ranHere = false;
  let ranOnPool = false;
  const ready = async (): Promise<SimilarityPool | DistanceEngine> => {
    await m.settle();
    if (pool) {
      if (state && poolState !== state) { pool.setState(state); poolState = state; }
      ranOnPool = true;
      return pool;
    }
    ranHere = true;
    // The pool and this kernel take turns on one memory: each call is awaited before the next.
    here ??= kernelOnMemory(m.memory);
    if (state && hereState !== state) { here.setState(state); hereState = state; }
    return here;
  };
  const isPool = (x: SimilarityPool | DistanceEngine): x is SimilarityPool => 'compute' in x;
  return {
    get name() {
      if (failed) return 'wasm-simd, this thread (the worker pool could not start)';
      if (!ranHere) return `wasm-simd, ${workers} workers`;
      return ranOnPool ? `wasm-simd, ${workers} workers (this thread until they started)` : 'wasm-simd, this thread (the workers were still starting)';
    },
    setState(s) { state = s; },
    async square(step) {
      const p = await ready();
      const frames = state!.psi.length / (state!.weights.length * 4);
      return isPool(p) ? p.compute({ i0: 0, i1: frames, j0: 0, j1: frames, step }, { symmetric: true, inPlace: true }) : p.square(step);
    },
    async rect(req) {
      const p = await ready();
      return isPool(p) ? p.compute(req, { inPlace: true }) : p.rect(req);
    },
    reserve: (bytes) => m.reserve(bytes),
    async dispose() {
      // A pool still starting is waited for (bounded: a start that hangs must not keep the
      // caller), so that the process does not end in the middle of it.
      await Promise.race([starting, new Promise<void>((r) => setTimeout(r, DISPOSE_WAIT_MS).unref())]);
      (pool as SimilarityPool | null)?.dispose();
    },
  };
}

/** `jobs` threads: a pool when more than one, else a kernel on this thread. */
export function createDistanceEngine(jobs: number, onFallback?: (why: string) => void): DistanceEngine {
  return jobs > 1 ? createPoolEngine(jobs, onFallback) : createMappedKernelEngine();
}
