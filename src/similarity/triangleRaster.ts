/**
 * The rotated triangular Z/Z* picture (docs/conventions.md §5) as RGBA pixels, pure (the CLI writes it as
 * PNG). Cell (i, j) sits at x = (i + j)/2, height |j − i|/2: identity axis at the bottom, apex
 * up, time left to right. Red = Z = exp(−βD), green = blue = Z* = exp(−βD*).
 */

export interface TriangleImage {
  width: number;
  height: number;
  rgba: Uint8ClampedArray;
}

/** Frame pair under pixel centre (px, py), py counted from the top; null outside the triangle. */
export function pixelToPair(px: number, py: number, width: number, height: number, n: number): [number, number] | null {
  const x = ((px + 0.5) / width) * n - 0.5; // in frames
  const h = ((height - py - 0.5) / height) * (n / 2); // in frames above the axis
  const i = Math.round(x - h);
  const j = Math.round(x + h);
  if (i < 0 || j > n - 1 || i > j) return null;
  return [i, j];
}

/**
 * Renders from full matrices D, D* (n×n row-major, symmetric). `channels` picks Z, Z* or both.
 * Background outside the triangle is transparent black.
 */
export function rasterTriangle(
  D: Float32Array, Dstar: Float32Array, n: number, beta: number, width: number,
  channels: 'both' | 'Z' | 'Zstar' = 'both',
): TriangleImage {
  const height = Math.max(1, Math.round(width / 2));
  const rgba = new Uint8ClampedArray(width * height * 4);
  for (let py = 0; py < height; py++) {
    for (let px = 0; px < width; px++) {
      const p = pixelToPair(px, py, width, height, n);
      if (!p) continue;
      const idx = p[0] * n + p[1];
      const z = channels === 'Zstar' ? 0 : Math.exp(-beta * D[idx]!);
      const zs = channels === 'Z' ? 0 : Math.exp(-beta * Dstar[idx]!);
      const o = (py * width + px) * 4;
      rgba[o] = z * 255;
      rgba[o + 1] = zs * 255;
      rgba[o + 2] = zs * 255;
      rgba[o + 3] = 255;
    }
  }
  return { width, height, rgba };
}
