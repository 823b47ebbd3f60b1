/**
 * Messages between the page (SimilarityPool) and the similarity workers. One module, used by
 * both sides, so a change of shape is a type error on both (docs/architecture.md §3). Requests
 * ('init', 'tile') carry an id that the pool's worker client gives them, per worker; a worker
 * handles its messages in order and one part at a time.
 */
import type { TileRequest } from './tile';

/** Where a part writes in a shared memory (byte offsets). */
export interface SharedOut {
  /** D of the part's first row; rows follow at `cols` floats each. */
  d: number;
  /** D* likewise. */
  s: number;
  /** kernelScratchBytes(cols, nJoints) bytes that only this worker uses during the part. */
  scratch: number;
  /**
   * Byte offset of an Int32 on which the `claimers` workers of the part's pass count the rows
   * they took: each takes a share of what is left (at least `claimRows` rows) until none are
   * left, so a worker on a busier core simply takes fewer. Absent: the worker computes all
   * of [r0, r1).
   */
  claim?: number;
  claimRows?: number;
  claimers?: number;
}

export type ToWorker =
  /** Load the kernel (answered by 'ready'). `memory` (shared) selects similarity.shared.wasm. */
  | { type: 'init'; id: number; memory?: WebAssembly.Memory }
  /**
   * The body state. Shared memory: Ψ (f32) is already at `psiPtr`. Otherwise `psi` is a copy
   * for this worker.
   */
  | { type: 'state'; nFrames: number; twin: Int32Array; weights: Float64Array; psiPtr?: number; psi?: Float32Array }
  /**
   * Rows [r0, r1) of the tile `req` (row indices into tileShape(req).rows). Without a shared
   * memory, `reuse` hands back the buffers of the worker's previous result (fresh memory is
   * slow to fault in). `mirror` (shared memory, a square upper request computed in one pass):
   * after each chunk, copy its rows into the lower triangle (SimilarityKernel.mirrorRows).
   */
  | { type: 'tile'; id: number; req: TileRequest; r0: number; r1: number; out?: SharedOut; reuse?: ArrayBuffer[]; mirror?: boolean }
  /** Stop part `id` at the next chunk boundary (the part is answered by 'cancelled' or its 'result'). */
  | { type: 'cancel'; id: number };

export type FromWorker =
  | { type: 'ready'; id: number; heapBase: number; shared: boolean }
  /** Rows of the part this worker finished so far. */
  | { type: 'progress'; id: number; rows: number }
  /**
   * The part is done; without a shared memory its D and D* travel here (transferred). `rows`:
   * the rows this worker computed (all of [r0, r1) unless it claimed rows with others).
   */
  | { type: 'result'; id: number; r0: number; r1: number; rows: number; D?: Float32Array; Dstar?: Float32Array }
  | { type: 'cancelled'; id: number }
  /** A failed request; `id` -1: not tied to one (a state that could not be set). */
  | { type: 'error'; id: number; message: string };
