/**
 * The page's client of the similarity workers. A request (a TileRequest) is split by rows over
 * the workers; a newer request or a new state supersedes the running one, which is cancelled
 * and rejected with an AbortError.
 *
 * When the page is cross-origin isolated the workers share one WebAssembly.Memory: Ψ is
 * written into it once, every worker writes its rows of D and D* straight into one output
 * window and the page copies the window out (about 5× faster than transferring arrays,
 * docs/similarity-kernel.md §5).
 * Otherwise each worker keeps its own copy of Ψ and transfers its rows back. Outputs larger
 * than the window are computed in passes of rows, so the shared memory stays bounded.
 *
 * Each worker is talked to through its own WorkerClient (docs/architecture.md §3): 'init' and
 * every part of a tile are requests; Ψ and cancels are posted. A cancelled part stays pending
 * until its worker answers ('cancelled' or its 'result'), so nothing new starts while a
 * worker is still busy with an old chunk.
 */
import { WorkerClient, abortError, type WorkerLike } from '../lib/workerClient';
import { kernelScratchBytes, planTerms } from './kernel';
import { align64 } from '../lib/constants';
import type { FromWorker, SharedOut, ToWorker } from './messages';
import { fillLowerFromUpper } from './symmetric';
import { splitRows, tileShape, type TileRequest } from './tile';

export type { TileRequest } from './tile';
export type { WorkerLike } from '../lib/workerClient';

export interface SimilarityPoolOptions {
  /** Number of workers; default navigator.hardwareConcurrency. */
  workers?: number;
  /** Share one WebAssembly.Memory between the workers; default `crossOriginIsolated`. */
  shared?: boolean;
  /** Starts one worker (default: workers/similarity.worker.ts, bundled by vite). */
  createWorker?: () => WorkerLike;
  /** Shared mode: bytes of D + D* computed per pass (default 128 MiB). */
  sharedWindowBytes?: number;
  /**
   * Shared mode: the memory to use (from sharedSimilarityMemory), e.g. one whose pages a
   * caller maps ahead of time; default a new one.
   */
  memory?: WebAssembly.Memory;
  /**
   * Shared mode: the fewest cells (rows × columns) a worker takes at a time from what is left
   * of a pass (it takes larger shares while much is left); default 2^16, under a ms of work,
   * so that the workers end within about that of each other.
   */
  bandCells?: number;
}

export interface PoolState {
  /** nFrames × nJoints × 4. */
  psi: Float32Array | Float64Array;
  twin: Int32Array;
  weights: Float64Array | Float32Array;
}

export interface ComputeOptions {
  /** Fraction of the request done, in [0, 1]; 1 is reported just before the promise resolves. */
  onProgress?: (fraction: number) => void;
  signal?: AbortSignal;
  /**
   * Arrays to fill instead of fresh ones (each ≥ rows × cols; the result is then a view of
   * them). Fresh memory costs page faults, which dominate large tiles; a view that redraws
   * often should pass its buffers back in.
   */
  out?: { D: Float32Array; Dstar: Float32Array };
  /**
   * The request is square (i0 = j0, i1 = j1): only its upper triangle is computed and the
   * lower one is copied from it (D and D* are symmetric), about half the work.
   */
  symmetric?: boolean;
  /**
   * Shared memory only: the result arrays are views of the workers' memory, valid until the
   * next compute(), setState() or dispose(). No copy of the result and no fresh
   * pages to fault in: what a caller that reads the result once wants (the CLI).
   */
  inPlace?: boolean;
}

export interface TileResult {
  /** Row-major rows × cols. */
  D: Float32Array;
  Dstar: Float32Array;
  rows: number;
  cols: number;
}

const PAGE = 65536;
const MAX_PAGES = 16384; // the --maximumMemory of similarity.shared.wasm
const DEFAULT_WINDOW_BYTES = 128 << 20;
/** Fewest cells a worker claims at a time by default: under a ms of work. */
const DEFAULT_BAND_CELLS = 1 << 16;

interface Job {
  req: TileRequest;
  rows: number;
  cols: number;
  D: Float32Array;
  Dstar: Float32Array;
  resolve: (r: TileResult) => void;
  reject: (e: unknown) => void;
  onProgress?: (f: number) => void;
  signal?: AbortSignal;
  onAbort?: () => void;
  settled: boolean;
  /** First row of the pass in flight and the row after it. */
  passStart: number;
  passEnd: number;
  /** Parts of the pass not answered yet, and the rows of those answered. */
  partsLeft: number;
  rowsFinished: number;
  /** Shared mode: where the pass writes. */
  outD: number;
  outS: number;
  symmetric: boolean;
  inPlace: boolean;
}

interface Part {
  job: Job;
  r0: number;
  r1: number;
  rowsDone: number;
  /** The id its worker client gave the part's request (what a cancel names). */
  id: number;
}

type PartAnswer = Extract<FromWorker, { type: 'result' | 'cancelled' }>;

interface Slot {
  client: WorkerClient<ToWorker, FromWorker>;
  part: Part | null;
  /** Transfer mode: the buffers of the worker's last result, handed back for reuse. */
  spare: ArrayBuffer[];
}

interface PendingState {
  psi: Float32Array;
  twin: Int32Array;
  weights: Float64Array;
  nFrames: number;
  nJoints: number;
}

/** A shared memory of the size similarity.shared.wasm declares (for SimilarityPoolOptions.memory). */
export function sharedSimilarityMemory(): WebAssembly.Memory {
  return new WebAssembly.Memory({ initial: 2, maximum: MAX_PAGES, shared: true });
}

function defaultWorker(): WorkerLike {
  if (typeof Worker !== 'function') {
    throw new Error('SimilarityPool: no Worker in this environment; in Node use createSimilarityPoolNode() from src/node/kernelNode');
  }
  return new Worker(new URL('../../workers/similarity.worker.ts', import.meta.url), { type: 'module', name: 'similarity' });
}

export class SimilarityPool {
  /** True when the workers share one WebAssembly.Memory. */
  readonly shared: boolean;
  private readonly slots: Slot[];
  private readonly memory: WebAssembly.Memory | null;
  private readonly base: number;
  private readonly windowBytes: number;
  private readonly bandCells: number;
  private outstanding = 0;
  private current: Job | null = null;
  private pending: Job | null = null;
  private pendingState: PendingState | null = null;
  private state: { nFrames: number; nJoints: number; psiEnd: number } | null = null;
  private failure: Error | null = null;
  private disposed = false;

  private constructor(slots: Slot[], memory: WebAssembly.Memory | null, base: number, windowBytes: number, bandCells: number) {
    this.slots = slots;
    this.bandCells = bandCells;
    this.memory = memory;
    this.shared = memory !== null;
    this.base = base;
    this.windowBytes = windowBytes;
  }

  /** Starts the workers and waits until each has its kernel. */
  static async create(opts: SimilarityPoolOptions = {}): Promise<SimilarityPool> {
    const nav = (globalThis as { navigator?: { hardwareConcurrency?: number } }).navigator;
    const n = Math.max(1, Math.floor(opts.workers ?? nav?.hardwareConcurrency ?? 2));
    const shared = opts.shared ?? ((globalThis as { crossOriginIsolated?: boolean }).crossOriginIsolated === true);
    const memory = shared ? opts.memory ?? sharedSimilarityMemory() : null;
    const make = opts.createWorker ?? defaultWorker;
    const slots: Slot[] = [];
    let pool: SimilarityPool | null = null;
    const ready: Array<Promise<number>> = [];
    try {
      for (let i = 0; i < n; i++) {
        const client = new WorkerClient<ToWorker, FromWorker>(make, {
          name: 'similarity worker',
          progress: (r) => r.type === 'progress',
          failure: (r) => (r.type === 'error' ? new Error(r.message) : null),
          // A restarted worker would have no kernel and no state: the pool stops instead.
          onCrash: (err) => pool?.fail(err),
        });
        // Failures tied to no request (a state that could not be set) stop the pool too.
        client.onMessage((r) => { if (r.type === 'error') pool?.fail(new Error(r.message)); });
        slots.push({ client, part: null, spare: [] });
        const init: Omit<Extract<ToWorker, { type: 'init' }>, 'id'> = memory ? { type: 'init', memory } : { type: 'init' };
        ready.push(client.request<Extract<FromWorker, { type: 'ready' }>>(init).then((r) => r.heapBase));
      }
      const bases = await Promise.all(ready);
      const base = align64(Math.max(PAGE, ...bases));
      pool = new SimilarityPool(slots, memory, base, Math.max(1 << 16, opts.sharedWindowBytes ?? DEFAULT_WINDOW_BYTES),
        Math.max(1, Math.floor(opts.bandCells ?? DEFAULT_BAND_CELLS)));
      return pool;
    } catch (e) {
      for (const s of slots) s.client.terminate();
      throw e;
    }
  }

  /** Number of workers. */
  get size(): number { return this.slots.length; }
  /** Frames of the current state (0 before setState). */
  get nFrames(): number { return this.pendingState?.nFrames ?? this.state?.nFrames ?? 0; }

  /**
   * Sets Ψ, the twins and the weights used by later requests; a running request is
   * superseded (rejected with an AbortError). The arrays are copied.
   */
  setState(s: PoolState): void {
    this.checkUsable();
    const J = s.weights.length;
    planTerms(s.twin, s.weights, J); // throws on a bad twin map or bad weights, here and not in a worker
    if (s.psi.length % (J * 4) !== 0) throw new Error(`SimilarityPool.setState: psi has ${s.psi.length} values, not a multiple of ${J} joints × 4`);
    const nFrames = s.psi.length / (J * 4);
    if (this.shared && this.base + s.psi.length * 4 > MAX_PAGES * PAGE / 2) {
      throw new Error(`SimilarityPool.setState: Ψ of ${nFrames} frames does not fit the shared memory`);
    }
    this.supersede('superseded by a new state');
    this.pendingState = { psi: Float32Array.from(s.psi), twin: Int32Array.from(s.twin), weights: Float64Array.from(s.weights), nFrames, nJoints: J };
    this.pump();
  }

  /**
   * D and D* for the tile (row-major, tileShape(req)). A newer compute() or setState()
   * rejects this one with an AbortError, as does `signal`.
   */
  compute(req: TileRequest, opts: ComputeOptions = {}): Promise<TileResult> {
    try {
      this.checkUsable();
    } catch (e) {
      return Promise.reject(e);
    }
    const nFrames = this.nFrames;
    if (!this.pendingState && !this.state) return Promise.reject(new Error('SimilarityPool.compute: no state (call setState first)'));
    const step = req.step ?? 1;
    if (!Number.isInteger(step) || step < 1 || ![req.i0, req.i1, req.j0, req.j1].every(Number.isInteger) ||
      req.i0 < 0 || req.j0 < 0 || req.i1 > nFrames || req.j1 > nFrames || req.i1 < req.i0 || req.j1 < req.j0) {
      return Promise.reject(new Error(`SimilarityPool.compute: tile [${req.i0}, ${req.i1}) × [${req.j0}, ${req.j1}) step ${step} is not inside the ${nFrames} frames`));
    }
    const symmetric = opts.symmetric === true;
    const inPlace = opts.inPlace === true;
    if (symmetric && (req.i0 !== req.j0 || req.i1 !== req.j1)) {
      return Promise.reject(new Error('SimilarityPool.compute: symmetric needs a square request (i0 = j0, i1 = j1)'));
    }
    if (inPlace && (!this.shared || opts.out)) {
      return Promise.reject(new Error('SimilarityPool.compute: inPlace needs a shared memory and no opts.out'));
    }
    this.supersede('superseded by a newer request');
    const { rows, cols } = tileShape(req);
    if (opts.signal?.aborted) return Promise.reject(abortError('similarity request aborted'));
    const n = rows * cols;
    const out = opts.out;
    if (out && (out.D.length < n || out.Dstar.length < n || out.D.buffer === out.Dstar.buffer && out.D.byteOffset === out.Dstar.byteOffset)) {
      return Promise.reject(new Error(`SimilarityPool.compute: opts.out arrays must be distinct and hold ${rows} × ${cols} values`));
    }
    return new Promise<TileResult>((resolve, reject) => {
      const none = new Float32Array(0);
      const job: Job = {
        req: { i0: req.i0, i1: req.i1, j0: req.j0, j1: req.j1, step, upper: symmetric || req.upper === true }, rows, cols,
        D: inPlace ? none : out ? out.D.subarray(0, n) : new Float32Array(n),
        Dstar: inPlace ? none : out ? out.Dstar.subarray(0, n) : new Float32Array(n),
        resolve, reject, onProgress: opts.onProgress, signal: opts.signal, settled: false,
        passStart: 0, passEnd: 0, partsLeft: 0, rowsFinished: 0, outD: 0, outS: 0,
        symmetric, inPlace,
      };
      if (opts.signal) {
        job.onAbort = () => this.abort(job, abortError('similarity request aborted'));
        opts.signal.addEventListener('abort', job.onAbort, { once: true });
      }
      this.pending = job;
      this.pump();
    });
  }

  /** Stops the workers; running and pending requests reject with an AbortError. */
  dispose(): void {
    if (this.disposed) return;
    this.supersede('similarity pool disposed');
    this.disposed = true;
    for (const s of this.slots) s.client.terminate();
  }

  private checkUsable(): void {
    if (this.disposed) throw new Error('SimilarityPool: disposed');
    if (this.failure) throw this.failure;
  }

  private supersede(why: string): void {
    if (this.pending) this.abort(this.pending, abortError(why));
    if (this.current) this.abort(this.current, abortError(why));
  }

  private settle(job: Job): void {
    job.settled = true;
    if (job.onAbort) job.signal?.removeEventListener('abort', job.onAbort);
  }

  private abort(job: Job, err: unknown): void {
    if (job.settled) return;
    this.settle(job);
    if (this.pending === job) this.pending = null;
    if (this.current === job) {
      this.current = null;
      for (const s of this.slots) {
        if (s.part?.job === job) s.client.post({ type: 'cancel', id: s.part.id });
      }
    }
    job.reject(err);
    this.pump();
  }

  private fail(err: Error): void {
    if (this.failure || this.disposed) return;
    this.failure = err;
    if (this.pending) { const j = this.pending; this.pending = null; this.settle(j); j.reject(err); }
    if (this.current) { const j = this.current; this.current = null; this.settle(j); j.reject(err); }
  }

  /** Starts what is waiting, once no worker is busy (a cancelled part may still be finishing a chunk). */
  private pump(): void {
    if (this.disposed || this.failure || this.outstanding > 0 || this.current) return;
    if (this.pendingState) {
      const s = this.pendingState;
      this.pendingState = null;
      this.applyState(s);
    }
    const job = this.pending;
    if (!job) return;
    this.pending = null;
    if (job.rows === 0 || job.cols === 0) {
      this.settle(job);
      job.onProgress?.(1);
      job.resolve({ D: job.D, Dstar: job.Dstar, rows: job.rows, cols: job.cols });
      return;
    }
    this.current = job;
    try {
      this.startPass(job, 0);
    } catch (e) {
      this.current = null;
      this.settle(job);
      job.reject(e);
    }
  }

  private applyState(s: PendingState): void {
    const bytes = s.psi.length * 4;
    if (this.memory) {
      this.ensure(this.base + bytes);
      new Float32Array(this.memory.buffer, this.base, s.psi.length).set(s.psi);
    }
    for (const slot of this.slots) {
      const msg: ToWorker = this.memory
        ? { type: 'state', nFrames: s.nFrames, twin: s.twin, weights: s.weights, psiPtr: this.base }
        : { type: 'state', nFrames: s.nFrames, twin: s.twin, weights: s.weights, psi: s.psi };
      slot.client.post(msg);
    }
    this.state = { nFrames: s.nFrames, nJoints: s.nJoints, psiEnd: align64(this.base + bytes) };
  }

  private ensure(bytes: number): void {
    const mem = this.memory!;
    const have = mem.buffer.byteLength;
    if (bytes > MAX_PAGES * PAGE) throw new Error(`SimilarityPool: ${bytes} bytes exceed the shared memory's ${MAX_PAGES * PAGE}`);
    if (bytes > have) mem.grow(Math.ceil((bytes - have) / PAGE));
  }

  private startPass(job: Job, start: number): void {
    const st = this.state!;
    const cols = job.cols;
    let end = job.rows;
    let scratch0 = 0;
    let claim = 0;
    const scratchBytes = align64(kernelScratchBytes(cols, st.nJoints));
    if (this.memory) {
      // In place: one pass, whatever its size (the caller reads the memory itself).
      const passRows = job.inPlace ? job.rows : Math.max(1, Math.floor(this.windowBytes / (8 * cols)));
      end = Math.min(job.rows, start + passRows);
      const n = end - start;
      job.outD = st.psiEnd;
      job.outS = align64(job.outD + n * cols * 4);
      scratch0 = align64(job.outS + n * cols * 4);
      claim = scratch0 + scratchBytes * this.slots.length;
      this.ensure(claim + 64);
      Atomics.store(new Int32Array(this.memory.buffer, claim, 1), 0, 0);
    }
    job.passStart = start;
    job.passEnd = end;
    const rows = end - start;
    const nParts = Math.min(this.slots.length, rows);
    // Shared memory: every worker gets the whole pass and claims bands of rows from one
    // counter, so the work balances itself whatever the cores' load. Otherwise parts of equal
    // work (on an upper triangle the first rows are the longest).
    const claiming = this.memory !== null && nParts > 1;
    const bounds = claiming ? [start, ...new Array<number>(nParts).fill(end)] : splitRows(job.req, start, end, nParts);
    job.partsLeft = 0;
    job.rowsFinished = 0;
    for (let k = 0; k < nParts; k++) {
      const r0 = claiming ? start : bounds[k]!;
      const r1 = bounds[k + 1]!;
      if (r1 <= r0) continue;
      const slot = this.slots[k]!;
      const part: Part = { job, r0, r1, rowsDone: 0, id: 0 };
      slot.part = part;
      let out: SharedOut | undefined;
      if (this.memory) {
        const at = (r0 - start) * cols * 4;
        out = { d: job.outD + at, s: job.outS + at, scratch: scratch0 + k * scratchBytes };
        if (claiming) {
          out.claim = claim;
          out.claimRows = Math.max(1, Math.floor(this.bandCells / Math.max(1, cols)));
          out.claimers = nParts;
        }
      }
      let msg: Omit<Extract<ToWorker, { type: 'tile' }>, 'id'>;
      let transfer: ArrayBuffer[] = [];
      // In place, one pass: each worker mirrors its rows into the lower triangle itself.
      if (out) msg = { type: 'tile', req: job.req, r0, r1, out, mirror: job.symmetric && job.inPlace };
      else {
        transfer = slot.spare;
        slot.spare = [];
        msg = { type: 'tile', req: job.req, r0, r1, reuse: transfer };
      }
      job.partsLeft++;
      this.outstanding++;
      const sent = slot.client.send<PartAnswer>(msg, {
        transfer,
        onProgress: (r) => {
          if (r.type !== 'progress' || job.settled) return;
          part.rowsDone = r.rows;
          this.progress(job);
        },
      });
      part.id = sent.id;
      sent.reply.then((r) => this.partDone(slot, part, r), (e: unknown) => this.partDone(slot, part, null, e));
    }
  }

  private progress(job: Job): void {
    if (!job.onProgress) return;
    let done = job.passStart + job.rowsFinished;
    for (const s of this.slots) if (s.part?.job === job) done += s.part.rowsDone;
    job.onProgress(Math.min(1, done / job.rows));
  }

  /** A part's worker is done with it: answered (`r`), or failed (`err`: its error, a crash, a stop). */
  private partDone(slot: Slot, part: Part, r: PartAnswer | null, err?: unknown): void {
    if (slot.part === part) slot.part = null;
    this.outstanding--;
    const job = part.job;
    if (!r) {
      if (!job.settled) this.abort(job, err);
    } else if (r.type === 'result' && !job.settled) {
      job.rowsFinished += r.rows;
      if (r.D && r.Dstar) {
        job.D.set(r.D, r.r0 * job.cols);
        job.Dstar.set(r.Dstar, r.r0 * job.cols);
        slot.spare = [r.D.buffer as ArrayBuffer, r.Dstar.buffer as ArrayBuffer];
      }
      job.partsLeft--;
      if (job.partsLeft === 0) this.finishPass(job);
      else this.progress(job);
    }
    this.pump();
  }

  private finishPass(job: Job): void {
    const cols = job.cols;
    if (this.memory && !job.inPlace) {
      const n = (job.passEnd - job.passStart) * cols;
      const buf = this.memory.buffer;
      job.D.set(new Float32Array(buf, job.outD, n), job.passStart * cols);
      job.Dstar.set(new Float32Array(buf, job.outS, n), job.passStart * cols);
    }
    if (job.passEnd < job.rows) {
      job.onProgress?.(job.passEnd / job.rows);
      try {
        this.startPass(job, job.passEnd);
      } catch (e) {
        this.abort(job, e);
      }
      return;
    }
    if (job.symmetric && !job.inPlace) {
      fillLowerFromUpper(job.D, job.rows);
      fillLowerFromUpper(job.Dstar, job.rows);
    }
    this.resolveJob(job);
  }

  private resolveJob(job: Job): void {
    const cols = job.cols;
    if (job.inPlace) {
      const buf = this.memory!.buffer;
      job.D = new Float32Array(buf, job.outD, job.rows * cols);
      job.Dstar = new Float32Array(buf, job.outS, job.rows * cols);
    }
    this.current = null;
    this.settle(job);
    job.onProgress?.(1);
    job.resolve({ D: job.D, Dstar: job.Dstar, rows: job.rows, cols });
  }
}
