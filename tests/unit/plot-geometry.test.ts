import { describe, expect, it } from 'vitest';
import {
  cellAt, cellCentre, clampViewport, fitViewport, pairTransform, pictureRaster, pixelToPair, rasterPairs, resizeViewport,
  panBy, spanCorners, stepForScale, toPlot, toScreen, visibleFrames, visibleRange, zoomAt, zoomLimits, type TriangleRaster,
  type Viewport,
} from '../../src/similarity/triangleGeometry';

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

describe('sub-triangles of frames', () => {
  it('has the outer edges of its end cells on the axis and cell (a, b) at the apex', () => {
    const n = 300;
    const vp = fitViewport(n, 900, 450);
    for (const [a, b] of [[0, n - 1], [10, 10], [20, 75], [140, 299]] as const) {
      const [left, right, apex] = spanCorners(a, b);
      expect(left.h).toBe(0);
      expect(right.h).toBe(0);
      expect(right.x - left.x).toBe(b - a + 1);
      // Just inside each corner lies the span's own cell there.
      const inside = (x: number, h: number) => { const p = toScreen(vp, x, h); return cellAt(vp, p.px, p.py, n); };
      expect(inside(left.x + 0.01, 0.001)).toEqual({ i: a, j: a });
      expect(inside(right.x - 0.01, 0.001)).toEqual({ i: b, j: b });
      expect(inside(apex.x, apex.h - 0.01)).toEqual({ i: a, j: b });
      // and just outside the apex, nothing of the span (a cell with i < a or j > b).
      const above = inside(apex.x, apex.h + 0.01);
      if (above) expect(above.i < a || above.j > b).toBe(true);
    }
  });

  it('reads the frames on screen from the viewport', () => {
    const n = 1000;
    expect(visibleFrames(fitViewport(n, 800, 400), n)).toEqual({ from: 0, to: n });
    const vp: Viewport = { width: 800, height: 400, x0: 99.5, y0: 0, k: 4 };
    expect(visibleFrames(vp, n)).toEqual({ from: 99, to: 300 });
  });
});

describe('rasters of the whole triangle', () => {
  /**
   * The definition, in exact integers: pixel (px, py)'s centre sits at x = −½ + (px + ½)·n/w
   * frames along the axis and h = (H − py − ½)·(n/2)/H above it. Returned as u = x − h and
   * v = x + h over a common denominator.
   */
  function centre(r: TriangleRaster, px: number, py: number): { u: bigint; v: bigint; den: bigint } {
    const [w, H, n] = [BigInt(r.width), BigInt(r.height), BigInt(r.n)];
    const den = 4n * w * H;
    const x = 2n * H * (BigInt(2 * px + 1) * n - w); // x · den
    const h = w * BigInt(2 * (r.height - py) - 1) * n; // h · den
    return { u: x - h, v: x + h, den };
  }
  /** Whether frame k's interval [k − ½, k + ½) holds the exact coordinate c/den. */
  const holds = (k: number, c: bigint, den: bigint) => 2n * c >= BigInt(2 * k - 1) * den && 2n * c < BigInt(2 * k + 1) * den;
  const floorDiv = (p: bigint, q: bigint) => (p >= 0n ? p / q : -((-p + q - 1n) / q));

  const rasters: TriangleRaster[] = [
    pictureRaster(415, 400), pictureRaster(141, 401), pictureRaster(100, 200), pictureRaster(7, 33), pictureRaster(2400, 600),
    // live windows: 2W × W
    { width: 120, height: 60, n: 60 }, { width: 2, height: 1, n: 1 }, { width: 94, height: 47, n: 47 },
  ];

  it('puts every pixel centre in the cell that holds it, edges going up and right', () => {
    for (const r of rasters) {
      const wrong: string[] = [];
      for (let py = 0; py < r.height; py++) {
        for (let px = 0; px < r.width; px++) {
          const c = centre(r, px, py);
          const p = pixelToPair(r, px, py);
          // The cell holding it in half-open frame intervals, if it is one of the triangle's.
          const i = Number(floorDiv(2n * c.u + c.den, 2n * c.den));
          const j = Number(floorDiv(2n * c.v + c.den, 2n * c.den));
          const valid = i >= 0 && j <= r.n - 1 && i <= j;
          if (!holds(i, c.u, c.den) || !holds(j, c.v, c.den)) wrong.push(`bad reference at ${px},${py}`);
          if (valid ? !(p && p.i === i && p.j === j) : p !== null) wrong.push(`${r.width}×${r.height}/${r.n} pixel ${px},${py}`);
        }
      }
      expect(wrong.slice(0, 5)).toEqual([]);
    }
  });

  it('gives the live window at least one pixel per cell', () => {
    for (const W of [1, 2, 9, 60]) {
      const { i, j } = rasterPairs({ width: 2 * W, height: W, n: W });
      const seen = new Set<number>();
      for (let p = 0; p < i.length; p++) if (i[p]! >= 0) seen.add(i[p]! * W + j[p]!);
      expect(seen.size).toBe((W * (W + 1)) / 2);
    }
  });

  it('lists the cell of every pixel as pixelToPair does, −1 outside', () => {
    const r = pictureRaster(141, 401);
    const { i, j } = rasterPairs(r);
    let inside = 0;
    const differ: number[] = [];
    for (let py = 0, o = 0; py < r.height; py++) {
      for (let px = 0; px < r.width; px++, o++) {
        const p = pixelToPair(r, px, py);
        if (p) inside++;
        if (i[o] !== (p ? p.i : -1) || j[o] !== (p ? p.j : -1)) differ.push(o);
      }
    }
    expect(differ).toEqual([]);
    // About half the raster is the triangle.
    expect(inside / (r.width * r.height)).toBeCloseTo(0.5, 1);
    expect(pixelToPair(r, -1, 0)).toBeNull();
    expect(pixelToPair(r, 0, r.height)).toBeNull();
  });

  it('places cells where the page does: a 2:1 picture is the fitted plot, pixel for pixel', () => {
    // (At two pixels per frame every centre lies on a cell edge: the live window is not compared here.)
    for (const [n, width] of [[415, 400], [1316, 800], [97, 300]] as const) {
      const r = pictureRaster(n, width);
      const vp = fitViewport(n, r.width, r.height);
      const differ: string[] = [];
      let compared = 0;
      for (let py = 0; py < r.height; py++) {
        for (let px = 0; px < r.width; px++) {
          // Away from cell edges (where the page's floating point may fall either side).
          const q = toPlot(vp, px + 0.5, py + 0.5);
          const u = q.x - q.h;
          const v = q.x + q.h;
          if (Math.abs(u - Math.round(u)) > 0.499 || Math.abs(v - Math.round(v)) > 0.499) continue;
          compared++;
          const a = pixelToPair(r, px, py);
          const b = cellAt(vp, px + 0.5, py + 0.5, n);
          if (a?.i !== b?.i || a?.j !== b?.j) differ.push(`${n}/${width} pixel ${px},${py}`);
        }
      }
      expect(differ).toEqual([]);
      expect(compared).toBeGreaterThan(r.width * r.height * 0.9);
    }
  });
});

describe('marks cut to the screen', () => {
  it('keeps the on-screen part of a segment across a zoomed 100,000-frame plot', async () => {
    const { visibleSegment, toScreen } = await import('../../src/similarity/triangleGeometry');
    // 800×400 px showing frames 50,000…50,100 at 8 px per frame, from the axis up.
    const vp = { width: 800, height: 400, x0: 50_000, y0: 0, k: 8 };
    // The cursor's right arm at frame 50,050: from (50,050, 0) up to the far end of the clip.
    const c = 50_050, n = 100_000;
    const seg = visibleSegment(vp, { x: c, h: 0 }, { x: (c + n - 1) / 2, h: (n - 1 - c) / 2 }, 8)!;
    expect(seg).not.toBeNull();
    const [a, b] = seg.map((p) => toScreen(vp, p.x, p.h));
    // Both ends within the widened box, and the piece is the segment's own line (slope 1 in plot units).
    for (const p of [a!, b!]) {
      expect(p.px).toBeGreaterThanOrEqual(-8 - 1e-6);
      expect(p.px).toBeLessThanOrEqual(808 + 1e-6);
      expect(p.py).toBeGreaterThanOrEqual(-8 - 1e-6);
      expect(p.py).toBeLessThanOrEqual(408 + 1e-6);
    }
    expect(seg[1].h - seg[0].h).toBeCloseTo(seg[1].x - seg[0].x, 6);
    expect(seg[0]).toEqual({ x: c, h: 0 });
    expect(Math.hypot(b!.px - a!.px, b!.py - a!.py)).toBeLessThan(Math.hypot(816, 416));
    // Wholly off screen: nothing; wholly on: unchanged.
    expect(visibleSegment(vp, { x: 10, h: 0 }, { x: 20, h: 5 })).toBeNull();
    expect(visibleSegment(vp, { x: 50_010, h: 1 }, { x: 50_020, h: 3 })).toEqual([{ x: 50_010, h: 1 }, { x: 50_020, h: 3 }]);
  });
});
