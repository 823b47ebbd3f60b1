/**
 * The page's access to D and D*: one SimilarityPool for every panel, behind a queue.
 *
 * The pool runs one request at a time and a newer request cancels the running one, so panels
 * must not call it directly: `computeTile` queues, switches the pool's state when a request
 * belongs to another clip, and honours each request's AbortSignal. `clipSource(clip)` is the
 * triangle's source for a clip; other panels (the motion graph) can use either:
 *
 *   const { D, Dstar, rows, cols } = await computeTile(clip, { i0: 0, i1: n, j0: 0, j1: n, step: 4 });
 *
 * If the pool cannot start (no WebAssembly, a blocked worker), tiles are computed on the main
 * thread with the plain-TypeScript reference in small slices, slower but correct.
 */
import { SimilarityPool, type TileResult } from '../similarity/pool';
import { distanceTileReference } from '../similarity/reference';
import { mirrorState } from '../mocap/state';
import { tileShape, type TileRequest } from '../similarity/tile';
import type { TriangleSource } from '../similarity/source';
import { abortError } from '../lib/workerClient';
import type { PageClip } from './clipData';

export type { TileResult } from '../similarity/pool';

/**
 * Whatever holds a state the pool computes on: a clip, or two clips one after the other (a
 * comparison, src/app/compare.ts). Requests are keyed by this object's identity.
 */
export interface TileStateOwner {
  state: Pick<PageClip['state'], 'psi' | 'twin' | 'weights'>;
}

interface Job {
  clip: TileStateOwner;
  req: TileRequest;
  signal?: AbortSignal;
  resolve: (r: TileResult) => void;
  reject: (e: unknown) => void;
}

const aborted = () => abortError('similarity request aborted');

let poolPromise: Promise<SimilarityPool | null> | null = null;

/** The shared pool, started on first use; null when it could not start (tiles are then computed on the page). */
export function getPool(): Promise<SimilarityPool | null> {
  poolPromise ??= SimilarityPool.create().catch((err: unknown) => {
    console.warn(`WebAssembly workers unavailable (${err instanceof Error ? err.message : String(err)}): computing on the page`);
    return null;
  });
  return poolPromise;
}

const queue: Job[] = [];
let running = false;
let stateOf: TileStateOwner | null = null;
const mirrors = new WeakMap<TileStateOwner, Float32Array>();

/** D and D* of a rectangle of pairs of `clip` (row-major, tileShape(req)). */
export function computeTile(clip: TileStateOwner, req: TileRequest, opts: { signal?: AbortSignal; urgent?: boolean } = {}): Promise<TileResult> {
  if (opts.signal?.aborted) return Promise.reject(aborted());
  return new Promise<TileResult>((resolve, reject) => {
    const job: Job = { clip, req, signal: opts.signal, resolve, reject };
    opts.signal?.addEventListener('abort', () => {
      const k = queue.indexOf(job);
      if (k >= 0) { queue.splice(k, 1); reject(aborted()); }
    }, { once: true });
    if (opts.urgent) queue.unshift(job); else queue.push(job);
    void pump();
  });
}

async function pump(): Promise<void> {
  if (running) return;
  running = true;
  try {
    const pool = await getPool();
    for (let job = queue.shift(); job; job = queue.shift()) {
      if (job.signal?.aborted) { job.reject(aborted()); continue; }
      try {
        job.resolve(pool ? await onPool(pool, job) : await onPage(job));
      } catch (err) {
        job.reject(err);
      }
    }
  } finally {
    running = false;
  }
}

function onPool(pool: SimilarityPool, job: Job): Promise<TileResult> {
  if (stateOf !== job.clip) {
    pool.setState({ psi: job.clip.state.psi, twin: job.clip.state.twin, weights: job.clip.state.weights });
    stateOf = job.clip;
  }
  return pool.compute(job.req, { signal: job.signal });
}

/** The fallback: the reference on the main thread, a few rows at a time. */
async function onPage(job: Job): Promise<TileResult> {
  const s = job.clip.state;
  let mirror = mirrors.get(job.clip);
  if (!mirror) {
    mirror = mirrorState(s.psi, s.twin, new Float32Array(s.psi.length)) as Float32Array;
    mirrors.set(job.clip, mirror);
  }
  const { rows, cols } = tileShape(job.req);
  const D = new Float32Array(rows * cols);
  const Dstar = new Float32Array(rows * cols);
  const step = job.req.step ?? 1;
  const rowsPerSlice = Math.max(1, Math.floor(20000 / Math.max(1, cols)));
  for (let r0 = 0; r0 < rows; r0 += rowsPerSlice) {
    if (job.signal?.aborted) throw aborted();
    const r1 = Math.min(rows, r0 + rowsPerSlice);
    const sub: TileRequest = { i0: job.req.i0 + r0 * step, i1: Math.min(job.req.i1, job.req.i0 + r1 * step), j0: job.req.j0, j1: job.req.j1, step };
    distanceTileReference(s.psi, mirror, s.weights, sub, D.subarray(r0 * cols, r1 * cols), Dstar.subarray(r0 * cols, r1 * cols));
    await new Promise((r) => setTimeout(r, 0));
  }
  return { D, Dstar, rows, cols };
}

/** The triangle's source for a clip: D and D* from the pool, β applied by the view. */
export function clipSource(clip: PageClip): TriangleSource {
  return {
    n: clip.nFrames,
    fps: clip.fps,
    kind: 'distance',
    label: clip.name,
    tile: (req, signal) => computeTile(clip, req, { signal, urgent: req.i1 - req.i0 <= 1 && req.j1 - req.j0 <= 1 })
      .then((r) => ({ a: r.D, b: r.Dstar, rows: r.rows, cols: r.cols })),
  };
}

/** Forgets a removed clip's state (the pool keeps only one). */
export function releaseClip(clip: TileStateOwner): void {
  if (stateOf === clip) stateOf = null;
  mirrors.delete(clip);
}
