/**
 * The cross-recording Z/Z* picture (docs/compare.md §3) as RGBA pixels, pure (the CLI writes
 * it as PNG): frames of A across (left to right), frames of B up (bottom to top). Red = Z,
 * green = blue = Z* as in the triangle (docs/conventions.md "The Z/Z* plot"): a red line
 * along the diagonal is the same movement in the same tempo, a cyan one the mirror-side
 * performance. A warping path is drawn in yellow, a colour the plot itself never uses.
 */
import type { TriangleImage } from './triangleRaster';

export type RectangleImage = TriangleImage;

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
): RectangleImage {
  const { width, height } = rectangleSize(rows, cols, size);
  const rgba = new Uint8ClampedArray(width * height * 4);
  for (let py = 0; py < height; py++) {
    for (let px = 0; px < width; px++) {
      const [a, b] = rectanglePixelToPair(px, py, width, height, rows, cols)!;
      const idx = b * cols + a;
      const z = Math.exp(-beta * D[idx]!);
      const zs = Math.exp(-beta * Dstar[idx]!);
      const o = (py * width + px) * 4;
      rgba[o] = z * 255;
      rgba[o + 1] = zs * 255;
      rgba[o + 2] = zs * 255;
      rgba[o + 3] = 255;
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
