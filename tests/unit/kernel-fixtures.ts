/**
 * Shared inputs and oracles for the kernel's tests: seeded random body states spread over the
 * whole hemisphere, and D/D* of a tile by the plain-TypeScript reference.
 */
import { expect } from 'vitest';
import { mirrorState } from '../../src/mocap/state';
import { distanceTileReference } from '../../src/similarity/reference';
import { tileShape, type TileRequest } from '../../src/similarity/tile';

/** The thesis's 15 joints: 7 axial, then lfemur ltibia lhumerus lradius, rfemur … */
export const TWIN15 = Int32Array.from([0, 1, 2, 3, 4, 5, 6, 11, 12, 13, 14, 7, 8, 9, 10]);
export const EQUAL15 = new Float64Array(15).fill(1 / 15);

/** Seeded random unit quaternions, hemisphere w ≥ 0, spread over the whole hemisphere. */
export function randomPsi(nFrames: number, J: number, seed: number): Float64Array {
  let s = seed >>> 0;
  const rnd = () => { s = (Math.imul(s, 1664525) + 1013904223) >>> 0; return s / 2 ** 32 - 0.5; };
  const psi = new Float64Array(nFrames * J * 4);
  for (let q = 0; q < nFrames * J; q++) {
    const v = [rnd(), rnd(), rnd(), rnd()];
    const n = Math.hypot(...v) || 1;
    const sign = v[0]! < 0 ? -1 : 1;
    for (let c = 0; c < 4; c++) psi[q * 4 + c] = (sign * v[c]!) / n;
  }
  return psi;
}

export interface RandomState { psi: Float64Array; twin: Int32Array; weights: Float64Array }

/** D and D* of every cell of the tile (its `upper` flag ignored), by the reference. */
export function referenceTile(st: RandomState, req: TileRequest): { D: Float64Array; Dstar: Float64Array } {
  const { rows, cols } = tileShape(req);
  const D = new Float64Array(rows * cols);
  const Dstar = new Float64Array(rows * cols);
  distanceTileReference(st.psi, mirrorState(st.psi, st.twin), st.weights, { ...req, upper: false }, D, Dstar);
  return { D, Dstar };
}

/** Largest |a − b|, after checking the lengths agree. */
export function largestDifference(a: ArrayLike<number>, b: ArrayLike<number>): number {
  expect(a.length).toBe(b.length);
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i]! - b[i]!));
  return m;
}
