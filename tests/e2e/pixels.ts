/**
 * Reading the triangle's pixels back: per height above the identity axis (that is, per lag
 * j − i), the mean red (Z) and cyan (Z*) of the cells drawn there.
 */
import type { PlotPixels } from './browser';

export interface LagProfile {
  /** Lag in frames of each row, bottom row first. */
  lag: number[];
  red: number[];
  cyan: number[];
  /** Cells counted per row. */
  count: number[];
  /** Share of a row's cells where cyan beats red. */
  cyanShare: number[];
}

/** Plot cells have green = blue (Z* drives both); the background and frame do not. */
export function isCell(d: Uint8Array, o: number): boolean {
  return d[o + 1] === d[o + 2] && d[o + 3] === 255 && !(d[o] === 42 && d[o + 1] === 45);
}

/** Rows of a fit view (k = width / n pixels per frame), lag = 2·height / k. */
export function lagProfile(px: PlotPixels, n: number): LagProfile {
  const k = px.width / n;
  const out: LagProfile = { lag: [], red: [], cyan: [], count: [], cyanShare: [] };
  for (let y = px.height - 1; y >= 0; y--) {
    let r = 0;
    let g = 0;
    let c = 0;
    let cy = 0;
    for (let x = 0; x < px.width; x++) {
      const o = (y * px.width + x) * 4;
      if (!isCell(px.data, o)) continue;
      r += px.data[o]!;
      g += px.data[o + 1]!;
      if (px.data[o + 1]! > px.data[o]!) cy++;
      c++;
    }
    out.lag.push((2 * (px.height - y - 0.5)) / k);
    out.red.push(c ? r / c : 0);
    out.cyan.push(c ? g / c : 0);
    out.count.push(c);
    out.cyanShare.push(c ? cy / c : 0);
  }
  return out;
}

/** Index of the largest value of `v` among rows whose lag lies in [lo, hi] (with enough cells). */
export function argmaxIn(p: LagProfile, v: number[], lo: number, hi: number, minCells = 20): number {
  let best = -1;
  for (let k = 0; k < p.lag.length; k++) {
    if (p.lag[k]! < lo || p.lag[k]! > hi || p.count[k]! < minCells) continue;
    if (best < 0 || v[k]! > v[best]!) best = k;
  }
  return best;
}

/** Mean of `v` over the bottom `rows` rows (the identity axis). */
export function axisMean(p: LagProfile, v: number[], rows = 2): number {
  let s = 0;
  let c = 0;
  for (let k = 0; k < rows && k < v.length; k++) { if (p.count[k]! > 0) { s += v[k]!; c++; } }
  return c ? s / c : 0;
}

/** Fraction of pixels that differ by more than `tol` in any channel. */
export function changedShare(a: PlotPixels, b: PlotPixels, tol = 24): number {
  if (a.width !== b.width || a.height !== b.height) return 1;
  let changed = 0;
  const n = a.width * a.height;
  for (let k = 0; k < n; k++) {
    const o = k * 4;
    if (Math.abs(a.data[o]! - b.data[o]!) > tol || Math.abs(a.data[o + 1]! - b.data[o + 1]!) > tol) changed++;
  }
  return changed / n;
}
