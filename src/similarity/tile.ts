/**
 * A rectangle of frame pairs, optionally subsampled: rows i = i0, i0+step, … < i1 and
 * columns j = j0, j0+step, … < j1. Views ask for exactly what they show: the whole clip at
 * screen resolution (step > 1), or the visible window at full resolution (step = 1).
 */
export interface TileRequest {
  i0: number; i1: number; j0: number; j1: number;
  /** Sampling stride on both axes, default 1. */
  step?: number;
}

/** Rows and columns of a tile's output (row-major, rows × cols). */
export function tileShape(t: TileRequest): { rows: number; cols: number } {
  const s = t.step ?? 1;
  return { rows: Math.max(0, Math.ceil((t.i1 - t.i0) / s)), cols: Math.max(0, Math.ceil((t.j1 - t.j0) / s)) };
}
