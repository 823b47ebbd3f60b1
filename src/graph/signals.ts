/**
 * Per-frame readings of the Z/Z* plot near its identity axis (MATH.md §4, §10):
 * symmetric poses, stillness spans, and turning points from the anti-diagonal profiles
 * D(t−k, t+k) (palindromes) and D*(t−k, t+k) (anti-palindromes).
 *
 * D and D* are full n×n row-major matrices; all indices here are 0-based frame rows.
 */

export interface Matrices {
  D: Float32Array;
  Dstar: Float32Array;
  n: number;
}

/** 1 where D*_ii ≤ symDist (a symmetric pose). */
export function symmetricFrames(m: Matrices, symDist: number): Uint8Array {
  const { Dstar, n } = m;
  const s = new Uint8Array(n);
  for (let i = 0; i < n; i++) s[i] = Dstar[i * n + i]! <= symDist ? 1 : 0;
  return s;
}

/**
 * Stillness spans: maximal runs [a, b] (inclusive) of at least minFrames frames in which every
 * pair of states is within stillDist (the thesis's "all points within a certain proximity";
 * the bright square on the identity axis). Greedy from the left.
 */
export function stillnessSpans(m: Matrices, stillDist: number, minFrames: number): [number, number][] {
  const { D, n } = m;
  const spans: [number, number][] = [];
  let a = 0;
  while (a < n) {
    let b = a;
    // Extend while the new frame is close to every frame already inside.
    outer: while (b + 1 < n) {
      const row = (b + 1) * n;
      for (let i = a; i <= b; i++) if (D[row + i]! > stillDist) break outer;
      b++;
    }
    if (b - a + 1 >= Math.max(2, minFrames)) {
      spans.push([a, b]);
      a = b + 1;
    } else {
      a++;
    }
  }
  return spans;
}

export interface TurningPoint {
  /** Frame of the reversal (0-based). */
  t: number;
  /** How far (frames) the path retraces itself on each side: the last retracing step. */
  reach: number;
  /** Mirrored reversal (anti-palindromic): found in D*(t−k, t+k), the pose at t symmetric. */
  mirrored: boolean;
  /** Number of anti-diagonal steps that retrace beyond the identity lobe. */
  score: number;
}

/**
 * Turning points: frames t where the path comes back along the way it went
 * (Ψ(t−k) ≈ Ψ(t+k), a line perpendicular to the identity axis in Z) or along the mirror of
 * it (Ψ(t−k) ≈ W Ψ(t+k), perpendicular in Z*, through a symmetric pose at t).
 *
 * Along the anti-diagonal k = 1, 2, … while M(t−k, t+k) ≤ tau, a step counts as retracing
 * when the two states compared agree much better with each other than with Ψ_t
 * (M(t−k, t+k) ≤ valley · max(D(t−k, t), D(t, t+k))) and the path has left Ψ_t by at least
 * leaveMin. A reversal has at least minExtra such steps (stillness and plain motion have none).
 * A mirrored reversal is cyan only: steps where Z retraces too belong to an ordinary one.
 */
export function turningPoints(
  m: Matrices, tau: number, valley: number, leaveMin: number, minExtra: number, suppress: number,
): TurningPoint[] {
  const { D, Dstar, n } = m;
  /**
   * Walks the anti-diagonal of M from t: returns the number of retracing steps and the last
   * one. Retracing must run on from the identity lobe: the first step that has left Ψ_t
   * without retracing ends it (a later dip is where the anti-diagonal crosses a parallel
   * ridge — the path repeated, not reversed). `red` (for mirrored reversals): steps where Z
   * retraces too are not counted (they are white, an ordinary reversal's).
   */
  const retraceFrom = (M: Float32Array, red: Float32Array | null, t: number, kmax: number, half: number): [number, number] => {
    const row = t * n;
    let count = 0;
    let last = 0;
    for (let k = 1; k <= kmax; k++) {
      // Pairs (t − k + half, t + k): centred on t, or on t + ½ when half = 1.
      const lo = t - k + half;
      const hi = t + k;
      if (lo < 0 || hi >= n) break;
      const a = M[lo * n + hi]!;
      if (a > tau) break;
      const left = Math.max(D[row + lo]!, D[row + hi]!);
      if (left < leaveMin) continue;
      if (a > valley * left) break;
      if (red && red[lo * n + hi]! <= tau) continue;
      count++;
      last = k;
    }
    return [count, last];
  };
  // A reversal between two rows (the plot read at a lower rate than it was recorded) is
  // found from the half-integer centre as well as from the integer one.
  const retrace = (M: Float32Array, red: Float32Array | null, t: number, kmax: number): [number, number] => {
    const a = retraceFrom(M, red, t, kmax, 0);
    const b = retraceFrom(M, red, t, kmax, 1);
    return b[0] > a[0] ? b : a;
  };
  const scoreR = new Float64Array(n);
  const scoreM = new Float64Array(n);
  const reachR = new Int32Array(n);
  const reachM = new Int32Array(n);
  for (let t = 1; t < n - 1; t++) {
    const kmax = Math.min(t, n - 1 - t);
    const row = t * n;
    if (kmax < minExtra) continue;
    const [cr, er] = retrace(D, null, t, kmax);
    scoreR[t] = cr;
    reachR[t] = er;
    if (Dstar[row + t]! <= tau) {
      const [cm, em] = retrace(Dstar, D, t, kmax);
      scoreM[t] = cm;
      reachM[t] = em;
    }
  }
  const out: TurningPoint[] = [];
  const pick = (score: Float64Array, reach: Int32Array, mirrored: boolean) => {
    // Local maxima of the score within ±radius (a reversal's neighbours retrace a little too).
    for (let t = 1; t < n - 1; t++) {
      const s = score[t]!;
      if (s < minExtra) continue;
      const radius = Math.max(2, Math.min(suppress, reach[t]! >> 1));
      let best = true;
      for (let u = Math.max(1, t - radius); u <= Math.min(n - 2, t + radius) && best; u++) {
        if (score[u]! > s || (score[u]! === s && u < t)) best = false;
      }
      if (best) out.push({ t, reach: reach[t]!, mirrored, score: s });
    }
  };
  pick(scoreR, reachR, false);
  pick(scoreM, reachM, true);
  out.sort((a, b) => a.t - b.t);
  return out;
}
