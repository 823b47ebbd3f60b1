/**
 * Z and Z* of body masks (docs/camera.md §3, thesis §4.2.2), plain TypeScript: the reference
 * the WebAssembly kernel (workers/wasm/masks.ts) must equal exactly.
 *
 *   Z_ij  = Σ ρ_i(x, y) ρ_j(x, y)  / sqrt(Σ ρ_i · Σ ρ_j)
 *   Z*_ij = Σ ρ_i(x, y) ρ_j(−x, y) / sqrt(Σ ρ_i · Σ ρ_j)
 *
 * on centred G × G grids (src/camera/grid.ts), where ρ_j(−x, y) is the flip x → G−1−x.
 * An empty mask has no body to compare: its Z and Z* are 0, also against itself.
 */

import { tileShape, type TileRequest } from '../similarity/tile';

/** The overlap ratio, written so the kernel can repeat the same float operations. */
export function overlapRatio(count: number, ni: number, nj: number): number {
  if (ni === 0 || nj === 0) return 0;
  return count / Math.sqrt(ni * nj);
}

/**
 * Fills outZ and outZs (row-major, tileShape(t)) from N unpacked grids (N × G × G bytes, 0/1)
 * laid end to end.
 */
export function maskOverlapTileReference(grids: Uint8Array, G: number, t: TileRequest, outZ: Float32Array, outZs: Float32Array): void {
  const cells = G * G;
  const n = Math.floor(grids.length / cells);
  const step = t.step ?? 1;
  const { rows, cols } = tileShape(t);
  if (t.i0 < 0 || t.j0 < 0 || t.i1 > n || t.j1 > n) throw new RangeError(`tile ${t.i0}..${t.i1} × ${t.j0}..${t.j1} outside ${n} frames`);
  const counts = new Float64Array(n);
  for (let f = 0; f < n; f++) {
    let s = 0;
    for (let k = f * cells, e = k + cells; k < e; k++) s += grids[k]!;
    counts[f] = s;
  }
  for (let r = 0; r < rows; r++) {
    const i = t.i0 + r * step;
    const a = i * cells;
    for (let cI = 0; cI < cols; cI++) {
      const j = t.j0 + cI * step;
      const b = j * cells;
      let z = 0;
      let zs = 0;
      for (let y = 0; y < G; y++) {
        const ra = a + y * G;
        const rb = b + y * G;
        const rm = rb + G - 1;
        for (let x = 0; x < G; x++) {
          const p = grids[ra + x]!;
          z += p & grids[rb + x]!;
          zs += p & grids[rm - x]!;
        }
      }
      const idx = r * cols + cI;
      outZ[idx] = overlapRatio(z, counts[i]!, counts[j]!);
      outZs[idx] = overlapRatio(zs, counts[i]!, counts[j]!);
    }
  }
}

/** Z and Z* of two single grids. */
export function maskOverlap(a: Uint8Array, b: Uint8Array, G: number): { z: number; zStar: number } {
  const both = new Uint8Array(2 * G * G);
  both.set(a.subarray(0, G * G), 0);
  both.set(b.subarray(0, G * G), G * G);
  const z = new Float32Array(1);
  const zs = new Float32Array(1);
  maskOverlapTileReference(both, G, { i0: 0, i1: 1, j0: 1, j1: 2 }, z, zs);
  return { z: z[0]!, zStar: zs[0]! };
}

/** 32-bit words per packed mask: rows padded to 32 bits, the total to whole 16-byte vectors. */
export function wordsPerMask(G: number): number {
  const perRow = Math.ceil(G / 32);
  return Math.ceil((perRow * G) / 4) * 4;
}

/**
 * Packs a 0/1 grid into bits: cell (x, y) is bit x&31 of word y·ceil(G/32) + x>>5. With
 * `mirror`, packs ρ(G−1−x, y) instead. Returns Σρ.
 */
export function packGrid(grid: Uint8Array, G: number, out: Uint32Array, mirror = false): number {
  const perRow = Math.ceil(G / 32);
  const wpm = wordsPerMask(G);
  if (out.length < wpm) throw new RangeError(`packed buffer holds ${out.length} words, needs ${wpm}`);
  out.fill(0, 0, wpm);
  let count = 0;
  for (let y = 0; y < G; y++) {
    const r = y * G;
    const wr = y * perRow;
    for (let x = 0; x < G; x++) {
      if (grid[r + (mirror ? G - 1 - x : x)]) {
        out[wr + (x >> 5)]! |= 1 << (x & 31);
        count++;
      }
    }
  }
  return count;
}

/** Inverse of packGrid (without mirror). */
export function unpackGrid(words: Uint32Array, G: number, out = new Uint8Array(G * G)): Uint8Array {
  const perRow = Math.ceil(G / 32);
  for (let y = 0; y < G; y++) {
    for (let x = 0; x < G; x++) out[y * G + x] = (words[y * perRow + (x >> 5)]! >>> (x & 31)) & 1;
  }
  return out;
}
