/**
 * D and D* are symmetric (D_ab = D_ba; D*_ab = D*_ba because W is an isometric involution,
 * docs/conventions.md §4.1), so only the upper triangle is computed
 * and the lower one is copied from it.
 */

/** Tile edge of the blocked transpose: two 32 × 32 float tiles stay in L1. */
const BLOCK = 32;

/**
 * Fills the strict lower triangle of rows [r0, r1) of a square n × n row-major matrix
 * (row stride `stride`, default n) from its upper triangle: M[r][c] = M[c][r] for c < r.
 * Plain TypeScript, for arrays outside the kernel's memory (SimilarityKernel.mirrorRows does
 * the same inside it, about 4× faster).
 */
export function fillLowerFromUpper(M: Float32Array, n: number, r0 = 0, r1 = n, stride = n): void {
  if (r1 > n || r0 < 0) throw new RangeError(`fillLowerFromUpper: rows [${r0}, ${r1}) outside 0..${n}`);
  for (let R = r0; R < r1; R += BLOCK) {
    const rEnd = Math.min(r1, R + BLOCK);
    for (let C = 0; C < rEnd; C += BLOCK) {
      const cEnd = Math.min(rEnd, C + BLOCK);
      for (let r = R; r < rEnd; r++) {
        const row = r * stride;
        const cMax = Math.min(cEnd, r);
        for (let c = C; c < cMax; c++) M[row + c] = M[c * stride + r]!;
      }
    }
  }
}
