/**
 * Plain-TypeScript reference of the distance D and mirror distance D* (MATH.md §4) over a
 * rectangle of frame pairs. The WebAssembly kernel must agree with it to 1e-6.
 *
 *   d(qa, qb) = 1 − |qa · qb|,   D_ab = Σ_i w_i d(q_ai, q_bi)   (weights sum to 1)
 *   D*_ab = D(Ψ_a, W Ψ_b)
 */

export interface TileRequest {
  /** Rows i0 ≤ i < i1, columns j0 ≤ j < j1 (0-based frames). */
  i0: number; i1: number; j0: number; j1: number;
}

/**
 * Fills outD (and outDstar when given) row-major, (i1−i0) × (j1−j0).
 * `psi` and `psiMirror` (= W Ψ) are N × J × 4; `weights` sum to 1.
 */
export function distanceTileReference(
  psi: ArrayLike<number>, psiMirror: ArrayLike<number> | null, weights: ArrayLike<number>,
  t: TileRequest, outD: Float32Array | Float64Array, outDstar: Float32Array | Float64Array | null,
): void {
  const J = weights.length;
  const S = J * 4;
  const w = t.j1 - t.j0;
  for (let i = t.i0; i < t.i1; i++) {
    const a = i * S;
    for (let j = t.j0; j < t.j1; j++) {
      const b = j * S;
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
      const idx = (i - t.i0) * w + (j - t.j0);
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
