/**
 * The graph worker's side (workers/graph.worker.ts; a test's in-thread port fits too). A clip's
 * session sends the upper triangle of D and D* in bands of rows; the host mirrors them into full
 * n×n matrices (both are symmetric: docs/conventions.md §4.1) and keeps
 * them, so new thresholds re-run only the analysis. Matrices already whole (a camera
 * recording's) are analysed as they come, without touching the session.
 */
import type { HostPort } from '../lib/workerClient';
import { analyzeMotion, type MotionInput } from './index';
import type { GraphThresholds } from './thresholds';
import { analysisInput } from './input';
import type { GraphReply, GraphRequest } from './messages';

interface Held {
  job: number;
  n: number;
  fps: number;
  frameOffset: number;
  frameStep: number;
  rootXZ: Float64Array;
  heading: Float64Array;
  D: Float32Array;
  Dstar: Float32Array;
  /** Rows of the upper triangle received so far. */
  rows: number;
}

/** Writes a band's rows into the upper triangle and their transposes into the lower one. */
function fill(h: Held, r0: number, rows: number, bD: Float32Array, bS: Float32Array): void {
  const n = h.n;
  const cols = n - r0;
  if (r0 < 0 || rows < 0 || r0 + rows > n) throw new RangeError(`graph worker: band of ${rows} rows at row ${r0} is outside the ${n} rows`);
  if (bD.length < rows * cols || bS.length < rows * cols) throw new RangeError(`graph worker: band at row ${r0} has ${bD.length} values, expected ${rows} × ${cols}`);
  const { D, Dstar } = h;
  for (let k = 0; k < rows; k++) {
    const r = r0 + k;
    const src = k * cols - r0; // band value of column c is at src + c
    D.set(bD.subarray(src + r, src + n), r * n + r);
    Dstar.set(bS.subarray(src + r, src + n), r * n + r);
    for (let c = r + 1; c < n; c++) {
      D[c * n + r] = bD[src + c]!;
      Dstar[c * n + r] = bS[src + c]!;
    }
  }
  h.rows += rows;
}

const messageOf = (err: unknown) => (err instanceof Error ? err.message : String(err));

export function serveGraph(port: HostPort<GraphRequest, GraphReply>): void {
  let held: Held | null = null;

  /** Answers request `id` with the analysis of `input()` (built inside the try: it checks its shape). */
  const analyse = (id: number, input: () => MotionInput, thresholds: Partial<GraphThresholds>) => {
    try {
      const t0 = performance.now();
      const analysis = analyzeMotion(input(), thresholds);
      port.post({ type: 'result', id, analysis, ms: performance.now() - t0 });
    } catch (err) {
      port.post({ type: 'error', id, message: messageOf(err) });
    }
  };

  port.listen((m) => {
    switch (m.type) {
      case 'begin':
        held = {
          job: m.job, n: m.n, fps: m.fps, frameOffset: m.frameOffset, frameStep: m.frameStep,
          rootXZ: m.rootXZ, heading: m.heading,
          D: new Float32Array(m.n * m.n), Dstar: new Float32Array(m.n * m.n), rows: 0,
        };
        return;
      case 'drop':
        if (held?.job === m.job) held = null;
        return;
      case 'band':
        if (held?.job !== m.job) return;
        try {
          fill(held, m.r0, m.rows, m.D, m.Dstar);
        } catch (err) {
          port.post({ type: 'error', job: m.job, message: messageOf(err) });
        }
        return;
      case 'analyse': {
        const h = held;
        if (!h || h.job !== m.job) {
          port.post({ type: 'error', id: m.id, message: 'graph worker: the matrices of this clip are gone' });
          return;
        }
        if (h.rows !== h.n) {
          port.post({ type: 'error', id: m.id, message: `graph worker: only ${h.rows} of ${h.n} rows of D arrived` });
          return;
        }
        // The tracks came already sampled at the rows (step 1 here).
        analyse(m.id, () => analysisInput(
          { D: h.D, Dstar: h.Dstar, n: h.n, fps: h.fps },
          { frameOffset: h.frameOffset, frameStep: h.frameStep },
          { rootXZ: h.rootXZ, heading: h.heading, step: 1 },
        ), m.thresholds);
        return;
      }
      case 'analyseInput':
        analyse(m.id, () => m.input, m.thresholds);
        return;
      default:
        port.post({ type: 'error', message: `graph worker: unknown message ${JSON.stringify((m as { type?: unknown }).type)}` });
    }
  });
}
