/**
 * Messages between the page's graph job (src/app/graphJob.ts) and the graph worker
 * (workers/graph.worker.ts, which runs src/graph/host.ts), one module for both sides
 * (docs/architecture.md §3).
 *
 * Two kinds of work share the worker:
 * - a clip's session: 'begin' (its rows, rate and root track), then its D and D* in 'band's of
 *   rows of the upper triangle, then any number of 'analyse' (one per set of thresholds) on the
 *   matrices the worker keeps, until 'drop'. The stream carries the session's `job`; only
 *   'analyse' is a request (with an `id`) and is answered.
 * - 'analyseInput': one analysis of matrices the page already holds (a camera recording's),
 *   answered once; it leaves any session alone.
 */
import type { GraphThresholds } from './thresholds';
import type { MotionAnalysis } from './types';
import type { MotionInput } from './index';

export type GraphRequest =
  | {
    type: 'begin'; job: number; n: number; fps: number; frameOffset: number; frameStep: number;
    /** The root track at the n analysis rows (src/graph/input.ts, rowTracks). */
    rootXZ: Float64Array; heading: Float64Array;
  }
  /** Rows [r0, r0 + rows) × columns [r0, n) of the upper triangle, row-major. */
  | { type: 'band'; job: number; r0: number; rows: number; D: Float32Array; Dstar: Float32Array }
  | { type: 'analyse'; id: number; job: number; thresholds: Partial<GraphThresholds> }
  | { type: 'analyseInput'; id: number; input: MotionInput; thresholds: Partial<GraphThresholds> }
  | { type: 'drop'; job: number };

export type GraphReply =
  | { type: 'result'; id: number; analysis: MotionAnalysis; ms: number }
  /** A failed request (`id`), or a session's stream that went wrong (`job`, no id). */
  | { type: 'error'; id?: number; job?: number; message: string };
