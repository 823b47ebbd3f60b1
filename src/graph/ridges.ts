/**
 * Lines in the Z/Z* plot away from the identity axis (docs/motion-graphs.md §3): a path repeated shows
 * as a valley of D parallel to the axis, a path retraced backwards as one perpendicular to it,
 * and in D* the same for the mirrored path. Read row by row: the local minima of D(i, ·) (and
 * D*(i, ·)) below τ beyond the identity lobe, linked from row to row with slope ≈ +1
 * (parallel, allowing tempo drift) or ≈ −1 (perpendicular).
 */
import type { Ridge } from './types';
import type { Matrices } from './signals';

interface Line {
  i0: number; j0: number; i1: number; j1: number;
  sum: number; count: number;
  /** Sum of each cell's depth relative to the highest value between it and the diagonal. */
  ratio: number;
  /** Cells where the other matrix is also ≤ τ (white rather than red or cyan). */
  both: number;
  slope: 1 | -1;
}

/**
 * Finds ridges in M (D when mirrored = false, D* otherwise), in the upper triangle j > i.
 * A cell is on a ridge when it is a local minimum of its row, M ≤ tau, M ≤ valley × the
 * highest M between the diagonal and it, and the path has moved at least leaveMin (in D)
 * since row i: a return, not the identity lobe. `other` is the companion matrix used to tell
 * white lines (both ≤ tau) from red or cyan ones.
 */
function linesOf(
  M: Float32Array, other: Float32Array, D: Float32Array, n: number, tau: number, valley: number,
  leaveMin: number, minRows: number, gap: number,
): Line[] {
  const lines: Line[] = [];
  // Line ids of the minima found in the last few rows, by column (−1 = none).
  const hist: Int32Array[] = [];
  for (let g = 0; g <= gap + 1; g++) hist.push(new Int32Array(n).fill(-1));
  const histPerp: Int32Array[] = [];
  for (let g = 0; g <= gap + 1; g++) histPerp.push(new Int32Array(n).fill(-1));
  const touched: number[][] = [];
  for (let g = 0; g <= gap + 1; g++) touched.push([]);
  const finished: Line[] = [];
  const lastRowOf: number[] = [];
  const minima: number[] = [];
  const ratios: number[] = [];
  for (let i = 0; i < n; i++) {
    const row = i * n;
    minima.length = 0;
    ratios.length = 0;
    // Running maxima along the row: a valley counts only once the row has risen well above
    // it since the diagonal (the path left Ψ_i, or its mirror, and came back).
    let runM = M[row + i]!;
    let runD = D[row + i]!;
    let prev = Infinity;
    for (let j = i + 1; j < n; j++) {
      const v = M[row + j]!;
      const left = prev;
      prev = v;
      if (v <= tau && runD >= leaveMin && v <= valley * runM) {
        const right = j + 1 < n ? M[row + j + 1]! : Infinity;
        if (v <= left && v < right) { minima.push(j); ratios.push(runM > 0 ? v / runM : 0); }
      }
      if (v > runM) runM = v;
      const d = D[row + j]!;
      if (d > runD) runD = d;
    }
    // Rotate the history: slot 0 becomes the current row.
    const oldP = hist.pop()!; const oldQ = histPerp.pop()!; const oldT = touched.pop()!;
    for (const j of oldT) { oldP[j] = -1; oldQ[j] = -1; }
    oldT.length = 0;
    hist.unshift(oldP); histPerp.unshift(oldQ); touched.unshift(oldT);
    for (let q = 0; q < minima.length; q++) {
      const j = minima[q]!;
      const v = M[row + j]!;
      const w = other[row + j]! <= tau ? 1 : 0;
      // Parallel: the previous cell of the line is at (i − d, j − s) with s ∈ [0, 2d].
      let pid = -1;
      let qid = -1;
      for (let d = 1; d <= gap + 1 && (pid < 0 || qid < 0); d++) {
        const hp = hist[d]!;
        const hq = histPerp[d]!;
        if (pid < 0) {
          for (const s of order(d)) {
            const jj = j - s;
            if (jj < 0 || jj >= n) continue;
            const id = hp[jj]!;
            if (id >= 0 && lastRowOf[id]! < i) { pid = id; break; }
          }
        }
        if (qid < 0) {
          for (const s of order(d)) {
            const jj = j + s;
            if (jj < 0 || jj >= n) continue;
            const id = hq[jj]!;
            if (id >= 0 && lastRowOf[id]! < i) { qid = id; break; }
          }
        }
      }
      if (pid < 0) {
        pid = lines.length;
        lines.push({ i0: i, j0: j, i1: i, j1: j, sum: 0, count: 0, ratio: 0, both: 0, slope: 1 });
        lastRowOf.push(-1);
      }
      if (qid < 0) {
        qid = lines.length;
        lines.push({ i0: i, j0: j, i1: i, j1: j, sum: 0, count: 0, ratio: 0, both: 0, slope: -1 });
        lastRowOf.push(-1);
      }
      for (const id of [pid, qid]) {
        const L = lines[id]!;
        L.i1 = i; L.j1 = j; L.sum += v; L.count++; L.both += w; L.ratio += ratios[q]!;
        lastRowOf[id] = i;
      }
      hist[0]![j] = pid;
      histPerp[0]![j] = qid;
      touched[0]!.push(j);
    }
  }
  for (const L of lines) {
    const rows = L.i1 - L.i0;
    if (rows + 1 < minRows) continue;
    const slope = (L.j1 - L.j0) / Math.max(1, rows);
    if (L.slope === 1 && (slope < 0.5 || slope > 2)) continue;
    if (L.slope === -1 && (slope > -0.5 || slope < -2)) continue;
    finished.push(L);
  }
  return finished;
}

/** Column offsets to try for a step of d rows, nearest to slope 1 first. */
const ORDER_CACHE: number[][] = [];
function order(d: number): number[] {
  let o = ORDER_CACHE[d];
  if (!o) {
    o = [];
    for (let s = 0; s <= 2 * d; s++) o.push(s);
    o.sort((a, b) => Math.abs(a - d) - Math.abs(b - d) || a - b);
    ORDER_CACHE[d] = o;
  }
  return o;
}

/**
 * All ridges of the plot (see linesOf for what a ridge cell is); ridges shorter than minRows
 * rows are dropped; a gap of up to `gap` rows (noise) does not break a line.
 */
export function findRidges(
  m: Matrices, tau: number, valley: number, leaveMin: number, minRows: number, gap = 2,
): Ridge[] {
  const out: Ridge[] = [];
  const push = (lines: Line[], mirrored: boolean) => {
    for (const L of lines) {
      const white = L.both >= 0.5 * L.count;
      // A white line found in D* is the same line found in D: keep it once.
      if (mirrored && white) continue;
      out.push({
        kind: L.slope === 1 ? 'parallel' : 'perpendicular',
        colour: white ? 'white' : mirrored ? 'cyan' : 'red',
        i0: L.i0, i1: L.i1, j0: L.j0, j1: L.j1,
        lag: L.slope === 1 ? (L.j0 - L.i0 + L.j1 - L.i1) / 2 : (L.i0 + L.j0 + L.i1 + L.j1) / 4,
        depth: L.sum / L.count,
        contrast: L.ratio / L.count,
      });
    }
  };
  push(linesOf(m.D, m.Dstar, m.D, m.n, tau, valley, leaveMin, minRows, gap), false);
  push(linesOf(m.Dstar, m.D, m.D, m.n, tau, valley, leaveMin, minRows, gap), true);
  return out;
}
