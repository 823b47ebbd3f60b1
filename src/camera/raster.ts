/**
 * The live Z/Z* triangle of the rolling window as pixels (MATH.md §5), pure. The window's W
 * frames run left to right along the identity axis at the bottom; cell (i, j), i ≤ j, is the
 * diamond centred at x = (i + j + 1)/2 frames, height (j − i)/2 frames. The raster is 2W × W
 * pixels: two per frame along the axis, so every cell is at least one pixel.
 * Red = Z, green = blue = Z*: white = both, red = repetition only, cyan = mirrored only.
 */

const LUT_SIZE = 1024;

/**
 * Z → byte at draw time. `zHalf` null shows Z as it is (the thesis's figures). A number maps
 * Z to exp(−β(1 − Z)) with β = ln 2 / (1 − zHalf): the overlap shown at half brightness, a
 * contrast control that never changes the stored Z.
 */
export function displayLut(zHalf: number | null): Uint8Array {
  const t = new Uint8Array(LUT_SIZE + 1);
  const beta = zHalf === null ? 0 : Math.LN2 / Math.max(1e-6, 1 - Math.min(0.999, Math.max(0, zHalf)));
  for (let b = 0; b <= LUT_SIZE; b++) {
    const z = b / LUT_SIZE;
    t[b] = Math.round(255 * (zHalf === null ? z : Math.exp(-beta * (1 - z))));
  }
  return t;
}

function lut(table: Uint8Array, v: number): number {
  const b = Math.round(v * LUT_SIZE);
  return table[b < 0 ? 0 : b > LUT_SIZE ? LUT_SIZE : b]!;
}

export interface WindowView {
  ringZ: Float32Array;
  ringZs: Float32Array;
  window: number;
  /** Last frame shown (−1: nothing yet). */
  end: number;
}

/** Colour of a cell not yet computed (the window before the first frames). */
const EMPTY = 0xff1a1a1a;

/** The frames (i, j), i ≤ j, under raster pixel (px, py); null outside the triangle or before frame 0. */
export function pixelToPair(view: WindowView, px: number, py: number): { i: number; j: number } | null {
  const W = view.window;
  const d = W - 1 - py;
  if (px < 0 || px >= 2 * W || d < 0) return null;
  const iRel = Math.floor((px - d) / 2);
  const jRel = Math.floor((px + d + 1) / 2);
  if (iRel < 0 || jRel >= W) return null;
  const first = view.end - W + 1;
  const i = first + iRel, j = first + jRel;
  if (i < 0 || view.end < 0) return null;
  return { i, j };
}

/** The raster x (pixel column) of frame f on the identity axis, for cursors. */
export function frameToPixel(view: WindowView, f: number): number {
  return 2 * (f - (view.end - view.window + 1));
}

/**
 * Fills `out` (2W × W RGBA words, little-endian: R in the low byte) with the window's
 * triangle; pixels outside it are transparent.
 */
export function rasterWindow(view: WindowView, table: Uint8Array, out: Uint32Array): void {
  const W = view.window;
  const w = 2 * W;
  if (out.length < w * W) throw new RangeError(`raster: buffer holds ${out.length} pixels, needs ${w * W}`);
  const first = view.end - W + 1;
  for (let py = 0; py < W; py++) {
    const d = W - 1 - py;
    const row = py * w;
    for (let px = 0; px < w; px++) {
      const iRel = (px - d) >> 1;
      const jRel = (px + d + 1) >> 1;
      if (iRel < 0 || jRel >= W) { out[row + px] = 0; continue; }
      const i = first + iRel;
      if (i < 0 || view.end < 0) { out[row + px] = EMPTY; continue; }
      const j = first + jRel;
      const k = (j % W) * W + (i % W);
      const r = lut(table, view.ringZ[k]!);
      const g = lut(table, view.ringZs[k]!);
      out[row + px] = (0xff000000 | (g << 16) | (g << 8) | r) >>> 0;
    }
  }
}
