/// <reference lib="webworker" />
/**
 * Runs analyzeMotion off the page (issue 4). The page sends the upper triangle of D and D* in
 * bands of rows (see src/app/graphJob.ts); the worker mirrors them into full n×n matrices
 * (both are symmetric, MATH.md §4) and keeps them, so new thresholds re-run only the analysis.
 */
import { analyzeMotion } from '../src/graph/index';
import type { GraphWorkerReply, GraphWorkerRequest } from '../src/app/graphJob';

declare const self: DedicatedWorkerGlobalScope;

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

let held: Held | null = null;

const post = (m: GraphWorkerReply) => self.postMessage(m);

/** Writes a band's rows into the upper triangle and their transposes into the lower one. */
function fill(h: Held, r0: number, rows: number, bD: Float32Array, bS: Float32Array): void {
  const n = h.n;
  const cols = n - r0;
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

self.onmessage = (ev: MessageEvent<GraphWorkerRequest>) => {
  const m = ev.data;
  if (m.type === 'begin') {
    held = {
      job: m.job, n: m.n, fps: m.fps, frameOffset: m.frameOffset, frameStep: m.frameStep,
      rootXZ: m.rootXZ, heading: m.heading,
      D: new Float32Array(m.n * m.n), Dstar: new Float32Array(m.n * m.n), rows: 0,
    };
    return;
  }
  if (m.type === 'drop') {
    if (held?.job === m.job) held = null;
    return;
  }
  if (m.type === 'band') {
    if (held?.job !== m.job) return;
    try {
      fill(held, m.r0, m.rows, m.D, m.Dstar);
    } catch (err) {
      post({ type: 'error', job: m.job, seq: 0, message: err instanceof Error ? err.message : String(err) });
    }
    return;
  }
  // analyse
  const h = held;
  if (!h || h.job !== m.job) {
    post({ type: 'error', job: m.job, seq: m.seq, message: 'graph worker: the matrices of this clip are gone' });
    return;
  }
  if (h.rows !== h.n) {
    post({ type: 'error', job: m.job, seq: m.seq, message: `graph worker: only ${h.rows} of ${h.n} rows of D arrived` });
    return;
  }
  try {
    const t0 = performance.now();
    const analysis = analyzeMotion({
      D: h.D, Dstar: h.Dstar, n: h.n, fps: h.fps, rootXZ: h.rootXZ, heading: h.heading,
      frameOffset: h.frameOffset, frameStep: h.frameStep,
    }, m.thresholds);
    post({ type: 'result', job: m.job, seq: m.seq, analysis, ms: performance.now() - t0 });
  } catch (err) {
    post({ type: 'error', job: m.job, seq: m.seq, message: err instanceof Error ? err.message : String(err) });
  }
};
