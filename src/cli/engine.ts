/**
 * The CLI's source of D and D*: the WebAssembly kernel (the same .wasm the page runs), either
 * as a pool of worker_threads (one per core by default) or as one kernel on the calling
 * thread (a corpus worker, or `--jobs 1`).
 *
 * Results are views of the kernel's memory, valid until the engine's next call: a memory that
 * is reused from call to call (and from trial to trial) costs no fresh page faults, which on
 * some machines cost more than the arithmetic (docs/similarity-kernel.md §3).
 */
import type { SimilarityKernel } from '../similarity/kernel';
import { createSimilarityPoolNode, loadSimilarityKernelNodeSync, prefaultMemory } from '../node/kernelNode';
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
   * the caller does meanwhile (the pool; one thread has nothing to overlap it with).
   */
  reserve(bytes: number): Promise<void>;
  dispose(): void;
}

/** Bytes of kernel memory for a result of `cells` D and D* cells over a state (and scratch). */
export function resultBytes(cells: number, nFrames: number, nJoints: number): number {
  return 8 * cells + 16 * nFrames * nJoints + (4 << 20);
}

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
    dispose() {},
  };
}

/**
 * A pool of `workers` worker_threads sharing one memory. Returned at once: the workers load
 * while the caller parses, and calls wait for them. If they cannot start, one kernel on this
 * thread takes over (`onFallback` says why).
 */
export function createPoolEngine(workers: number, onFallback: (why: string) => void = () => {}): DistanceEngine {
  const memory = sharedSimilarityMemory();
  const starting = createSimilarityPoolNode({ workers, shared: true, memory });
  let fallback: DistanceEngine | null = null;
  let state: EngineState | null = null;
  let stateSent: EngineState | null = null;
  let mapped: Promise<void> = Promise.resolve();
  const ready = async (): Promise<SimilarityPool | DistanceEngine> => {
    // Pages being mapped are not written meanwhile: requests wait for the mapping.
    await mapped;
    let pool: SimilarityPool;
    try {
      pool = await starting;
    } catch (e) {
      if (!fallback) {
        onFallback(e instanceof Error ? e.message : String(e));
        fallback = createKernelEngine();
      }
      if (state && stateSent !== state) { fallback.setState(state); stateSent = state; }
      return fallback;
    }
    if (state && stateSent !== state) { pool.setState(state); stateSent = state; }
    return pool;
  };
  const isPool = (x: SimilarityPool | DistanceEngine): x is SimilarityPool => 'compute' in x;
  return {
    name: `wasm-simd, ${workers} workers`,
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
    reserve(bytes) {
      mapped = prefaultMemory(memory, bytes);
      return mapped;
    },
    dispose() {
      void starting.then((p) => p.dispose(), () => {});
      fallback?.dispose();
    },
  };
}

/** `jobs` threads: a pool when more than one, else a kernel on this thread. */
export function createDistanceEngine(jobs: number, onFallback?: (why: string) => void): DistanceEngine {
  return jobs > 1 ? createPoolEngine(jobs, onFallback) : createKernelEngine();
}
