/**
 * The command line's Z/Z* pictures as RGBA pixels, pure (it writes them as PNG), coloured
 * through the plot's colour table (colour.ts): red = Z, green = blue = Z* (docs/conventions.md §5).
 *
 * - The triangle of one recording, placed as on the page (triangleGeometry.ts).
 * - The rectangle of two (docs/compare.md §3): frames of A across (left to right), frames of
 *   B up (bottom to top). A red line along the diagonal is the same movement in the same
 *   tempo, a cyan one the mirror-side performance. A warping path is drawn in yellow, a
 *   colour the plot itself never uses.
 */
import { ColourLut, colourValues, type Channels } from './colour';
import { pictureRaster, rasterPairs } from './triangleGeometry';

export interface RgbaImage {
  width: number;
  height: number;
  /** Row-major RGBA, 8 bits per channel, top row first. */
  rgba: Uint8ClampedArray;
}

/**
 * The triangle from full matrices D, D* (n×n row-major, symmetric), `width` pixels wide and
 * half as high. `channels` picks Z, Z* or both; outside the triangle is transparent black.
 */
export function rasterTriangle(
  D: Float32Array, Dstar: Float32Array, n: number, beta: number, width: number, channels: Channels = 'both',
): RgbaImage {
  const raster = pictureRaster(n, width);
  const pairs = rasterPairs(raster);
  const count = raster.width * raster.height;
  const a = new Float32Array(count);
  const b = new Float32Array(count);
  for (let p = 0; p < count; p++) {
    const i = pairs.i[p]!;
    if (i < 0) continue;
    const idx = i * n + pairs.j[p]!;
    a[p] = D[idx]!;
    b[p] = Dstar[idx]!;
  }
  const rgba = new Uint8ClampedArray(count * 4);
  const words = new Uint32Array(rgba.buffer);
  colourValues(a, b, count, new ColourLut('distance', beta), channels, words);
  for (let p = 0; p < count; p++) if (pairs.i[p]! < 0) words[p] = 0;
  return { width: raster.width, height: raster.height, rgba };
}

/** Pixel size for a rows × cols rectangle whose longer side gets `size` pixels. */
export function rectangleSize(rows: number, cols: number, size: number): { width: number; height: number } {
  if (cols >= rows) return { width: size, height: Math.max(1, Math.round((size * rows) / Math.max(1, cols))) };
  return { width: Math.max(1, Math.round((size * cols) / rows)), height: size };
}

/** Cell (a = column, b = row) under pixel centre (px, py), py counted from the top. */
export function rectanglePixelToPair(px: number, py: number, width: number, height: number, rows: number, cols: number): [number, number] | null {
  if (px < 0 || py < 0 || px >= width || py >= height) return null;
  const a = Math.min(cols - 1, Math.floor(((px + 0.5) / width) * cols));
  const b = Math.min(rows - 1, Math.floor(((height - py - 0.5) / height) * rows));
  return [a, b];
}

/**
 * Renders D, D* (rows × cols row-major, row = B's frame, column = A's frame) with the longer
 * side `size` pixels; `path` (column and row index per step) is drawn on top.
 */
export function rasterRectangle(
  D: Float32Array, Dstar: Float32Array, rows: number, cols: number, beta: number, size: number,
  path?: { a: ArrayLike<number>; b: ArrayLike<number> },
): RgbaImage {
  const { width, height } = rectangleSize(rows, cols, size);
  const rgba = new Uint8ClampedArray(width * height * 4);
  const words = new Uint32Array(rgba.buffer);
  const lut = new ColourLut('distance', beta);
  for (let py = 0; py < height; py++) {
    for (let px = 0; px < width; px++) {
      const [a, b] = rectanglePixelToPair(px, py, width, height, rows, cols)!;
      const idx = b * cols + a;
      words[py * width + px] = lut.word(D[idx]!, Dstar[idx]!);
    }
  }
  if (path) {
    // Cell centres joined by straight segments, so the path is unbroken at any scale.
    const at = (k: number): [number, number] => [
      Math.min(width - 1, Math.floor(((path.a[k]! + 0.5) / cols) * width)),
      height - 1 - Math.min(height - 1, Math.floor(((path.b[k]! + 0.5) / rows) * height)),
    ];
    const plot = (x: number, y: number) => {
      const o = (y * width + x) * 4;
      rgba[o] = 255;
      rgba[o + 1] = 255;
      rgba[o + 2] = 0;
    };
    let [x0, y0] = at(0);
    plot(x0, y0);
    for (let k = 1; k < path.a.length; k++) {
      const [x1, y1] = at(k);
      const n = Math.max(Math.abs(x1 - x0), Math.abs(y1 - y0));
      for (let t = 1; t <= n; t++) plot(Math.round(x0 + ((x1 - x0) * t) / n), Math.round(y0 + ((y1 - y0) * t) / n));
      [x0, y0] = [x1, y1];
    }
  }
  return { width, height, rgba };
}
