import { describe, expect, it } from 'vitest';
import {
  cellAt, cellCentre, clampViewport, fitViewport, pairTransform, resizeViewport, panBy, stepForScale, toPlot, toScreen,
  visibleRange, zoomAt, zoomLimits, type Viewport,
} from '../../src/views/triangleGeometry';

/** Deterministic pseudo-random numbers in [0, 1). */
function rng(seed: number): () => number {
  let s = seed >>> 0;
  return () => ((s = (s * 1664525 + 1013904223) >>> 0) / 2 ** 32);
}

describe('triangle geometry', () => {
  it('puts cell (i, j) at x = (i + j)/2, height |j − i|/2, and reads it back', () => {
    const vp: Viewport = { width: 800, height: 400, x0: 10, y0: 3, k: 7.3 };
    const r = rng(1);
    for (let t = 0; t < 500; t++) {
      const i = Math.floor(r() * 200);
      const j = i + Math.floor(r() * 100);
      const c = cellCentre(vp, i, j);
      const p = toPlot(vp, c.px, c.py);
      expect(p.x).toBeCloseTo((i + j) / 2, 9);
      expect(p.h).toBeCloseTo((j - i) / 2, 9);
      expect(cellAt(vp, c.px, c.py, 1000)).toEqual({ i, j });
    }
  });

  it('has the identity axis at the bottom and time running to the right', () => {
    const n = 100;
    const vp = fitViewport(n, 1000, 500);
    const first = toScreen(vp, 0, 0);
    const last = toScreen(vp, n - 1, 0);
    expect(first.py).toBeCloseTo(500, 6);
    expect(last.px).toBeGreaterThan(first.px);
    const apex = cellCentre(vp, 0, n - 1);
    expect(apex.py).toBeLessThan(first.py);
    expect(apex.px).toBeCloseTo((first.px + last.px) / 2, 6);
    // below the axis there is no cell
    expect(cellAt(vp, 500, 500.5, n)).toBeNull();
  });

  it('fits the whole triangle, edge to edge on a 2:1 plot and centred otherwise', () => {
    for (const [n, w, h] of [[5202, 1000, 500], [343, 760, 380], [100, 900, 200], [50, 300, 300]] as const) {
      const vp = fitViewport(n, w, h);
      const left = toScreen(vp, -0.5, 0);
      const right = toScreen(vp, n - 0.5, 0);
      const apex = toScreen(vp, (n - 1) / 2, n / 2);
      expect(left.px).toBeGreaterThanOrEqual(-1e-6);
      expect(right.px).toBeLessThanOrEqual(w + 1e-6);
      expect(apex.py).toBeGreaterThanOrEqual(-1e-6);
      expect(Math.abs(left.px - (w - right.px))).toBeLessThan(1e-6);
      if (w === 2 * h) expect(right.px - left.px).toBeCloseTo(w, 6);
    }
  });

  it('zooms about the pointer and stays within limits', () => {
    const n = 5000;
    let vp = fitViewport(n, 1000, 500);
    const { kMin, kMax } = zoomLimits(n, 1000, 500);
    const before = toPlot(vp, 300, 420);
    vp = zoomAt(vp, 4, 300, 420, n);
    const after = toPlot(vp, 300, 420);
    expect(after.x).toBeCloseTo(before.x, 9);
    expect(after.h).toBeCloseTo(before.h, 9);
    for (let s = 0; s < 40; s++) vp = zoomAt(vp, 2, 500, 250, n);
    expect(vp.k).toBe(kMax);
    // down to single frames: a cell is tens of pixels wide
    expect(vp.k).toBeGreaterThanOrEqual(40);
    for (let s = 0; s < 80; s++) vp = zoomAt(vp, 0.5, 500, 250, n);
    expect(vp.k).toBe(kMin);
    expect(vp).toEqual(fitViewport(n, 1000, 500));
  });

  it('pans with a drag but never off the triangle', () => {
    const n = 2000;
    let vp = zoomAt(fitViewport(n, 1000, 500), 8, 500, 500, n);
    const x = vp.x0;
    vp = panBy(vp, -100, 0, n);
    expect(vp.x0).toBeCloseTo(x + 100 / vp.k, 9);
    vp = panBy(vp, 1e7, -1e7, n);
    expect(vp.x0).toBe(-0.5);
    expect(vp.y0).toBe(0);
    vp = panBy(vp, -1e7, 1e7, n);
    const right = vp.x0 + vp.width / vp.k;
    expect(right).toBeCloseTo(n - 0.5, 6);
    expect(vp.y0 + vp.height / vp.k).toBeCloseTo(n / 2, 6);
    expect(clampViewport(vp, n)).toEqual(vp);
  });

  it('bounds every visible cell in visibleRange', () => {
    const r = rng(7);
    let cells = 0;
    for (let t = 0; t < 30; t++) {
      const n = 200 + Math.floor(r() * 3000);
      let vp = fitViewport(n, 600, 300);
      vp = zoomAt(vp, 1 + r() * 30, r() * 600, r() * 300, n);
      const v = visibleRange(vp, n);
      const outside: string[] = [];
      for (let py = 0; py < 300; py += 7) {
        for (let px = 0; px < 600; px += 7) {
          const c = cellAt(vp, px + 0.5, py + 0.5, n);
          if (!c) continue;
          cells++;
          if (c.i < v.i0 || c.i >= v.i1 || c.j < v.j0 || c.j >= v.j1) outside.push(`${c.i},${c.j}`);
        }
      }
      expect(outside).toEqual([]);
    }
    // (a zoomed view may lie wholly outside the triangle, but most do not)
    expect(cells).toBeGreaterThan(1000);
  });

  it('gives a canvas transform that lands image texel (row i, column j) on the cell', () => {
    const vp: Viewport = { width: 700, height: 350, x0: 40.5, y0: 12, k: 3.25 };
    const dpr = 2;
    const [a, b, c, d, e, f] = pairTransform(vp, dpr);
    for (const [i, j] of [[50, 60], [47, 200], [120, 121], [80, 80]] as const) {
      const u = j;
      const w = i;
      const px = a * u + c * w + e;
      const py = b * u + d * w + f;
      const want = cellCentre(vp, i, j);
      expect(px).toBeCloseTo(want.px * dpr, 9);
      expect(py).toBeCloseTo(want.py * dpr, 9);
    }
  });

  it('picks power-of-two steps no coarser than a device pixel', () => {
    expect(stepForScale(10, 1)).toBe(1);
    expect(stepForScale(1, 1)).toBe(1);
    expect(stepForScale(1000 / 5202, 1)).toBe(4);
    expect(stepForScale(1000 / 5202, 2)).toBe(2);
    for (const k of [0.01, 0.05, 0.3, 0.7]) {
      const s = stepForScale(k, 1);
      expect(s * k).toBeLessThanOrEqual(1);
      expect(2 * s * k).toBeGreaterThan(1);
    }
  });
});

describe('resizing the plot', () => {
  it('keeps a whole-clip view whole, even from a tiny hidden layout', () => {
    const n = 251;
    const hidden = fitViewport(n, 60, 40);
    expect(resizeViewport(hidden, 1000, 500, n)).toEqual(fitViewport(n, 1000, 500));
  });
  it('keeps a zoomed view zoomed by the same factor over the fit', () => {
    const n = 1000;
    const fit = fitViewport(n, 800, 400);
    const zoomed = { ...fit, k: fit.k * 4 };
    const r = resizeViewport(zoomed, 400, 200, n);
    expect(r.k / fitViewport(n, 400, 200).k).toBeCloseTo(4, 6);
  });
});
