/**
 * The page's motion-graph job: once a clip's plot is ready, read D and D* at the analysis rate
 * through `computeTile` (the shared, queued pool), hand them to the graph worker and let it run
 * analyzeMotion, so the page never blocks on the analysis.
 *
 *   const job = new GraphJob((u) => render(u));
 *   triangle.on('ready', () => job.run(currentClip()!));   // after the overview: never starves it
 *   job.setThresholds(t);                                     // re-runs the analysis only, not D
 *   const a = await job.analyse(input, thresholds, signal);   // matrices in hand (the camera's)
 *
 * D is read as bands of rows of the upper triangle (D and D* are symmetric: docs/conventions.md §4.1),
 * one band in the pool's queue at a time: a tile the plot asks for
 * meanwhile waits for one band at most. The worker keeps the matrices of the current clip, so
 * new thresholds cost only the analysis; a clip change cancels the reading and frees them. The
 * messages are in src/graph/messages.ts and travel through the one worker client
 * (docs/architecture.md §3): the session's stream by `post`, each analysis by `request`.
 */
import { ANALYSIS_FPS, DEFAULT_THRESHOLDS, type GraphThresholds, type MotionAnalysis, type MotionInput } from '../graph/index';
import { rowTracks } from '../graph/input';
import type { GraphReply, GraphRequest } from '../graph/messages';
import { WorkerClient, type WorkerLike } from '../lib/workerClient';
import type { TileRequest } from '../similarity/tile';
import { computeTile } from './similarity';
import type { PageClip } from './clipData';

/** Rows of the analysed matrices at most (as the CLI's overview): 2 × 64 MB of float32. */
export const GRAPH_MAX_ROWS = 4000;
/** Pairs per band request: a few milliseconds of the kernel, so a tile the plot asks for waits little. */
const BAND_PAIRS = 1 << 19;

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
export function frameBase(clip: PageClip): number {
  const f = clip.clip.frameNumbers;
  if (f.length === 0) return 1;
  return f[f.length - 1]! - f[0]! === f.length - 1 ? f[0]! : 1;
}

export interface GraphResult {
  clip: PageClip;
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
  | { kind: 'reading'; clip: PageClip; fraction: number }
  | { kind: 'analysing'; clip: PageClip }
  | { kind: 'done'; result: GraphResult }
  | { kind: 'error'; clip: PageClip; message: string };

interface Current {
  clip: PageClip;
  id: number;
  step: number;
  n: number;
  base: number;
  ctl: AbortController;
  /** The worker holds this clip's D and D*. */
  loaded: boolean;
  readMs: number;
  /** Analyses asked for so far: only the answer to the last one counts. */
  seq: number;
}

type ResultReply = Extract<GraphReply, { type: 'result' }>;

/** D and D* of a tile of a clip (row-major, tileShape(req)); rejects when `signal` aborts. */
export type ClipTiles = (clip: PageClip, req: TileRequest, signal: AbortSignal) => Promise<{ D: Float32Array; Dstar: Float32Array }>;

export interface GraphJobOptions {
  /** Where D and D* come from (default: the page's shared pool, computeTile). */
  tiles?: ClipTiles;
  /** Starts the graph worker (default: workers/graph.worker.ts, bundled by vite). */
  createWorker?: () => WorkerLike;
}

function graphWorker(): WorkerLike {
  return new Worker(new URL('../../workers/graph.worker.ts', import.meta.url), { type: 'module', name: 'graph' });
}

const thresholdKey = (t: GraphThresholds) => JSON.stringify(Object.entries(t).sort(([a], [b]) => a.localeCompare(b)));

export class GraphJob {
  private readonly client: WorkerClient<GraphRequest, GraphReply>;
  private readonly tiles: ClipTiles;
  private current: Current | null = null;
  /** The clip last asked for: new thresholds re-read it when its matrices are gone. */
  private shown: PageClip | null = null;
  private nextJob = 1;
  private thresholds: GraphThresholds;
  /** Last result per clip, to show it again at once when the clip is shown again. */
  private readonly cache = new WeakMap<PageClip, GraphResult>();

  constructor(private readonly onUpdate: (u: GraphJobUpdate) => void, thresholds: GraphThresholds = DEFAULT_THRESHOLDS, options: GraphJobOptions = {}) {
    this.thresholds = { ...thresholds };
    this.tiles = options.tiles ?? ((clip, req, signal) => computeTile(clip, req, { signal }));
    this.client = new WorkerClient<GraphRequest, GraphReply>(options.createWorker ?? graphWorker, {
      name: 'graph worker',
      failure: (r) => (r.type === 'error' ? new Error(r.message) : null),
      onCrash: (err) => this.lost(err.message),
    });
    // A session's stream that went wrong (a band that does not fit) answers no request.
    this.client.onMessage((r) => {
      if (r.type === 'error' && r.job !== undefined && r.job === this.current?.id) this.lost(r.message);
    });
  }

  /** The clip being read or analysed, or whose matrices the worker holds. */
  get clip(): PageClip | null {
    return this.current?.clip ?? null;
  }

  /** A result for `clip` at the current thresholds, if one was computed. */
  cached(clip: PageClip): GraphResult | null {
    const r = this.cache.get(clip);
    return r && thresholdKey(r.thresholds) === thresholdKey(this.thresholds) ? { ...r, cached: true, readMs: 0, analyseMs: 0 } : null;
  }

  /** Reads and analyses `clip` (no-op when it is already the current one). */
  run(clip: PageClip): void {
    if (this.current?.clip === clip) return;
    this.cancel();
    this.shown = clip;
    const hit = this.cached(clip);
    if (hit) { this.onUpdate({ kind: 'done', result: hit }); return; }
    void this.read(clip);
  }

  /**
   * The motion analysis of matrices already in hand (a camera recording's), in the graph worker;
   * the current clip's job is left alone. The input is copied to the worker (the caller keeps
   * its arrays). Rejects with an AbortError when `signal` aborts (the worker's answer, if it
   * comes, is then dropped), and with the worker's error when the analysis fails.
   */
  async analyse(input: MotionInput, thresholds: Partial<GraphThresholds>, signal?: AbortSignal): Promise<MotionAnalysis> {
    const r = await this.client.request<ResultReply>({ type: 'analyseInput', input, thresholds: { ...thresholds } }, { signal });
    return r.analysis;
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
    if (cur.loaded) this.analyseCurrent(cur);
  }

  /** Stops reading or analysing, and frees the worker's matrices. */
  cancel(): void {
    this.shown = null;
    const cur = this.current;
    if (!cur) return;
    cur.ctl.abort();
    this.current = null;
    if (this.client.started) this.client.post({ type: 'drop', job: cur.id });
  }

  /** The current clip's session cannot go on (the worker crashed, or its stream failed). */
  private lost(message: string): void {
    const cur = this.current;
    if (!cur) return;
    cur.ctl.abort();
    this.current = null;
    if (this.client.started) this.client.post({ type: 'drop', job: cur.id });
    this.onUpdate({ kind: 'error', clip: cur.clip, message });
  }

  private async read(clip: PageClip): Promise<void> {
    const N = clip.nFrames;
    const step = analysisStep(N, clip.fps);
    const n = Math.ceil(N / step);
    const cur: Current = {
      clip, id: this.nextJob++, step, n, base: frameBase(clip), ctl: new AbortController(), loaded: false, readMs: 0, seq: 0,
    };
    this.current = cur;
    // The root track at the analysis rows, so every traversal gets its displacement.
    const { rootXZ, heading } = rowTracks(clip.state, n, step);
    this.client.post({
      type: 'begin', job: cur.id, n, fps: clip.fps / step, frameOffset: cur.base, frameStep: step, rootXZ, heading,
    }, [rootXZ.buffer, heading.buffer]);
    const t0 = performance.now();
    const total = (n * (n + 1)) / 2;
    let done = 0;
    this.onUpdate({ kind: 'reading', clip, fraction: 0 });
    try {
      for (const { r0, r1 } of upperBands(n)) {
        const req = { i0: r0 * step, i1: Math.min(N, r1 * step), j0: r0 * step, j1: N, step };
        const t = await this.tiles(clip, req, cur.ctl.signal);
        if (this.current !== cur) return;
        const transfer = t.D.buffer === t.Dstar.buffer ? [t.D.buffer] : [t.D.buffer, t.Dstar.buffer];
        this.client.post({ type: 'band', job: cur.id, r0, rows: r1 - r0, D: t.D, Dstar: t.Dstar }, transfer as ArrayBuffer[]);
        done += (r1 - r0) * (n - r0) - ((r1 - r0) * (r1 - r0 - 1)) / 2;
        this.onUpdate({ kind: 'reading', clip, fraction: done / total });
      }
    } catch (err) {
      if (this.current !== cur) return;
      this.current = null;
      this.client.post({ type: 'drop', job: cur.id });
      this.onUpdate({ kind: 'error', clip, message: `reading D/D*: ${err instanceof Error ? err.message : String(err)}` });
      return;
    }
    cur.readMs = performance.now() - t0;
    cur.loaded = true;
    this.analyseCurrent(cur);
  }

  private analyseCurrent(cur: Current): void {
    const seq = ++cur.seq;
    const thresholds = { ...this.thresholds };
    this.onUpdate({ kind: 'analysing', clip: cur.clip });
    // Answers for a cancelled clip, or for thresholds since replaced, are dropped.
    const stale = () => this.current !== cur || cur.seq !== seq;
    this.client.request<ResultReply>({ type: 'analyse', job: cur.id, thresholds }).then((m) => {
      if (stale()) return;
      const result: GraphResult = {
        clip: cur.clip, analysis: m.analysis, thresholds, base: cur.base, step: cur.step, n: cur.n,
        readMs: cur.readMs, analyseMs: m.ms, cached: false,
      };
      // Only the first analysis after reading counts the reading.
      cur.readMs = 0;
      this.cache.set(cur.clip, result);
      this.onUpdate({ kind: 'done', result });
    }, (err: unknown) => {
      if (stale()) return;
      this.onUpdate({ kind: 'error', clip: cur.clip, message: err instanceof Error ? err.message : String(err) });
    });
  }

  dispose(): void {
    this.cancel();
    this.client.terminate();
  }
}
