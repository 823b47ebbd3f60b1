/**
 * Plain-TypeScript reference of the distance D and mirror distance D* (docs/conventions.md §4.1) over a
 * rectangle of frame pairs. The WebAssembly kernel must agree with it to 1e-6.
 *
 *   d(qa, qb) = 1 − |qa · qb|,   D_ab = Σ_i w_i d(q_ai, q_bi)   (weights sum to 1)
 *   D*_ab = D(Ψ_a, W Ψ_b)
 */

import { tileShape, type TileRequest } from './tile';
export type { TileRequest } from './tile';

/**
 * Fills outD (and outDstar when given) row-major, tileShape(t).rows × cols.
 * `psi` and `psiMirror` (= W Ψ) are N × J × 4; `weights` sum to 1.
 */
export function distanceTileReference(
  psi: ArrayLike<number>, psiMirror: ArrayLike<number> | null, weights: ArrayLike<number>,
  t: TileRequest, outD: Float32Array | Float64Array, outDstar: Float32Array | Float64Array | null,
): void {
  const J = weights.length;
  const S = J * 4;
  const step = t.step ?? 1;
  const { rows, cols } = tileShape(t);
  for (let r = 0; r < rows; r++) {
    const a = (t.i0 + r * step) * S;
    for (let c = 0; c < cols; c++) {
      const b = (t.j0 + c * step) * S;
      let d = 0;
      let ds = 0;
      for (let k = 0; k < J; k++) {
        const o = k * 4;
        const dot = psi[a + o]! * psi[b + o]! + psi[a + o + 1]! * psi[b + o + 1]! + psi[a + o + 2]! * psi[b + o + 2]! + psi[a + o + 3]! * psi[b + o + 3]!;
        d += weights[k]! * (1 - Math.abs(dot));
        if (psiMirror) {
          const m = psiMirror;
          const dm = psi[a + o]! * m[b + o]! + psi[a + o + 1]! * m[b + o + 1]! + psi[a + o + 2]! * m[b + o + 2]! + psi[a + o + 3]! * m[b + o + 3]!;
          ds += weights[k]! * (1 - Math.abs(dm));
        }
      }
      const idx = r * cols + c;
      outD[idx] = d;
      if (outDstar) outDstar[idx] = ds;
    }
  }
}

/** D between two single states. */
export function stateDistance(a: ArrayLike<number>, b: ArrayLike<number>, weights: ArrayLike<number>): number {
  let d = 0;
  for (let k = 0; k < weights.length; k++) {
    const o = k * 4;
    d += weights[k]! * (1 - Math.abs(a[o]! * b[o]! + a[o + 1]! * b[o + 1]! + a[o + 2]! * b[o + 2]! + a[o + 3]! * b[o + 3]!));
  }
  return d;
}
