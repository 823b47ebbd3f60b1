/**
 * A rectangle of frame pairs, optionally subsampled: rows i = i0, i0+step, … < i1 and
 * columns j = j0, j0+step, … < j1. Views ask for exactly what they show: the whole clip at
 * screen resolution (step > 1), or the visible window at full resolution (step = 1).
 */
export interface TileRequest {
  i0: number; i1: number; j0: number; j1: number;
  /** Sampling stride on both axes, default 1. */
  step?: number;
  /**
   * Only the pairs with column frame j ≥ row frame i (D and D* are symmetric, so the other
   * half is a mirror image). Cells left of a row's first wanted column are unspecified.
   */
  upper?: boolean;
}

/** Rows and columns of a tile's output (row-major, rows × cols). */
export function tileShape(t: TileRequest): { rows: number; cols: number } {
  const s = t.step ?? 1;
  return { rows: Math.max(0, Math.ceil((t.i1 - t.i0) / s)), cols: Math.max(0, Math.ceil((t.j1 - t.j0) / s)) };
}

/**
 * First column index c of tile row r with j ≥ i (j0 + c·step ≥ i0 + r·step); may be negative
 * or past the last column.
 */
export function firstUpperColumn(t: TileRequest, r: number): number {
  return r + Math.ceil((t.i0 - t.j0) / (t.step ?? 1));
}

/** Cells of tile row r that the request wants. */
export function wantedCells(t: TileRequest, r: number, cols = tileShape(t).cols): number {
  if (!t.upper) return cols;
  return Math.max(0, cols - Math.max(0, firstUpperColumn(t, r)));
}

/**
 * Splits rows [r0, r1) into `parts` contiguous ranges of about equal work (wanted cells), so
 * the workers of a pool finish together on triangles too. Returns parts + 1 boundaries.
 */
export function splitRows(t: TileRequest, r0: number, r1: number, parts: number): number[] {
  const cols = tileShape(t).cols;
  let total = 0;
  for (let r = r0; r < r1; r++) total += wantedCells(t, r, cols);
  const bounds = [r0];
  let acc = 0;
  let r = r0;
  for (let k = 1; k < parts; k++) {
    const goal = (total * k) / parts;
    while (r < r1 && acc + wantedCells(t, r, cols) / 2 < goal) acc += wantedCells(t, r++, cols);
    bounds.push(Math.max(bounds[bounds.length - 1]!, r));
  }
  bounds.push(r1);
  return bounds;
}
