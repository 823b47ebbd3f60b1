/**
 * What the plot fetches and keeps (docs/triangle-plot.md §2), DOM-free: the tiles of the
 * overview first (the whole triangle at screen resolution, kept for good), then, when the view
 * is zoomed in further, the visible tiles at its resolution, nearest the middle of the view
 * first. Requests whose tiles left the screen are cancelled; results of a source that has been
 * replaced are dropped; beyond the overview, the least recently drawn tiles are evicted.
 *
 *   const tiles = new TileScheduler({ onTiles: () => { draw(); tiles.schedule(vp, dpr); } });
 *   tiles.setSource(source);
 *   tiles.setOverview(screenOverviewStep(source.n, vp.width, vp.height, dpr));
 *   tiles.schedule(vp, dpr);      // again whenever the view moves
 *   for (const t of tiles.drawList(vp, dpr, whole)) paint(t);
 */
import type { TileRequest } from './tile';
import type { TriangleSource } from './source';
import { allTiles, targetStep, tileKey, tileRequest, visibleTiles, TILE, type TileKey } from './tilePyramid';
import type { Viewport } from './triangleGeometry';

/** Tiles kept beyond the overview (each ~190 KB on the page with its bitmap). */
export const CACHE_LIMIT = 360;
/** Requests queued at once; the pool runs one at a time, so two keep it busy. */
export const MAX_IN_FLIGHT = 2;
/** Tiles fetched in one request at most. */
export const MAX_RUN = 12;

/** One tile's values, row-major rows × cols, sampled as its request says. */
export interface CachedTile {
  key: TileKey;
  req: TileRequest;
  rows: number;
  cols: number;
  a: Float32Array;
  b: Float32Array;
  /** Last use (fetched or drawn), for eviction. */
  used: number;
}

export interface TileSchedulerOptions {
  /** A batch of tiles arrived (cached, the cache trimmed): draw, and schedule again. */
  onTiles?: () => void;
  /** Fraction of the overview cached, after each overview tile. */
  onProgress?: (fraction: number) => void;
  /** The whole overview is cached. */
  onReady?: () => void;
  /** A request failed (not when it was cancelled or superseded). */
  onError?: (err: Error) => void;
  /** Tiles kept beyond the overview (default CACHE_LIMIT). */
  cacheLimit?: number;
  /** Requests on their way at once (default MAX_IN_FLIGHT). */
  maxInFlight?: number;
  /** Tiles of one row fetched in one request at most (default MAX_RUN). */
  maxRun?: number;
}

/** What a schedule call left: tiles wanted but not cached, and whether the picture is whole. */
export interface ScheduleState {
  /** Wanted tiles not yet cached (in flight or queued). */
  pending: number;
  /** The step the view is computed at. */
  step: number;
  /** The overview and every wanted tile are cached. */
  complete: boolean;
}

interface InFlight { ctl: AbortController; ids: string[] }

export class TileScheduler {
  private source: TriangleSource | null = null;
  /** Bumped by every new source: results for an older one are dropped. */
  private generation = 0;
  private readonly cache = new Map<string, CachedTile>();
  /** Requests on their way, by the id of each tile they will fill. */
  private readonly inFlight = new Map<string, InFlight>();
  private overview: TileKey[] = [];
  private overviewIds = new Set<string>();
  private overviewLeft = 0;
  private ovStep = 1;
  private isReady = false;
  private clock = 0;
  private readonly cacheLimit: number;
  private readonly maxInFlight: number;
  private readonly maxRun: number;

  constructor(private readonly opts: TileSchedulerOptions = {}) {
    this.cacheLimit = opts.cacheLimit ?? CACHE_LIMIT;
    this.maxInFlight = opts.maxInFlight ?? MAX_IN_FLIGHT;
    this.maxRun = opts.maxRun ?? MAX_RUN;
  }

  /** A new source (or none): everything cached or on its way for the old one is dropped. */
  setSource(source: TriangleSource | null): void {
    this.abortAll();
    this.cache.clear();
    this.generation++;
    this.source = source;
    this.overview = [];
    this.overviewIds = new Set();
    this.overviewLeft = 0;
    this.isReady = false;
  }

  /**
   * The overview's step (the whole triangle at screen resolution). Its tiles are fetched
   * first and never evicted; a new step cancels what is on its way.
   */
  setOverview(step: number): void {
    this.ovStep = step;
    if (!this.source) return;
    this.abortAll();
    this.overview = allTiles(this.source.n, step);
    this.overviewIds = new Set(this.overview.map((t) => t.id));
    this.overviewLeft = this.overview.filter((t) => !this.cache.has(t.id)).length;
    this.isReady = this.overviewLeft === 0;
  }

  get overviewStep(): number { return this.ovStep; }
  /** Whether the whole overview is cached. */
  get ready(): boolean { return this.isReady; }
  /** Tiles cached, the overview's included. */
  get size(): number { return this.cache.size; }
  /** Bytes of the cached values (D and D*, or Z and Z*). */
  get bytes(): number {
    let total = 0;
    for (const t of this.cache.values()) total += t.a.byteLength + t.b.byteLength;
    return total;
  }

  /** Tiles still to fetch for view `vp`, in order: the overview's, then the visible ones. */
  wanted(vp: Viewport, dpr: number): TileKey[] {
    const src = this.source;
    if (!src) return [];
    const out: TileKey[] = [];
    for (const t of this.overview) if (!this.cache.has(t.id)) out.push(t);
    const step = targetStep(vp, dpr, this.ovStep);
    if (step < this.ovStep) for (const t of visibleTiles(vp, src.n, step)) if (!this.cache.has(t.id)) out.push(t);
    return out;
  }

  /** Cancels what view `vp` no longer shows and starts what it needs, up to maxInFlight requests. */
  schedule(vp: Viewport, dpr: number): ScheduleState {
    const src = this.source;
    const step = targetStep(vp, dpr, this.ovStep);
    if (!src) return { pending: 0, step, complete: false };
    const wanted = this.wanted(vp, dpr);
    const wantedIds = new Set(wanted.map((t) => t.id));
    // Cancel what left the screen (superseded by a newer view).
    for (const g of new Set(this.inFlight.values())) {
      if (!g.ids.some((id) => wantedIds.has(id))) {
        g.ctl.abort();
        this.forget(g);
      }
    }
    let free = this.maxInFlight - new Set(this.inFlight.values()).size;
    for (const t of wanted) {
      if (free <= 0) break;
      if (this.inFlight.has(t.id)) continue;
      this.fetch(src, this.rowRun(t, wantedIds));
      free--;
    }
    return { pending: wanted.length, step, complete: wanted.length === 0 && this.isReady };
  }

  /**
   * The cached tiles that cover view `vp`, coarsest first (so finer ones paint over them):
   * the overview, and the two steps at and above the view's resolution. `whole` says the view
   * shows the whole triangle (then every overview tile shows). Marks them used.
   */
  drawList(vp: Viewport, dpr: number, whole: boolean): CachedTile[] {
    const src = this.source;
    if (!src) return [];
    const ov = this.ovStep;
    const target = targetStep(vp, dpr, ov);
    const levels = [ov];
    if (target * 2 < ov) levels.push(target * 2);
    if (target < ov) levels.push(target);
    const out: CachedTile[] = [];
    for (const step of levels) {
      for (const key of step === ov && whole ? this.overview : visibleTiles(vp, src.n, step)) {
        const t = this.cache.get(key.id);
        if (!t) continue;
        t.used = ++this.clock;
        out.push(t);
      }
    }
    return out;
  }

  /** The values at pair (i, j) from the finest cached tile holding it; exact at step 1. */
  lookup(i: number, j: number): { a: number; b: number; exact: boolean } | null {
    let best: CachedTile | undefined;
    for (let s = 1; s <= this.ovStep && !best; s *= 2) {
      const span = TILE * s;
      best = this.cache.get(tileKey(s, Math.floor(i / span), Math.floor(j / span)).id);
    }
    if (!best) return null;
    const s = best.key.step;
    const r = Math.min(best.rows - 1, Math.floor((i - best.req.i0) / s));
    const c = Math.min(best.cols - 1, Math.floor((j - best.req.j0) / s));
    return { a: best.a[r * best.cols + c]!, b: best.b[r * best.cols + c]!, exact: s === 1 };
  }

  /** Cancels every request on its way. */
  abortAll(): void {
    for (const g of this.inFlight.values()) g.ctl.abort();
    this.inFlight.clear();
  }

  /** Cancels everything and drops the cache; results still arriving are ignored. */
  destroy(): void {
    this.abortAll();
    this.generation++;
    this.cache.clear();
  }

  private forget(g: InFlight): void {
    for (const id of g.ids) if (this.inFlight.get(id) === g) this.inFlight.delete(id);
  }

  /**
   * The wanted tiles of t's row contiguous with it, as one request: fewer round trips to the
   * workers, and a band of rows is what the kernel is fastest at.
   */
  private rowRun(t: TileKey, wanted: Set<string>): TileKey[] {
    const free = (b: number) => {
      const id = tileKey(t.step, t.a, b).id;
      return wanted.has(id) && !this.inFlight.has(id) && !this.cache.has(id);
    };
    let b0 = t.b;
    let b1 = t.b;
    while (b1 - b0 + 1 < this.maxRun && free(b1 + 1)) b1++;
    while (b1 - b0 + 1 < this.maxRun && b0 - 1 >= t.a && free(b0 - 1)) b0--;
    const run: TileKey[] = [];
    for (let b = b0; b <= b1; b++) run.push(tileKey(t.step, t.a, b));
    return run;
  }

  private fetch(src: TriangleSource, run: TileKey[]): void {
    const gen = this.generation;
    const group: InFlight = { ctl: new AbortController(), ids: run.map((t) => t.id) };
    for (const id of group.ids) this.inFlight.set(id, group);
    const first = tileRequest(run[0]!, src.n);
    const last = tileRequest(run[run.length - 1]!, src.n);
    const req: TileRequest = { i0: first.i0, i1: first.i1, j0: first.j0, j1: last.j1, step: first.step };
    src.tile(req, group.ctl.signal).then((r) => {
      if (gen !== this.generation || group.ctl.signal.aborted) return;
      this.forget(group);
      const step = first.step ?? 1;
      // The run's columns, cut into its tiles.
      for (const t of run) {
        const tr = tileRequest(t, src.n);
        const c0 = (tr.j0 - req.j0) / step;
        const cols = Math.ceil((tr.j1 - tr.j0) / step);
        const rows = r.rows;
        const a = new Float32Array(rows * cols);
        const b = new Float32Array(rows * cols);
        for (let row = 0; row < rows; row++) {
          a.set(r.a.subarray(row * r.cols + c0, row * r.cols + c0 + cols), row * cols);
          b.set(r.b.subarray(row * r.cols + c0, row * r.cols + c0 + cols), row * cols);
        }
        this.add({ key: t, req: tr, rows, cols, a, b, used: 0 });
      }
      this.evict();
      this.opts.onTiles?.();
    }, (err: unknown) => {
      this.forget(group);
      if (gen !== this.generation || group.ctl.signal.aborted) return;
      this.opts.onError?.(err instanceof Error ? err : new Error(String(err)));
    });
  }

  private add(tile: CachedTile): void {
    tile.used = ++this.clock;
    this.cache.set(tile.key.id, tile);
    if (this.isReady || tile.key.step !== this.ovStep || !this.overviewIds.has(tile.key.id)) return;
    this.overviewLeft--;
    this.opts.onProgress?.(1 - this.overviewLeft / Math.max(1, this.overview.length));
    if (this.overviewLeft <= 0) {
      this.isReady = true;
      this.opts.onReady?.();
    }
  }

  /** Keeps the cache within the overview plus cacheLimit tiles, dropping the least recently used. */
  private evict(): void {
    const limit = this.cacheLimit + this.overview.length;
    if (this.cache.size <= limit) return;
    const candidates = [...this.cache.values()].filter((t) => !this.overviewIds.has(t.key.id)).sort((p, q) => p.used - q.used);
    const excess = this.cache.size - limit;
    for (let k = 0; k < excess && k < candidates.length; k++) this.cache.delete(candidates[k]!.key.id);
  }
}
