import { describe, expect, it } from 'vitest';
import { allTiles, screenOverviewStep, targetStep, tileRequest, visibleTiles, TILE } from '../../src/similarity/tilePyramid';
import { cellAt, fitViewport, zoomAt, zoomLimits } from '../../src/similarity/triangleGeometry';

function rng(seed: number): () => number {
  let s = seed >>> 0;
  return () => ((s = (s * 1664525 + 1013904223) >>> 0) / 2 ** 32);
}

describe('tile scheduling', () => {
  it('covers the upper triangle exactly once at any step (the overview)', () => {
    for (const [n, step, size] of [[300, 1, 64], [1000, 4, 32], [777, 2, 50]] as const) {
      const seen = new Uint8Array(n * n);
      for (const t of allTiles(n, step, size)) {
        const r = tileRequest(t, n, size);
        for (let i = r.i0; i < r.i1; i++) for (let j = r.j0; j < r.j1; j++) seen[i * n + j]!++;
      }
      let wrong = 0;
      for (let i = 0; i < n; i++) for (let j = i; j < n; j++) if (seen[i * n + j] !== 1) wrong++;
      expect(wrong).toBe(0);
    }
  });

  it('asks for every tile under a visible cell, and few more', () => {
    const r = rng(3);
    for (let trial = 0; trial < 25; trial++) {
      const n = 500 + Math.floor(r() * 20000);
      const W = 640;
      const H = 320;
      const vp = zoomAt(fitViewport(n, W, H), 1 + r() * 200, r() * W, r() * H, n);
      const step = targetStep(vp, 1, screenOverviewStep(n, W, H, 1));
      const tiles = visibleTiles(vp, n, step);
      const ids = new Set(tiles.map((t) => t.id));
      const span = TILE * step;
      const missed: string[] = [];
      for (let py = 0; py < H; py += 5) {
        for (let px = 0; px < W; px += 5) {
          const c = cellAt(vp, px + 0.5, py + 0.5, n);
          if (!c) continue;
          const a = Math.floor(c.i / span);
          const b = Math.floor(c.j / span);
          if (!ids.has(`${step}:${a}:${b}`)) missed.push(`cell ${c.i},${c.j} in tile ${a},${b}`);
        }
      }
      expect(missed).toEqual([]);
      // Each tile at screen resolution covers at least ~TILE²/2 pixels' worth of screen area, so
      // the count follows the screen, not N².
      const samples = (W * H) / (TILE * TILE);
      expect(tiles.length).toBeLessThan(8 * samples + 40);
    }
  });

  it('starts with the tile at the middle of the view', () => {
    const n = 20000;
    const vp = zoomAt(fitViewport(n, 1000, 500), 30, 400, 450, n);
    const step = targetStep(vp, 1, screenOverviewStep(n, 1000, 500, 1));
    const tiles = visibleTiles(vp, n, step);
    const c = cellAt(vp, 500, 250, n)!;
    const first = tileRequest(tiles[0]!, n);
    const second = tileRequest(tiles[tiles.length - 1]!, n);
    const dist = (q: typeof first) => Math.abs((q.i0 + q.i1 + q.j0 + q.j1) / 4 - (c.i + c.j) / 2);
    expect(dist(first)).toBeLessThanOrEqual(dist(second));
    expect(c.i).toBeGreaterThanOrEqual(first.i0 - TILE * step);
    expect(c.i).toBeLessThan(first.i1 + TILE * step);
  });

  it('computes at screen resolution: the overview has no fewer samples than pixels', () => {
    for (const [n, w, h, dpr] of [[5202, 1000, 500, 1], [5202, 760, 380, 2], [141, 760, 380, 1], [100000, 1200, 600, 1]] as const) {
      const s = screenOverviewStep(n, w, h, dpr);
      const k = zoomLimits(n, w, h).kMin;
      expect(n / s).toBeGreaterThanOrEqual(Math.min(n, w * dpr) - 1e-9);
      expect(s === 1 || (n / (2 * s)) < w * dpr + 1e-9).toBe(true);
      // zoomed fully in, the target step is 1 (full resolution)
      const vp = zoomAt(fitViewport(n, w, h), 1e9, w / 2, h, n);
      expect(targetStep(vp, dpr, s)).toBe(1);
      expect(targetStep(fitViewport(n, w, h), dpr, s)).toBe(s);
      expect(k).toBeGreaterThan(0);
    }
  });

  it('never asks for tiles wholly below the diagonal', () => {
    const n = 3000;
    const vp = zoomAt(fitViewport(n, 800, 400), 10, 100, 400, n);
    for (const t of visibleTiles(vp, n, 1)) expect(t.b).toBeGreaterThanOrEqual(t.a);
  });
});
