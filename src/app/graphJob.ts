/**
 * The page's motion-graph job (issue 4): once a clip's plot is ready, read D and D* at the
 * analysis rate through `computeTile` (the shared, queued pool), hand them to the graph worker
 * and let it run analyzeMotion, so the page never blocks on the analysis.
 *
 *   const job = new GraphJob((u) => render(u));
 *   triangle.on('ready', () => job.run(currentClip()!));   // after the overview: never starves it
 *   job.setThresholds(t);                                     // re-runs the analysis only, not D
 *
 * D is read as bands of rows of the upper triangle (D and D* are symmetric, MATH.md §4), one
 * band in the pool's queue at a time: a tile the plot asks for meanwhile waits for one band at
 * most. The worker keeps the matrices of the current clip, so new thresholds cost only the
 * analysis; a clip change cancels the reading and frees them.
 */
import { ANALYSIS_FPS, DEFAULT_THRESHOLDS, type GraphThresholds, type MotionAnalysis } from '../graph/index';
import { computeTile } from './similarity';
import type { LoadedClip } from './clipData';

/** Rows of the analysed matrices at most (as the CLI's overview): 2 × 64 MB of float32. */
export const GRAPH_MAX_ROWS = 4000;
/** Pairs per band request: a few milliseconds of the kernel, so a tile the plot asks for waits little. */
const BAND_PAIRS = 1 << 19;

export type GraphWorkerRequest =
  | {
    type: 'begin'; job: number; n: number; fps: number; frameOffset: number; frameStep: number;
    rootXZ: Float64Array; heading: Float64Array;
  }
  /** Rows [r0, r0 + rows) × columns [r0, n) of the upper triangle, row-major. */
  | { type: 'band'; job: number; r0: number; rows: number; D: Float32Array; Dstar: Float32Array }
  | { type: 'analyse'; job: number; seq: number; thresholds: GraphThresholds }
  | { type: 'drop'; job: number };

export type GraphWorkerReply =
  | { type: 'result'; job: number; seq: number; analysis: MotionAnalysis; ms: number }
  | { type: 'error'; job: number; seq: number; message: string };

/** Subsampling of the clip's frames for the analysis: about ANALYSIS_FPS rows per second. */
export function analysisStep(nFrames: number, fps: number): number {
  return Math.max(1, Math.round(fps / ANALYSIS_FPS), Math.ceil(nFrames / GRAPH_MAX_ROWS));
}

/** Row bands [r0, r1) of the upper triangle of an n×n matrix, each about `pairs` cells. */
export function upperBands(n: number, pairs = BAND_PAIRS): { r0: number; r1: number }[] {
  const out: { r0: number; r1: number }[] = [];
  for (let r0 = 0; r0 < n;) {
    const rows = Math.max(1, Math.min(n - r0, Math.floor(pairs / (n - r0))));
    out.push({ r0, r1: r0 + rows });
    r0 += rows;
  }
  return out;
}

/**
 * 1-based file frame of the clip's first frame, when its frames are numbered contiguously
 * (AMC frame numbers, BVH rows after a trimmed rest pose); 1 otherwise. Motif and graph frames
 * are file frames, as in the CLI: page frame index = file frame − base.
 */
export function frameBase(clip: LoadedClip): number {
  const f = clip.clip.frameNumbers;
  if (f.length === 0) return 1;
  return f[f.length - 1]! - f[0]! === f.length - 1 ? f[0]! : 1;
}

export interface GraphResult {
  clip: LoadedClip;
  analysis: MotionAnalysis;
  thresholds: GraphThresholds;
  /** File frame of page frame 0 (see frameBase). */
  base: number;
  /** Clip frames per analysis row. */
  step: number;
  /** Rows analysed. */
  n: number;
  /** Reading D/D* (0 when only the analysis re-ran) and the analysis, milliseconds. */
  readMs: number;
  analyseMs: number;
  /** True when taken from the cache (no work done). */
  cached: boolean;
}

export type GraphJobUpdate =
  | { kind: 'reading'; clip: LoadedClip; fraction: number }
  | { kind: 'analysing'; clip: LoadedClip }
  | { kind: 'done'; result: GraphResult }
  | { kind: 'error'; clip: LoadedClip; message: string };

interface Current {
  clip: LoadedClip;
  id: number;
  step: number;
  n: number;
  base: number;
  ctl: AbortController;
  /** The worker holds this clip's D and D*. */
  loaded: boolean;
  reading: boolean;
  readMs: number;
  seq: number;
}

const thresholdKey = (t: GraphThresholds) => JSON.stringify(Object.entries(t).sort(([a], [b]) => a.localeCompare(b)));

export class GraphJob {
  private worker: Worker | null = null;
  private current: Current | null = null;
  /** The clip last asked for: new thresholds re-read it when its matrices are gone. */
  private shown: LoadedClip | null = null;
  private nextId = 1;
  private thresholds: GraphThresholds;
  /** Last result per clip, to show it again at once when the clip is shown again. */
  private readonly cache = new WeakMap<LoadedClip, GraphResult>();

  constructor(private readonly onUpdate: (u: GraphJobUpdate) => void, thresholds: GraphThresholds = DEFAULT_THRESHOLDS) {
    this.thresholds = { ...thresholds };
  }

  /** The clip being read or analysed, or whose matrices the worker holds. */
  get clip(): LoadedClip | null {
    return this.current?.clip ?? null;
  }

  /** A result for `clip` at the current thresholds, if one was computed. */
  cached(clip: LoadedClip): GraphResult | null {
    const r = this.cache.get(clip);
    return r && thresholdKey(r.thresholds) === thresholdKey(this.thresholds) ? { ...r, cached: true, readMs: 0, analyseMs: 0 } : null;
  }

  /** Reads and analyses `clip` (no-op when it is already the current one). */
  run(clip: LoadedClip): void {
    if (this.current?.clip === clip) return;
    this.cancel();
    this.shown = clip;
    const hit = this.cached(clip);
    if (hit) { this.onUpdate({ kind: 'done', result: hit }); return; }
    void this.read(clip);
  }

  /** New thresholds: re-runs the analysis of the current clip on the matrices already read. */
  setThresholds(t: GraphThresholds): void {
    this.thresholds = { ...t };
    const cur = this.current;
    if (!cur) {
      if (this.shown) {
        const hit = this.cached(this.shown);
        if (hit) this.onUpdate({ kind: 'done', result: hit });
        else void this.read(this.shown);
      }
      return;
    }
    // While reading, the analysis that follows uses the newest thresholds anyway.
    if (cur.loaded) this.analyse(cur);
  }

  /** Stops reading or analysing, and frees the worker's matrices. */
  cancel(): void {
    this.shown = null;
    const cur = this.current;
    if (!cur) return;
    cur.ctl.abort();
    this.current = null;
    this.worker?.postMessage({ type: 'drop', job: cur.id } satisfies GraphWorkerRequest);
  }

  private ensureWorker(): Worker {
    if (this.worker) return this.worker;
    const w = new Worker(new URL('../../workers/graph.worker.ts', import.meta.url), { type: 'module', name: 'graph' });
    w.onmessage = (ev: MessageEvent<GraphWorkerReply>) => this.receive(ev.data);
    w.onerror = (ev) => {
      ev.preventDefault();
      const cur = this.current;
      this.worker?.terminate();
      this.worker = null;
      if (cur) {
        this.current = null;
        this.onUpdate({ kind: 'error', clip: cur.clip, message: `the graph worker failed: ${ev.message || 'it could not start'}` });
      }
    };
    this.worker = w;
    return w;
  }

  private async read(clip: LoadedClip): Promise<void> {
    const N = clip.nFrames;
    const step = analysisStep(N, clip.fps);
    const n = Math.ceil(N / step);
    const cur: Current = {
      clip, id: this.nextId++, step, n, base: frameBase(clip), ctl: new AbortController(),
      loaded: false, reading: true, readMs: 0, seq: 0,
    };
    this.current = cur;
    const worker = this.ensureWorker();
    // The root track at the analysis rows, so every traversal gets its displacement.
    const rootXZ = new Float64Array(2 * n);
    const heading = new Float64Array(n);
    for (let r = 0; r < n; r++) {
      const f = r * step;
      rootXZ[2 * r] = clip.state.rootXZ[2 * f]!;
      rootXZ[2 * r + 1] = clip.state.rootXZ[2 * f + 1]!;
      heading[r] = clip.state.heading[f]!;
    }
    worker.postMessage({
      type: 'begin', job: cur.id, n, fps: clip.fps / step, frameOffset: cur.base, frameStep: step, rootXZ, heading,
    } satisfies GraphWorkerRequest, [rootXZ.buffer, heading.buffer]);
    const t0 = performance.now();
    const total = (n * (n + 1)) / 2;
    let done = 0;
    this.onUpdate({ kind: 'reading', clip, fraction: 0 });
    try {
      for (const { r0, r1 } of upperBands(n)) {
        const req = { i0: r0 * step, i1: Math.min(N, r1 * step), j0: r0 * step, j1: N, step };
        const t = await computeTile(clip, req, { signal: cur.ctl.signal });
        if (this.current !== cur) return;
        const transfer = t.D.buffer === t.Dstar.buffer ? [t.D.buffer] : [t.D.buffer, t.Dstar.buffer];
        worker.postMessage({ type: 'band', job: cur.id, r0, rows: r1 - r0, D: t.D, Dstar: t.Dstar } satisfies GraphWorkerRequest, transfer as ArrayBuffer[]);
        done += (r1 - r0) * (n - r0) - ((r1 - r0) * (r1 - r0 - 1)) / 2;
        this.onUpdate({ kind: 'reading', clip, fraction: done / total });
      }
    } catch (err) {
      if (this.current !== cur) return;
      this.current = null;
      worker.postMessage({ type: 'drop', job: cur.id } satisfies GraphWorkerRequest);
      this.onUpdate({ kind: 'error', clip, message: `reading D/D*: ${err instanceof Error ? err.message : String(err)}` });
      return;
    }
    cur.readMs = performance.now() - t0;
    cur.reading = false;
    cur.loaded = true;
    this.analyse(cur);
  }

  private analyse(cur: Current): void {
    cur.seq++;
    this.onUpdate({ kind: 'analysing', clip: cur.clip });
    this.ensureWorker().postMessage({ type: 'analyse', job: cur.id, seq: cur.seq, thresholds: { ...this.thresholds } } satisfies GraphWorkerRequest);
  }

  private receive(m: GraphWorkerReply): void {
    const cur = this.current;
    // Replies of a cancelled clip or of thresholds since replaced are dropped.
    if (!cur || m.job !== cur.id || m.seq !== cur.seq) return;
    if (m.type === 'error') { this.onUpdate({ kind: 'error', clip: cur.clip, message: m.message }); return; }
    const result: GraphResult = {
      clip: cur.clip, analysis: m.analysis, thresholds: { ...this.thresholds }, base: cur.base, step: cur.step, n: cur.n,
      readMs: cur.readMs, analyseMs: m.ms, cached: false,
    };
    // Only the first analysis after reading counts the reading.
    cur.readMs = 0;
    this.cache.set(cur.clip, result);
    this.onUpdate({ kind: 'done', result });
  }

  dispose(): void {
    this.cancel();
    this.worker?.terminate();
    this.worker = null;
  }
}
