/**
 * The live Z/Z* triangle of the camera's rolling window as pixels, pure. The window's W frames
 * run left to right along the identity axis at the bottom, placed as every triangle is
 * (docs/triangle-plot.md §1): a raster of 2W × W pixels, two per frame along the axis, so
 * every cell is at least one pixel. Coloured through the plot's colour table (§3; a
 * 'similarity' table, since the ring holds Z and Z*).
 */
import type { ColourLut } from '../similarity/colour';
import { pixelToPair, rasterPairs, type FramePair, type TriangleRaster } from '../similarity/triangleGeometry';

export interface WindowView {
  ringZ: Float32Array;
  ringZs: Float32Array;
  window: number;
  /** Last frame shown (−1: nothing yet). */
  end: number;
}

/** Colour of a cell not yet computed (the window before the first frames). */
const EMPTY = 0xff1a1a1a;

function windowRaster(window: number): TriangleRaster {
  return { width: 2 * window, height: window, n: window };
}

/** The cells under the pixels of the last window size drawn (they change only with it). */
let cells: { window: number; i: Int32Array; j: Int32Array } | null = null;

function windowCells(window: number): { i: Int32Array; j: Int32Array } {
  if (cells?.window !== window) cells = { window, ...rasterPairs(windowRaster(window)) };
  return cells;
}

/** The frames (i, j), i ≤ j, under raster pixel (px, py); null outside the triangle or before frame 0. */
export function windowCellAt(view: WindowView, px: number, py: number): FramePair | null {
  const p = pixelToPair(windowRaster(view.window), px, py);
  if (!p || view.end < 0) return null;
  const first = view.end - view.window + 1;
  if (first + p.i < 0) return null;
  return { i: first + p.i, j: first + p.j };
}

/**
 * Fills `out` (2W × W RGBA words, little-endian: R in the low byte) with the window's
 * triangle; pixels outside it are transparent.
 */
export function rasterWindow(view: WindowView, lut: ColourLut, out: Uint32Array): void {
  const W = view.window;
  const count = 2 * W * W;
  if (out.length < count) throw new RangeError(`raster: buffer holds ${out.length} pixels, needs ${count}`);
  const { i: cellI, j: cellJ } = windowCells(W);
  const first = view.end - W + 1;
  for (let p = 0; p < count; p++) {
    const iRel = cellI[p]!;
    if (iRel < 0) { out[p] = 0; continue; }
    const i = first + iRel;
    if (i < 0 || view.end < 0) { out[p] = EMPTY; continue; }
    const j = first + cellJ[p]!;
    const k = (j % W) * W + (i % W);
    out[p] = lut.word(view.ringZ[k]!, view.ringZs[k]!);
  }
}

/** Bins of the histogram the automatic contrast reads its median from (Z in [0, 1]). */
const MEDIAN_BINS = 1024;
/**
 * The automatic contrast never shows Z½ above this: a figure standing still has every Z near 1,
 * and a median Z½ there would turn the mask's sensor noise into full contrast
 * (docs/camera.md §4).
 */
export const AUTO_Z_HALF_MAX = 0.9;
/** Below this median the plot already spans the brightness range; the contrast stays off. */
export const AUTO_Z_HALF_MIN = 0.5;

/**
 * The live plot's automatic contrast (docs/camera.md §4): Z½ at the median Z of the window's
 * computed pairs i < j, so about half the cells are brighter than half brightness and half
 * darker; null (contrast off) before two frames, or when that median is below
 * AUTO_Z_HALF_MIN; at most AUTO_Z_HALF_MAX. One pass over the window, no sort.
 */
export function autoContrastZHalf(view: WindowView): number | null {
  const W = view.window;
  if (view.end < 1) return null;
  const first = Math.max(0, view.end - W + 1);
  const counts = new Uint32Array(MEDIAN_BINS);
  let total = 0;
  for (let j = first + 1; j <= view.end; j++) {
    const row = (j % W) * W;
    for (let i = first; i < j; i++) {
      const z = view.ringZ[row + (i % W)]!;
      if (!(z >= 0)) continue;
      counts[Math.min(MEDIAN_BINS - 1, Math.floor(z * MEDIAN_BINS))]! += 1;
      total++;
    }
  }
  if (total === 0) return null;
  let seen = 0;
  let bin = 0;
  for (; bin < MEDIAN_BINS; bin++) {
    seen += counts[bin]!;
    if (2 * seen >= total) break;
  }
  const median = (bin + 0.5) / MEDIAN_BINS;
  if (median < AUTO_Z_HALF_MIN) return null;
  return Math.min(AUTO_Z_HALF_MAX, median);
}

/** Z and Z* of frames i, j (either order) inside the window; null outside it. */
export function windowPairOf(view: WindowView, i: number, j: number): { z: number; zStar: number } | null {
  if (i > j) [i, j] = [j, i];
  const W = view.window;
  if (i < 0 || j > view.end || j - i >= W) return null;
  const k = (j % W) * W + (i % W);
  return { z: view.ringZ[k]!, zStar: view.ringZs[k]! };
}
