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
  /**
   * For a mirrored reversal: the path went at least twice as far (in angle) from the pass as
   * the pass is from symmetric — a clear white patch on the axis. Always true for ordinary ones.
   */
  deep: boolean;
}

export interface TurningOptions {
  /** Proximity d(θ½): the anti-diagonal must stay within it (a light line). */
  tau: number;
  /** A step retraces when M(t−k, t+k) ≤ valley · max(D(t−k, t), D(t, t+k)). */
  valley: number;
  /** The path has left Ψ_t once it is this far from it (beyond the identity lobe). */
  leaveMin: number;
  /** Fewest retracing steps for a reversal. */
  minSteps: number;
  /** Of two reversals closer than this (rows), the stronger is kept. */
  suppress: number;
  /** A mirrored reversal's centre is a pose within this of symmetric (D*_tt ≤ symDist). */
  symDist: number;
  /** Steps in a row that may fail (sensor noise, a hesitation) before the line is taken to end. */
  maxMisses: number;
}

/**
 * A deep pass: across it, A and A* are 2.5 times (in angle; d ∝ θ², so 6.25 in distance)
 * further apart than the pass is from symmetric. Measured on the real trials: a walker's
 * mildest phase 1.7–2.1 times, the exercises' passes (twist, jog, knee raise) 2.9–3.5 times.
 */
const PASS_DEPTH = 6.25;
/** A pass may be up to twice θ_s (in angle) from symmetric when it is deep. */
const PASS_OFF_AXIS = 4;

/**
 * Turning points: frames t where the path comes back along the way it went
 * (Ψ(t−k) ≈ Ψ(t+k), a line perpendicular to the identity axis in Z) or along the mirror of
 * it (Ψ(t−k) ≈ W Ψ(t+k), perpendicular in Z*, through a symmetric pose at t).
 *
 * Along the anti-diagonal k = 1, 2, … while M(t−k, t+k) ≤ tau, a step counts as retracing
 * when the two states compared agree much better with each other than with Ψ_t
 * (M(t−k, t+k) ≤ valley · max(D(t−k, t), D(t, t+k))) and the path has left Ψ_t by at least
 * leaveMin. A reversal has at least minSteps such steps (stillness and plain motion have none).
 *
 * A real subject is never exactly symmetric: the pose it passes through keeps a small
 * asymmetry A₀ (D*_tt > 0), and since Ψa·WΨb = Sa·Sb − Aa·Ab, every pair mirrored about t
 * carries the same offset, D*(t−k, t+k) ≈ D*_tt + (what the mirror fails to retrace). The
 * mirrored test therefore measures the excess over D*_tt (docs/motion-graphs.md §"Real
 * subjects"). A mirrored reversal is cyan only: steps where Z retraces too belong to an
 * ordinary one.
 */
export function turningPoints(m: Matrices, o: TurningOptions): TurningPoint[] {
  const { D, Dstar, n } = m;
  const { tau, valley, leaveMin, minSteps, suppress } = o;
  /**
   * Walks the anti-diagonal of M from t: returns the number of retracing steps and the last
   * one. Retracing must run on from the identity lobe: more than maxMisses steps in a row that
   * have left Ψ_t without retracing end it (a later dip is where the anti-diagonal crosses a
   * parallel ridge — the path repeated, not reversed). `floor` is subtracted from M (the
   * pass's own asymmetry, for D*); `red` (mirrored reversals): steps where Z is light too are
   * not counted (they are white, an ordinary reversal's).
   */
  const vetoFloor = 0.25 * o.symDist;
  const retraceFrom = (M: Float32Array, red: Float32Array | null, floor: number, t: number, kmax: number, half: number): [number, number, boolean] => {
    const row = t * n;
    let count = 0;
    let last = 0;
    let misses = 0;
    // Steps that left Ψ_t before the line began: a real turn is rounded (a hop, a loop of the
    // hands), so the retraced line may start a little away from the axis.
    let gap = 0;
    let kLeave = 0;
    let deep = false;
    let peak = 0;
    let seenMin = Infinity;
    let minToPeak = Infinity;
    for (let k = 1; k <= kmax; k++) {
      // Pairs (t − k + half, t + k): centred on t, or on t + ½ when half = 1.
      const lo = t - k + half;
      const hi = t + k;
      if (lo < 0 || hi >= n) break;
      const a = M[lo * n + hi]! - floor;
      if (a > tau) break;
      const left = Math.max(D[row + lo]!, D[row + hi]!);
      // The floor holds along a mirrored line: on the way out to the turning states, pairs
      // about the pass are no better mirrors than the pass itself. A much better one (D* under
      // half D*_tt) is the anti-phase relation crossing the anti-diagonal (walking, in place or
      // not: the mirror comes back half a period on), and the pass is no centre of reversal.
      if (floor > 0) {
        seenMin = Math.min(seenMin, M[lo * n + hi]!);
        if (left >= peak) { peak = left; minToPeak = seenMin; }
      }
      if (left < leaveMin) continue;
      if (kLeave === 0) kLeave = k;
      // Where Z is light too the step is white (an ordinary reversal's, or a symmetric path's):
      // a mirrored reversal is cyan.
      if (red && red[lo * n + hi]! <= tau) continue;
      // And the mirror must explain the pair far better than the pair explains itself (at
      // least twice as close): in a symmetric motion Z and Z* differ only by noise.
      // Conversely an ordinary reversal's step is red (or white): where the mirror explains the
      // pair better it is the anti-phase relation crossing the anti-diagonal, cyan.
      const ownColour = red ? a <= 0.5 * red[lo * n + hi]! : a <= 2 * Dstar[lo * n + hi]!;
      if (a > valley * left || !ownColour) {
        if (count === 0) {
          // The line must start near the identity lobe (within twice its reach).
          if (++gap > 2 * kLeave) break;
        } else if (++misses > o.maxMisses) break;
        continue;
      }
      misses = 0;
      count++;
      last = k;
      // Deep: the two sides of the pass differ by more than twice (in angle) the pass's own
      // asymmetry — A and A*, far apart, mirror each other through a nearly symmetric X̄.
      if (red && red[lo * n + hi]! >= PASS_DEPTH * floor) deep = true;
    }
    // The line must be longer than the gap between it and the identity lobe: a few retracing
    // steps far out are the anti-diagonal crossing a parallel ridge (a path repeated), not a
    // reversal.
    // A shallow pass (a walker's mildest phase) is vetoed by a mirror under half its floor on the
    // way out, a deep one only by a mirror under a quarter of it anywhere (walking in place).
    // A pass within half θ_s of symmetric is symmetric enough for both relations to hold.
    if (floor > vetoFloor && (seenMin < 0.25 * floor || (!deep && minToPeak < 0.5 * floor))) return [0, 0, false];
    return count > 2 * gap ? [count, last, deep] : [0, 0, false];
  };
  // A reversal between two rows (the plot read at a lower rate than it was recorded) is
  // found from the half-integer centre as well as from the integer one.
  const retrace = (M: Float32Array, red: Float32Array | null, floor: number, t: number, kmax: number): [number, number, boolean] => {
    const a = retraceFrom(M, red, floor, t, kmax, 0);
    const b = retraceFrom(M, red, floor, t, kmax, 1);
    return b[0] > a[0] ? b : a;
  };
  const scoreR = new Float64Array(n);
  const scoreM = new Float64Array(n);
  const reachR = new Int32Array(n);
  const reachM = new Int32Array(n);
  const deepM = new Uint8Array(n);
  for (let t = 1; t < n - 1; t++) {
    const kmax = Math.min(t, n - 1 - t);
    const row = t * n;
    if (kmax < minSteps) continue;
    const [cr, er] = retrace(D, null, 0, t, kmax);
    scoreR[t] = cr;
    reachR[t] = er;
    const self = Dstar[row + t]!;
    // The mirrored reversal's centre is a pass through symmetry, a local minimum of D*_tt: a
    // symmetric pose, or one that is symmetric against the motion around it (a deep pass; a
    // real subject may turn through 20° of asymmetry between knee raises 60° off the axis).
    if (self <= PASS_OFF_AXIS * o.symDist && self <= Dstar[row - n + t - 1]! && self <= Dstar[row + n + t + 1]!) {
      const [cm, em, deep] = retrace(Dstar, D, self, t, kmax);
      if (self <= o.symDist || deep) {
        scoreM[t] = cm;
        reachM[t] = em;
        deepM[t] = deep ? 1 : 0;
      }
    }
  }
  const out: TurningPoint[] = [];
  const pick = (score: Float64Array, reach: Int32Array, mirrored: boolean) => {
    // Local maxima of the score within ±radius (a reversal's neighbours retrace a little too).
    for (let t = 1; t < n - 1; t++) {
      const s = score[t]!;
      if (s < minSteps) continue;
      const radius = Math.max(2, Math.min(suppress, reach[t]! >> 1));
      let best = true;
      for (let u = Math.max(1, t - radius); u <= Math.min(n - 2, t + radius) && best; u++) {
        if (score[u]! > s || (score[u]! === s && u < t)) best = false;
      }
      if (best) out.push({ t, reach: reach[t]!, mirrored, score: s, deep: !mirrored || deepM[t] === 1 });
    }
  };
  pick(scoreR, reachR, false);
  pick(scoreM, reachM, true);
  out.sort((a, b) => a.t - b.t);
  return out;
}
