/**
 * Geometry of the rotated Z/Z* triangle (docs/triangle-plot.md §1), pure: the page's zoomable
 * plot, the command line's PNG and the camera's live window all place cells with it.
 *
 * Plot coordinates, in frames: x = (i + j)/2 runs along the identity axis (time), h = (j − i)/2
 * is the height above it (half the lag). Cell (i, j) is the square of side 1 (rotated 45°)
 * around that point; in frame coordinates u = x − h, v = x + h it is [i − ½, i + ½] ×
 * [j − ½, j + ½], so the cell under a point is the pair of nearest frames (u, v).
 */

/** A point of the plot: x along the identity axis, h above it, both in frames. */
export interface PlotPoint { x: number; h: number }

/** Two frames, i ≤ j: one cell of the triangle. */
export interface FramePair { i: number; j: number }

/**
 * The cell holding frame coordinates (u, v) = (x − h, x + h) of an n-frame triangle, or null
 * outside it. Halves round up, so a point on an edge belongs to the cell above or right of it.
 */
function nearestPair(u: number, v: number, n: number): FramePair | null {
  // + 0 turns a rounded −0 into 0
  const i = Math.round(u) + 0;
  const j = Math.round(v) + 0;
  if (i < 0 || j > n - 1 || i > j) return null;
  return { i, j };
}

/**
 * The three corners of the sub-triangle of frames a..b (inclusive): the outer edges of its
 * cells on the identity axis and its apex, cell (a, b). Frames 0..n − 1 give the whole plot.
 */
export function spanCorners(a: number, b: number): [PlotPoint, PlotPoint, PlotPoint] {
  return [{ x: a - 0.5, h: 0 }, { x: b + 0.5, h: 0 }, { x: (a + b) / 2, h: (b - a + 1) / 2 }];
}

// ───────────────────────────── the page's plot: a zoomable viewport ─────────────────────────────

/**
 * What the page's plot shows. One scale `k` (CSS pixels per frame) serves both axes so the
 * triangle stays right-angled whatever the zoom. Screen y grows downwards; the bottom edge of
 * the plot is at height `y0`, the left edge at time `x0`.
 */
export interface Viewport {
  /** Plot size in CSS pixels. */
  width: number;
  height: number;
  /** Time (frames) at the left edge. */
  x0: number;
  /** Height above the identity axis (frames) at the bottom edge; 0 keeps the axis in view. */
  y0: number;
  /** CSS pixels per frame, both axes. */
  k: number;
}

/** The largest cell size we zoom to: a single frame pair becomes a big diamond. */
export const MAX_PIXELS_PER_FRAME = 48;

export function toPlot(vp: Viewport, px: number, py: number): PlotPoint {
  return { x: vp.x0 + px / vp.k, h: vp.y0 + (vp.height - py) / vp.k };
}

export function toScreen(vp: Viewport, x: number, h: number): { px: number; py: number } {
  return { px: (x - vp.x0) * vp.k, py: vp.height - (h - vp.y0) * vp.k };
}

/** The frame pair (i ≤ j) whose cell holds the screen point, or null outside the triangle. */
export function cellAt(vp: Viewport, px: number, py: number, n: number): FramePair | null {
  const { x, h } = toPlot(vp, px, py);
  if (h < 0) return null;
  return nearestPair(x - h, x + h, n);
}

/** Screen position of the centre of cell (i, j). */
export function cellCentre(vp: Viewport, i: number, j: number): { px: number; py: number } {
  return toScreen(vp, (i + j) / 2, Math.abs(j - i) / 2);
}

/** The zoom range: from the whole triangle in view to MAX_PIXELS_PER_FRAME. */
export function zoomLimits(n: number, width: number, height: number): { kMin: number; kMax: number } {
  const span = Math.max(1, n);
  const kMin = Math.min(width / span, height / (span / 2));
  return { kMin, kMax: Math.max(kMin, MAX_PIXELS_PER_FRAME) };
}

/** The whole triangle, centred, identity axis on the bottom edge. */
export function fitViewport(n: number, width: number, height: number): Viewport {
  const { kMin } = zoomLimits(n, width, height);
  const span = Math.max(1, n);
  return { width, height, k: kMin, y0: 0, x0: -0.5 - (width / kMin - span) / 2 };
}

/** Keeps the zoom within limits and the view over the triangle. */
export function clampViewport(vp: Viewport, n: number): Viewport {
  const { kMin, kMax } = zoomLimits(n, vp.width, vp.height);
  const k = Math.min(kMax, Math.max(kMin, vp.k));
  const span = Math.max(1, n);
  const w = vp.width / k;
  const hgt = vp.height / k;
  let x0 = vp.x0;
  if (w >= span) x0 = -0.5 - (w - span) / 2;
  else x0 = Math.min(span - 0.5 - w, Math.max(-0.5, x0));
  const top = span / 2;
  const y0 = hgt >= top ? 0 : Math.min(top - hgt, Math.max(0, vp.y0));
  return { ...vp, k, x0, y0 };
}

/** Zooms by `factor` keeping the plot point under (px, py) where it is. */
export function zoomAt(vp: Viewport, factor: number, px: number, py: number, n: number): Viewport {
  const p = toPlot(vp, px, py);
  const { kMin, kMax } = zoomLimits(n, vp.width, vp.height);
  const k = Math.min(kMax, Math.max(kMin, vp.k * factor));
  return clampViewport({ ...vp, k, x0: p.x - px / k, y0: p.h - (vp.height - py) / k }, n);
}

/** Moves the content by (dx, dy) screen pixels (a drag). */
export function panBy(vp: Viewport, dx: number, dy: number, n: number): Viewport {
  return clampViewport({ ...vp, x0: vp.x0 - dx / vp.k, y0: vp.y0 + dy / vp.k }, n);
}

/** Resizes, keeping the left edge and the zoom relative to the whole triangle. */
export function resizeViewport(vp: Viewport, width: number, height: number, n: number): Viewport {
  const before = zoomLimits(n, vp.width, vp.height).kMin;
  const after = zoomLimits(n, width, height).kMin;
  return clampViewport({ ...vp, width, height, k: vp.k * (after / before) }, n);
}

export interface VisibleRange {
  /** Time range on screen (frames). */
  x0: number; x1: number;
  /** Height range on screen (frames, h0 ≥ 0). */
  h0: number; h1: number;
  /** Bounding box of the visible cells, half-open, clipped to [0, n). */
  i0: number; i1: number; j0: number; j1: number;
}

export function visibleRange(vp: Viewport, n: number): VisibleRange {
  const x0 = vp.x0;
  const x1 = vp.x0 + vp.width / vp.k;
  const h0 = Math.max(0, vp.y0);
  const h1 = vp.y0 + vp.height / vp.k;
  const clip = (v: number) => Math.min(n, Math.max(0, v));
  return {
    x0, x1, h0, h1,
    i0: clip(Math.floor(x0 - h1 - 0.5)), i1: clip(Math.ceil(x1 - h0 + 0.5) + 1),
    j0: clip(Math.floor(x0 + h0 - 0.5)), j1: clip(Math.ceil(x1 + h1 + 0.5) + 1),
  };
}

/** The frames [from, to) whose time lies on screen. */
export function visibleFrames(vp: Viewport, n: number): { from: number; to: number } {
  const v = visibleRange(vp, n);
  return { from: Math.max(0, Math.floor(v.x0)), to: Math.min(n, Math.ceil(v.x1)) };
}

/**
 * Canvas transform (a, b, c, d, e, f) that draws an image whose column u is frame j and row v
 * is frame i (both in frames) into device pixels of the rotated plot:
 * px = k·((u + v)/2 − x0), py = H − k·((u − v)/2 − y0), times the device pixel ratio.
 */
export function pairTransform(vp: Viewport, dpr: number): [number, number, number, number, number, number] {
  const s = (vp.k * dpr) / 2;
  return [s, -s, s, s, -vp.k * dpr * vp.x0, dpr * (vp.height + vp.k * vp.y0)];
}

/** Frames per device pixel along the time axis, as the power of two at or below it (≥ 1). */
export function stepForScale(k: number, dpr: number): number {
  const framesPerPixel = 1 / (k * dpr);
  if (!(framesPerPixel > 1)) return 1;
  return 2 ** Math.floor(Math.log2(framesPerPixel));
}

// ───────────────────────────── rasters of the whole triangle ─────────────────────────────

/**
 * A raster holding the whole triangle of n frames edge to edge: frame −½ at the left edge
 * and n − ½ at the right, the identity axis along the bottom edge, the apex (height n/2) at
 * the top. Width and height scale independently. The command line's PNG is one (`width` ×
 * round(width/2)), the camera's live window another (2W × W for a window of W frames).
 */
export interface TriangleRaster { width: number; height: number; n: number }

/** The command line's picture of n frames, `width` pixels wide: half as high. */
export function pictureRaster(n: number, width: number): TriangleRaster {
  return { width, height: Math.max(1, Math.round(width / 2)), n };
}

/**
 * The cell under the centre of pixel (px, py), py counted from the top; null outside the
 * triangle or the raster. Exact: the centre's frame coordinates are ratios of integers, so a
 * centre on a cell edge always goes to the same side (nearestPair's), whatever the sizes.
 */
export function pixelToPair(r: TriangleRaster, px: number, py: number): FramePair | null {
  const { width: w, height: H, n } = r;
  if (!(px >= 0 && px < w && py >= 0 && py < H)) return null;
  // x = ((px + ½)/w)·n − ½ and h = ((H − py − ½)/H)·(n/2), both times 4wH (integers).
  const x4 = 2 * H * (2 * px + 1) * n - 2 * w * H;
  const h4 = w * (2 * (H - py) - 1) * n;
  const scale = 4 * w * H;
  return nearestPair((x4 - h4) / scale, (x4 + h4) / scale, n);
}

/** The cell of every pixel, row-major: frames i and j, −1 in both outside the triangle. */
export function rasterPairs(r: TriangleRaster): { i: Int32Array; j: Int32Array } {
  const i = new Int32Array(r.width * r.height).fill(-1);
  const j = new Int32Array(r.width * r.height).fill(-1);
  for (let py = 0, o = 0; py < r.height; py++) {
    for (let px = 0; px < r.width; px++, o++) {
      const p = pixelToPair(r, px, py);
      if (p) { i[o] = p.i; j[o] = p.j; }
    }
  }
  return { i, j };
}

/**
 * The part of the plot segment a → b (plot coordinates) inside the viewport widened by `pad`
 * CSS pixels, or null when none is (Liang–Barsky). Marks drawn from it stay a few hundred
 * pixels long at any zoom: a line across a 100,000-frame clip zoomed to single frames would
 * otherwise run for millions of pixels (and, dashed, cost a renderer millions of dashes).
 */
export function visibleSegment(vp: Viewport, a: PlotPoint, b: PlotPoint, pad = 8): [PlotPoint, PlotPoint] | null {
  const m = pad / vp.k;
  const xMin = vp.x0 - m;
  const xMax = vp.x0 + vp.width / vp.k + m;
  const hMin = vp.y0 - m;
  const hMax = vp.y0 + vp.height / vp.k + m;
  const dx = b.x - a.x;
  const dh = b.h - a.h;
  let t0 = 0;
  let t1 = 1;
  for (const [p, q] of [[-dx, a.x - xMin], [dx, xMax - a.x], [-dh, a.h - hMin], [dh, hMax - a.h]] as const) {
    if (p === 0) { if (q < 0) return null; continue; }
    const r = q / p;
    if (p < 0) { if (r > t1) return null; if (r > t0) t0 = r; } else { if (r < t0) return null; if (r < t1) t1 = r; }
  }
  return [{ x: a.x + t0 * dx, h: a.h + t0 * dh }, { x: a.x + t1 * dx, h: a.h + t1 * dh }];
}
