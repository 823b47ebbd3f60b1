/**
 * Which tiles of D/D* the plot needs (docs/triangle-plot.md §2), pure.
 *
 * Tiles live on a pyramid of power-of-two steps s: tile (a, b) at step s samples rows
 * i = a·T·s + r·s and columns j = b·T·s + c·s (r, c < T). A texel stands for the block
 * [i, i + s) × [j, j + s), so a coarser level covers whatever a finer one lacks while it is
 * being computed. Memory and time follow the screen, not N².
 */
import type { TileRequest } from './tile';
import { stepForScale, visibleRange, zoomLimits, type Viewport, type VisibleRange } from './triangleGeometry';

/** Samples per tile side. */
export const TILE = 128;

export interface TileKey {
  step: number;
  a: number;
  b: number;
  /** `${step}:${a}:${b}`, for caches. */
  id: string;
}

export function tileKey(step: number, a: number, b: number): TileKey {
  return { step, a, b, id: `${step}:${a}:${b}` };
}

/** The frame pairs a tile asks the source for. */
export function tileRequest(t: TileKey, n: number, size = TILE): TileRequest {
  const span = size * t.step;
  return {
    i0: t.a * span, i1: Math.min(n, (t.a + 1) * span),
    j0: t.b * span, j1: Math.min(n, (t.b + 1) * span),
    step: t.step,
  };
}

/**
 * The step at which the whole triangle is drawn at screen resolution (fewer frames per texel
 * than per device pixel): the overview that is computed first and always kept.
 */
export function screenOverviewStep(n: number, width: number, height: number, dpr: number): number {
  return stepForScale(zoomLimits(n, width, height).kMin, dpr);
}

/** The step the current zoom wants: screen resolution, never coarser than the overview. */
export function targetStep(vp: Viewport, dpr: number, overview: number): number {
  return Math.min(overview, stepForScale(vp.k, dpr));
}

/**
 * Whether the tile's cells meet the visible region. Both are rectangles (the tile in (i, j),
 * the screen in (x, h)), so testing the four edge directions is exact (separating axes).
 */
function meets(t: TileKey, n: number, v: VisibleRange, size: number): boolean {
  const r = tileRequest(t, n, size);
  const s = t.step;
  // Cell extents: a texel at i covers [i − ½, i + s − ½).
  const ia = r.i0 - 0.5;
  const ib = r.i0 + Math.ceil((r.i1 - r.i0) / s) * s - 0.5;
  const ja = r.j0 - 0.5;
  const jb = r.j0 + Math.ceil((r.j1 - r.j0) / s) * s - 0.5;
  const overlap = (a0: number, a1: number, b0: number, b1: number) => Math.max(a0, b0) < Math.min(a1, b1);
  return overlap(ia, ib, v.x0 - v.h1, v.x1 - v.h0)
    && overlap(ja, jb, v.x0 + v.h0, v.x1 + v.h1)
    && overlap(ia + ja, ib + jb, 2 * v.x0, 2 * v.x1)
    && overlap(ja - ib, jb - ia, 2 * v.h0, 2 * v.h1);
}

/**
 * Tiles at `step` that show on screen, nearest to the middle of the view first (so refinement
 * grows out from where the eye is). Tiles wholly below the diagonal (i > j) are never needed:
 * the matrix is symmetric.
 */
export function visibleTiles(vp: Viewport, n: number, step: number, size = TILE): TileKey[] {
  const v = visibleRange(vp, n);
  const span = size * step;
  const out: Array<{ t: TileKey; d: number }> = [];
  const a0 = Math.floor(v.i0 / span);
  const a1 = Math.ceil(v.i1 / span);
  const b0 = Math.floor(v.j0 / span);
  const b1 = Math.ceil(v.j1 / span);
  const cx = (v.x0 + v.x1) / 2;
  const ch = (v.h0 + Math.min(v.h1, n / 2)) / 2;
  for (let a = a0; a < a1; a++) {
    for (let b = Math.max(a, b0); b < b1; b++) {
      const t = tileKey(step, a, b);
      if (!meets(t, n, v, size)) continue;
      const r = tileRequest(t, n, size);
      const ti = (r.i0 + r.i1) / 2;
      const tj = (r.j0 + r.j1) / 2;
      const dx = (ti + tj) / 2 - cx;
      const dh = Math.max(0, (tj - ti) / 2) - ch;
      out.push({ t, d: dx * dx + dh * dh });
    }
  }
  out.sort((p, q) => p.d - q.d);
  return out.map((p) => p.t);
}

/** Every tile of the upper triangle at `step` (the overview), from the identity axis outwards. */
export function allTiles(n: number, step: number, size = TILE): TileKey[] {
  const span = size * step;
  const m = Math.ceil(n / span);
  const out: TileKey[] = [];
  for (let lag = 0; lag < m; lag++) for (let a = 0; a + lag < m; a++) out.push(tileKey(step, a, a + lag));
  return out;
}
