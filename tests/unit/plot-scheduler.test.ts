import { describe, expect, it } from 'vitest';
import { tileShape, type TileRequest } from '../../src/similarity/tile';
import type { TriangleSource, TileValues } from '../../src/similarity/source';
import { allTiles, screenOverviewStep, targetStep, tileRequest, visibleTiles, TILE } from '../../src/similarity/tilePyramid';
import { MAX_IN_FLIGHT, MAX_RUN, TileScheduler, type TileSchedulerOptions } from '../../src/similarity/tileScheduler';
import { cellAt, fitViewport, panBy, zoomAt, type Viewport } from '../../src/similarity/triangleGeometry';

/**
 * Values a source returns, made checkable: at every sampled pair, a = its row frame i and
 * b = its column frame j (exact in float32 for these sizes), so any value read back names the
 * pair it came from.
 */
function pairValues(req: TileRequest): TileValues {
  const { rows, cols } = tileShape(req);
  const s = req.step ?? 1;
  const a = new Float32Array(rows * cols);
  const b = new Float32Array(rows * cols);
  for (let r = 0; r < rows; r++) {
    for (let c = 0; c < cols; c++) {
      a[r * cols + c] = req.i0 + r * s;
      b[r * cols + c] = req.j0 + c * s;
    }
  }
  return { a, b, rows, cols };
}

interface Call { req: TileRequest; signal: AbortSignal; settled: boolean; settle(ok?: boolean): void }

/** A source whose requests wait until the test settles them; `honourAbort` false ignores cancellation. */
function testSource(n: number, honourAbort = true) {
  const calls: Call[] = [];
  const source: TriangleSource = {
    n, fps: 120, kind: 'distance',
    tile(req, signal) {
      return new Promise<TileValues>((resolve, reject) => {
        const call: Call = {
          req, signal, settled: false,
          settle(ok = true) {
            if (call.settled) return;
            call.settled = true;
            if (ok) resolve(pairValues(req));
            else reject(new Error('the kernel failed'));
          },
        };
        if (honourAbort) {
          signal.addEventListener('abort', () => {
            if (call.settled) return;
            call.settled = true;
            reject(new DOMException('Aborted', 'AbortError'));
          });
        }
        calls.push(call);
      });
    },
  };
  return { source, calls, open: () => calls.filter((c) => !c.settled) };
}

const flush = () => new Promise((r) => setTimeout(r, 0));

/** A scheduler wired as the plot wires it: every batch of tiles schedules the current view again. */
function setup(n: number, opts: TileSchedulerOptions = {}, honourAbort = true) {
  const W = 1000;
  const H = 500;
  const src = testSource(n, honourAbort);
  const state = { vp: fitViewport(n, W, H), batches: 0, progress: [] as number[], ready: 0, errors: [] as Error[] };
  const tiles: TileScheduler = new TileScheduler({
    ...opts,
    onTiles: () => { state.batches++; tiles.schedule(state.vp, 1); },
    onProgress: (f) => state.progress.push(f),
    onReady: () => state.ready++,
    onError: (e) => state.errors.push(e),
  });
  tiles.setSource(src.source);
  const ov = screenOverviewStep(n, W, H, 1);
  tiles.setOverview(ov);
  const view = (vp: Viewport) => { state.vp = vp; return tiles.schedule(vp, 1); };
  /** Answers every open request (and those they lead to) until nothing is on its way. */
  const settleAll = async () => {
    for (let round = 0; round < 10_000 && src.open().length; round++) {
      for (const c of src.open()) c.settle();
      await flush();
    }
  };
  return { tiles, src, state, ov, view, settleAll, W, H };
}

/** The tiles a request covers: one tile row, contiguous columns. */
function tilesOf(req: TileRequest): { a: number; b0: number; b1: number; step: number } {
  const step = req.step ?? 1;
  const span = TILE * step;
  return { a: req.i0 / span, b0: req.j0 / span, b1: Math.ceil(req.j1 / span) - 1, step };
}

describe('tile scheduler: what to fetch next', () => {
  it('fetches the overview first, from the identity axis outwards, two row runs at a time', async () => {
    const n = 6000;
    const { tiles, src, state, ov, view, settleAll } = setup(n);
    expect(ov).toBeGreaterThan(1);
    const st = view(state.vp);
    expect(st.step).toBe(ov);
    expect(st.complete).toBe(false);
    const overview = allTiles(n, ov);
    expect(st.pending).toBe(overview.length);
    expect(src.calls.length).toBe(MAX_IN_FLIGHT);
    // The first request starts at the first tile on the identity axis and runs along its row.
    const first = tilesOf(src.calls[0]!.req);
    expect(first).toEqual({ a: 0, b0: 0, b1: Math.min(MAX_RUN, Math.ceil(n / (TILE * ov))) - 1, step: ov });
    expect(tilesOf(src.calls[1]!.req)).toMatchObject({ a: 1, b0: 1, step: ov });
    // Never more than two on their way, every request one tile row, until all is cached.
    let most = 0;
    for (let round = 0; round < 1000 && src.open().length; round++) {
      most = Math.max(most, src.open().length);
      for (const c of src.open()) {
        const t = tilesOf(c.req);
        expect(c.req.i1 - c.req.i0).toBeLessThanOrEqual(TILE * t.step);
        expect(t.b1 - t.b0 + 1).toBeLessThanOrEqual(MAX_RUN);
      }
      src.open()[0]!.settle();
      await flush();
    }
    await settleAll();
    expect(most).toBe(MAX_IN_FLIGHT);
    expect(tiles.ready).toBe(true);
    expect(state.ready).toBe(1);
    expect(tiles.size).toBe(overview.length);
    expect(tiles.wanted(state.vp, 1)).toEqual([]);
    expect(view(state.vp)).toEqual({ pending: 0, step: ov, complete: true });
    // Progress runs up to 1, one step per overview tile.
    expect(state.progress.length).toBe(overview.length);
    expect(state.progress.every((p, k) => k === 0 || p > state.progress[k - 1]!)).toBe(true);
    expect(state.progress[state.progress.length - 1]).toBe(1);
  });

  it('then the visible tiles at the view’s resolution, the one under the middle first', async () => {
    const n = 6000;
    const { tiles, src, state, ov, view, settleAll, W, H } = setup(n);
    view(state.vp);
    await settleAll();
    const before = src.calls.length;
    const vp = zoomAt(state.vp, 40, W / 2, H * 0.8, n);
    const st = view(vp);
    const step = targetStep(vp, 1, ov);
    expect(step).toBeLessThan(ov);
    expect(st.step).toBe(step);
    const visible = visibleTiles(vp, n, step);
    expect(st.pending).toBe(visible.length);
    const fresh = src.calls.slice(before);
    expect(fresh.length).toBe(MAX_IN_FLIGHT);
    // The cell in the middle of the screen is in the first request.
    const mid = cellAt(vp, W / 2, H / 2, n)!;
    const r = fresh[0]!.req;
    expect(fresh[0]!.req.step).toBe(step);
    expect(mid.i >= r.i0 && mid.i < r.i1 && mid.j >= r.j0 && mid.j < r.j1).toBe(true);
    await settleAll();
    expect(tiles.wanted(vp, 1)).toEqual([]);
    expect(view(vp).complete).toBe(true);
    // The zoomed picture reads exact values, the rest of the plot the overview's samples.
    expect(tiles.lookup(mid.i, mid.j)).toEqual({ a: mid.i, b: mid.j, exact: step === 1 });
    const far = tiles.lookup(5, n - 7)!;
    expect(far.exact).toBe(false);
    expect(far.a).toBe(Math.floor(5 / ov) * ov);
    expect(far.b).toBe(Math.floor((n - 7) / ov) * ov);
  });

  it('asks for nothing without a source, and nothing again for what is cached', async () => {
    const tiles = new TileScheduler();
    const vp = fitViewport(1000, 1000, 500);
    expect(tiles.schedule(vp, 1)).toMatchObject({ pending: 0, complete: false });
    expect(tiles.lookup(3, 4)).toBeNull();
    const { src, state, view, settleAll } = setup(1000);
    view(state.vp);
    await settleAll();
    const count = src.calls.length;
    view(state.vp);
    view(panBy(state.vp, 10, 0, 1000));
    expect(src.calls.length).toBe(count);
  });
});

describe('tile scheduler: cancellation and supersession', () => {
  it('cancels the requests whose tiles left the screen when the view moves', async () => {
    const n = 20_000;
    const { tiles, src, state, view, settleAll, W, H } = setup(n);
    view(state.vp);
    await settleAll();
    const here = zoomAt(state.vp, 200, W * 0.2, H, n);
    view(here);
    const leaving = src.open();
    expect(leaving.length).toBe(MAX_IN_FLIGHT);
    // Far along the clip: none of those tiles is on screen any more.
    const there = panBy(here, -W * 20, 0, n);
    view(there);
    expect(leaving.every((c) => c.signal.aborted)).toBe(true);
    const next = src.open();
    expect(next.length).toBe(MAX_IN_FLIGHT);
    const wanted = new Set(visibleTiles(there, n, targetStep(there, 1, tiles.overviewStep)).map((t) => t.id));
    for (const c of next) {
      const t = tilesOf(c.req);
      for (let b = t.b0; b <= t.b1; b++) expect(wanted.has(`${t.step}:${t.a}:${b}`)).toBe(true);
    }
    await settleAll();
    expect(tiles.wanted(there, 1)).toEqual([]);
  });

  it('keeps a request that still fills a tile on screen', async () => {
    const n = 20_000;
    const { src, state, view, settleAll, W, H } = setup(n);
    view(state.vp);
    await settleAll();
    const here = zoomAt(state.vp, 60, W / 2, H, n);
    view(here);
    const open = src.open();
    view(panBy(here, 3, 0, n));
    expect(open.some((c) => !c.signal.aborted)).toBe(true);
  });

  it('drops a cancelled request’s late answer', async () => {
    const n = 20_000;
    const { tiles, src, state, view, settleAll, W, H } = setup(n, {}, false);
    view(state.vp);
    await settleAll();
    const size = tiles.size;
    const here = zoomAt(state.vp, 200, W * 0.2, H, n);
    view(here);
    const late = src.open();
    const there = panBy(here, -W * 20, 0, n);
    view(there);
    expect(late.every((c) => c.signal.aborted)).toBe(true);
    // The source ignores the cancellation and answers anyway.
    for (const c of late) c.settle();
    await flush();
    expect(tiles.size).toBe(size);
    // Back there, those tiles are still to fetch.
    const again = new Set(tiles.wanted(here, 1).map((t) => t.id));
    for (const c of late) {
      const t = tilesOf(c.req);
      for (let b = t.b0; b <= t.b1; b++) expect(again.has(`${t.step}:${t.a}:${b}`)).toBe(true);
    }
  });

  it('drops everything of a replaced source, answers arriving later included', async () => {
    const n = 5000;
    const { tiles, src, state, view } = setup(n, {}, false);
    view(state.vp);
    const old = src.open();
    expect(old.length).toBe(MAX_IN_FLIGHT);
    const other = testSource(300);
    tiles.setSource(other.source);
    expect(old.every((c) => c.signal.aborted)).toBe(true);
    for (const c of old) c.settle();
    await flush();
    expect(tiles.size).toBe(0);
    expect(state.batches).toBe(0);
    expect(state.progress).toEqual([]);
    expect(tiles.lookup(0, 0)).toBeNull();
    // The new source starts from its own overview.
    tiles.setOverview(1);
    tiles.schedule(fitViewport(300, 1000, 500), 1);
    expect(other.open().map((c) => c.req.i0)).toEqual([0, TILE]);
  });

  it('cancels what is on its way when the overview changes resolution', () => {
    const n = 8000;
    const { tiles, src, state, ov, view } = setup(n);
    view(state.vp);
    const open = src.open();
    tiles.setOverview(ov * 2);
    expect(open.every((c) => c.signal.aborted)).toBe(true);
    expect(tiles.ready).toBe(false);
  });

  it('reports a failed request, and never a cancelled one', async () => {
    const n = 5000;
    const { tiles, src, state, view, W, H } = setup(n);
    view(state.vp);
    src.open()[0]!.settle(false);
    await flush();
    expect(state.errors.map((e) => e.message)).toEqual(['the kernel failed']);
    // What failed is wanted again and asked for again.
    expect(tiles.wanted(state.vp, 1).length).toBeGreaterThan(0);
    view(zoomAt(state.vp, 300, W / 2, H, n));
    tiles.setSource(null);
    await flush();
    expect(state.errors.length).toBe(1);
  });
});

describe('tile scheduler: the cache', () => {
  it('keeps the overview and at most cacheLimit more tiles, evicting the least recently drawn', async () => {
    const n = 40_000;
    const limit = 30;
    const { tiles, state, ov, view, settleAll, W, H } = setup(n, { cacheLimit: limit });
    view(state.vp);
    await settleAll();
    const overview = allTiles(n, ov).length;
    expect(tiles.size).toBe(overview);
    // Visit views along the clip, drawing each.
    const views: Viewport[] = [];
    let vp = zoomAt(state.vp, 300, 5, H, n);
    for (let k = 0; k < 12; k++) {
      views.push(vp);
      view(vp);
      await settleAll();
      tiles.drawList(vp, 1, false);
      expect(tiles.size).toBeLessThanOrEqual(overview + limit);
      // The memory bound: no more than that many tiles' worth of D and D*.
      expect(tiles.bytes).toBeLessThanOrEqual((overview + limit) * TILE * TILE * 2 * 4);
      vp = panBy(vp, -W * 1.5, 0, n);
    }
    // The overview is whole, never evicted.
    expect(tiles.wanted(fitViewport(n, W, H), 1)).toEqual([]);
    expect(tiles.ready).toBe(true);
    // The most recent view is all cached, the first ones are gone.
    expect(tiles.wanted(views[views.length - 1]!, 1)).toEqual([]);
    expect(tiles.wanted(views[0]!, 1).length).toBeGreaterThan(0);
    // Drawing a view again keeps it: the oldest view still cached, drawn, outlives the one
    // visited after it while new views fill the cache.
    const a = views.findIndex((v) => tiles.wanted(v, 1).length === 0);
    expect(a).toBeGreaterThan(0);
    expect(a).toBeLessThan(views.length - 2);
    const kept = views[a]!;
    const after = views[a + 1]!;
    tiles.drawList(kept, 1, false);
    let visits = 0;
    while (tiles.wanted(after, 1).length === 0 && visits < 50) {
      vp = panBy(vp, -W * 1.5, 0, n);
      view(vp);
      await settleAll();
      visits++;
    }
    expect(tiles.wanted(after, 1).length).toBeGreaterThan(0);
    expect(tiles.wanted(kept, 1)).toEqual([]);
    expect(tiles.size).toBeLessThanOrEqual(overview + limit);
  });

  it('draws the overview under the finer tiles, coarsest first', async () => {
    const n = 6000;
    const { tiles, state, ov, view, settleAll, W, H } = setup(n);
    view(state.vp);
    await settleAll();
    expect(tiles.drawList(state.vp, 1, true).length).toBe(allTiles(n, ov).length);
    const vp = zoomAt(state.vp, 40, W / 2, H, n);
    view(vp);
    await settleAll();
    const list = tiles.drawList(vp, 1, false);
    const steps = list.map((t) => t.key.step);
    expect(steps[0]).toBe(ov);
    expect([...steps].sort((p, q) => q - p)).toEqual(steps);
    expect(steps[steps.length - 1]).toBe(targetStep(vp, 1, ov));
    // Each tile's values are its own request's, cut out of the row run they came in.
    for (const t of list) {
      expect(t.req).toEqual(tileRequest(t.key, n));
      const want = pairValues(t.req);
      expect([t.rows, t.cols]).toEqual([want.rows, want.cols]);
      expect(t.a).toEqual(want.a);
      expect(t.b).toEqual(want.b);
    }
  });
});
