/**
 * Dynamic time warping (docs/compare.md §2): the monotone path through a rows × cols distance
 * matrix from (0, 0) to (rows − 1, cols − 1), one step right, up or diagonally at a time, with
 * the least sum of D along it. It aligns two performances of one movement in different
 * tempos: where B's frame b meets A's frame a.
 */

export interface WarpPath {
  /** Column (A) index of each step of the path. */
  a: Int32Array;
  /** Row (B) index of each step. */
  b: Int32Array;
  /** Σ D over the path's cells. */
  cost: number;
  /** cost / path length: the typical distance between aligned frames. */
  meanCost: number;
}

const DIAGONAL = 0;
const FROM_BELOW = 1; // from (r − 1, c): B advanced, A held
const FROM_LEFT = 2; // from (r, c − 1): A advanced, B held

/**
 * The optimal warping path through D (row-major, rows = B's frames, cols = A's frames).
 * Memory: one byte per cell for the way back plus two rows of costs.
 */
export function dynamicTimeWarp(D: Float32Array | Float64Array, rows: number, cols: number): WarpPath {
  if (!(rows >= 1 && cols >= 1) || D.length < rows * cols) throw new RangeError(`dynamicTimeWarp: D holds ${D.length} values, needs ${rows} × ${cols} ≥ 1`);
  const from = new Uint8Array(rows * cols);
  let prev = new Float64Array(cols);
  let cur = new Float64Array(cols);
  for (let r = 0; r < rows; r++) {
    const row = r * cols;
    for (let c = 0; c < cols; c++) {
      const d = D[row + c]!;
      if (!Number.isFinite(d)) throw new RangeError(`dynamicTimeWarp: D[${r}, ${c}] is ${d}`);
      if (r === 0 && c === 0) { cur[0] = d; continue; }
      // Ties go to the diagonal, then to whichever keeps the path nearer the diagonal.
      let best = Infinity;
      let way = DIAGONAL;
      if (r > 0 && c > 0) best = prev[c - 1]!;
      if (r > 0 && prev[c]! < best) { best = prev[c]!; way = FROM_BELOW; }
      if (c > 0 && cur[c - 1]! < best) { best = cur[c - 1]!; way = FROM_LEFT; }
      cur[c] = best + d;
      from[row + c] = way;
    }
    [prev, cur] = [cur, prev];
  }
  const cost = prev[cols - 1]!;
  const a: number[] = [];
  const b: number[] = [];
  let r = rows - 1;
  let c = cols - 1;
  for (;;) {
    a.push(c);
    b.push(r);
    if (r === 0 && c === 0) break;
    const way = r === 0 ? FROM_LEFT : c === 0 ? FROM_BELOW : from[r * cols + c]!;
    if (way !== FROM_LEFT) r--;
    if (way !== FROM_BELOW) c--;
  }
  a.reverse();
  b.reverse();
  return { a: Int32Array.from(a), b: Int32Array.from(b), cost, meanCost: cost / a.length };
}
