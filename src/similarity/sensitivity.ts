import type { TileRequest } from './tile';
import { DEG } from '../lib/constants';

/**
 * Sensitivity β as a joint angle a person understands (docs/conventions.md §4.2):
 * θ½ is the typical joint-angle difference at which Z = ½. A joint rotated by θ from another has
 * d = 1 − cos(θ/2), so β = ln 2 / (1 − cos(θ½ / 2)).
 */

/** Per-joint distance d for a rotation difference of `deg` degrees. */
export function distanceOfAngle(deg: number): number {
  return 1 - Math.cos((deg * DEG) / 2);
}

/** The angle (degrees) whose per-joint distance is d. */
export function angleOfDistance(d: number): number {
  return (2 * Math.acos(Math.min(1, Math.max(-1, 1 - d)))) / DEG;
}

export function betaFromThetaHalf(thetaHalfDeg: number): number {
  return Math.LN2 / distanceOfAngle(thetaHalfDeg);
}

export const THETA_HALF_MIN = 5;
export const THETA_HALF_MAX = 45;

/**
 * Auto θ½: the angle of the median D over i < j, clamped to [5°, 45°] (without the clamp a
 * still clip turns sensor noise into a full-contrast picture).
 */
export function autoThetaHalf(medianD: number): number {
  if (!Number.isFinite(medianD) || medianD <= 0) return THETA_HALF_MIN;
  return Math.min(THETA_HALF_MAX, Math.max(THETA_HALF_MIN, angleOfDistance(medianD)));
}

/** Frames of the grid automatic θ½ reads at most: every k-th frame of a longer clip. */
export const AUTO_THETA_FRAMES = 512;
/** Pairs of that grid the median is read from at most: a deterministic sample beyond. */
export const AUTO_THETA_PAIRS = 32_768;

/**
 * The tile of D that automatic θ½ is read from: every k-th frame of an n-frame clip against
 * every k-th frame, k the smallest stride giving at most AUTO_THETA_FRAMES of them. The page
 * and the command line both ask their kernel for exactly this tile, so they agree.
 */
export function autoThetaRequest(nFrames: number): TileRequest {
  const step = Math.max(1, Math.ceil(nFrames / AUTO_THETA_FRAMES));
  return { i0: 0, i1: nFrames, j0: 0, j1: nFrames, step };
}

export interface AutoSensitivity {
  /** The median of D over the grid's pairs i < j (sampled beyond AUTO_THETA_PAIRS). */
  medianD: number;
  /** Its angle, clamped to [THETA_HALF_MIN, THETA_HALF_MAX] degrees. */
  thetaHalf: number;
}

/** Automatic θ½ from D on the autoThetaRequest grid (rows × rows, row-major). */
export function autoSensitivity(D: Float32Array | Float64Array, rows: number): AutoSensitivity {
  const medianD = medianUpper(D, rows, AUTO_THETA_PAIRS);
  return { medianD, thetaHalf: autoThetaHalf(medianD) };
}

/** Default θ_s separating symmetric poses (jumping jacks ≈ 0.004) from walking (≈ 0.013). */
export const THETA_SYMMETRIC_DEFAULT = 12;

/** A pose is symmetric when D*_ii ≤ 1 − cos(θ_s / 2). */
export function symmetricThreshold(thetaSDeg = THETA_SYMMETRIC_DEFAULT): number {
  return distanceOfAngle(thetaSDeg);
}

/**
 * Median of the strict upper triangle of an N×N row-major matrix. For large N a
 * deterministic sample of pairs is used (the median is a robust statistic).
 */
export function medianUpper(D: Float32Array | Float64Array, n: number, maxSamples = 400_000): number {
  const pairs = (n * (n - 1)) / 2;
  if (pairs <= 0) return 0;
  const values: number[] = [];
  if (pairs <= maxSamples) {
    for (let i = 0; i < n; i++) for (let j = i + 1; j < n; j++) values.push(D[i * n + j]!);
  } else {
    // Low-discrepancy sample over (i, j) pairs.
    let u = 0.5;
    let v = 0.5;
    for (let s = 0; s < maxSamples; s++) {
      u = (u + 0.6180339887498949) % 1;
      v = (v + 0.7548776662466927) % 1;
      let i = Math.floor(u * n);
      let j = Math.floor(v * n);
      if (i === j) continue;
      if (i > j) [i, j] = [j, i];
      values.push(D[i * n + j]!);
    }
  }
  return median(values);
}

export function median(values: number[]): number {
  if (values.length === 0) return 0;
  const a = Float64Array.from(values).sort();
  const m = a.length >> 1;
  return a.length % 2 ? a[m]! : (a[m - 1]! + a[m]!) / 2;
}
