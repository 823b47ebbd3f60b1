/**
 * Per-frame readings of the Z/Z* plot near its identity axis (docs/motion-graphs.md §3, §4):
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
   * For a mirrored reversal: A and A* across the pass are far apart against the pass's own
   * asymmetry (PASS_DEPTH) — a clear white patch on the axis. Always true for ordinary ones.
   */
  deep: boolean;
  /** Mean of M(t−k, t+k) (D, or D* for a mirrored one) over the retracing steps. */
  error: number;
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
 * The floor holds along a mirrored line: pairs about the pass are no better mirrors than the
 * pass itself. One under half D*_tt on the way out to the turning states (under a quarter
 * anywhere, for a deep pass) is the anti-phase relation crossing the anti-diagonal — walking,
 * in place or not, where the mirror comes back half a period on — not a reversal through the
 * pass. Measured (docs/readings.md §3): a walker's pairs dip to 0.18–0.42 of D*_tt there, the
 * exercises' passes read stay at 0.45 and above.
 */
const FLOOR_VETO = 0.5;
const DEEP_FLOOR_VETO = 0.25;
/**
 * A retraced line that starts away from the identity lobe must be longer than this times the
 * gap before it: a few retracing steps far out are the anti-diagonal crossing a parallel ridge
 * (a path repeated, not reversed). A mirrored line from a symmetric pass (a white patch on the
 * axis, D*_tt ≤ d(θ_s)) need only outlast its gap: its steps are counted only where they are
 * cyan, and the anti-phase relation crossing the anti-diagonal is the floor veto's to reject.
 * The real pass leaves the axis with D* rising with the departure before the mirrored line
 * starts (docs/motion-graphs.md §4.11): 14_20's toe touches, 9 failing steps then 14 cyan ones.
 */
const LINE_OVER_GAP = 2.5;
const MIRRORED_LINE_OVER_GAP = 1;

interface Retrace {
  /** Retracing steps, the last one, and the mean of M over them. */
  count: number;
  last: number;
  error: number;
  deep: boolean;
}

const NO_RETRACE: Retrace = { count: 0, last: 0, error: 0, deep: false };

/**
 * Walks the anti-diagonal of M from t (pairs (t − k + half, t + k): centred on t, or on t + ½
 * when half = 1). A step retraces when M(pair) − floor ≤ valley · (how far the path has left
 * Ψ_t), once it has left by leaveMin. Retracing must run on from the identity lobe: a real turn
 * is rounded (a hop, a loop of the hands), so the line may start a little away from the axis
 * (a gap of at most twice the lobe's reach, and a line more than LINE_OVER_GAP times the gap: a
 * few retracing steps far out are the anti-diagonal crossing a parallel ridge, a path repeated
 * and not reversed; from a symmetric pass, MIRRORED_LINE_OVER_GAP); once started, more than
 * maxMisses failing steps in a row end it.
 *
 * `red` (mirrored reversals): where Z is light too the step is white — an ordinary reversal's,
 * or a symmetric path's — and not counted; a counted step must be clearly cyan (the mirror at
 * least twice as close as the pair itself). Conversely an ordinary step where the mirror
 * explains the pair twice better is the anti-phase relation crossing the anti-diagonal.
 *
 * A mirrored walk follows the tempo (docs/motion-graphs.md §4.10): the second half of an
 * anti-palindrome is the first mirrored and reversed in time, but a real subject does not keep
 * the tempo from one side to the other (lowering one knee faster than raising the other), so
 * its cyan line leaves the axis at a slope between ½ and 2 (the slopes a ridge may have, §3).
 * Each step goes one row out on each side, or two on one side when that pair is the closer
 * mirror; the reach is the farther side's.
 */
function retraceFrom(
  m: Matrices, M: Float32Array, red: Float32Array | null, floor: number, t: number, kmax: number, half: number,
  o: TurningOptions,
): Retrace {
  const { D, Dstar, n } = m;
  const row = t * n;
  let count = 0;
  let last = 0;
  let misses = 0;
  let gap = 0;
  let kLeave = 0;
  let deep = false;
  let sum = 0;
  let peak = 0;
  let seenMin = Infinity;
  let minToPeak = Infinity;
  let farthest = 0;
  // The pair (lo, hi) walks out from t one row a side; a mirrored walk may go two on one side.
  const tempo = red !== null;
  let lo = t + half;
  let hi = t;
  for (let k = 1; k <= kmax; k++) {
    let nlo = lo - 1;
    let nhi = hi + 1;
    if (nlo < 0 || nhi >= n) break;
    if (tempo) {
      let bv = M[nlo * n + nhi]!;
      if (nlo - 1 >= 0 && M[(nlo - 1) * n + nhi]! < bv) { bv = M[(nlo - 1) * n + nhi]!; nlo = lo - 2; }
      if (hi + 2 < n && M[(lo - 1) * n + hi + 2]! < bv) { nlo = lo - 1; nhi = hi + 2; }
    }
    lo = nlo;
    hi = nhi;
    const raw = M[lo * n + hi]!;
    const a = raw - floor;
    if (a > o.tau) break;
    const left = Math.max(D[row + lo]!, D[row + hi]!);
    if (floor > 0) {
      seenMin = Math.min(seenMin, raw);
      if (left >= peak) { peak = left; minToPeak = seenMin; }
    }
    if (left < o.leaveMin) continue;
    if (kLeave === 0) kLeave = k;
    if (red && red[lo * n + hi]! <= o.tau) continue;
    const ownColour = red ? a <= 0.5 * red[lo * n + hi]! : a <= 2 * Dstar[lo * n + hi]!;
    if (a > o.valley * left || !ownColour) {
      if (count === 0) {
        if (++gap > 2 * kLeave) break;
      } else if (++misses > o.maxMisses) break;
      continue;
    }
    misses = 0;
    count++;
    last = Math.max(t - lo, hi - t);
    sum += raw;
    if (left > farthest) farthest = left;
    if (red && red[lo * n + hi]! >= PASS_DEPTH * floor) deep = true;
  }
  // A pass within half θ_s of symmetric is symmetric enough for both relations to hold.
  if (floor > 0.25 * o.symDist && (seenMin < DEEP_FLOOR_VETO * floor || (!deep && minToPeak < FLOOR_VETO * floor))) return NO_RETRACE;
  if (count <= (red && floor <= o.symDist ? MIRRORED_LINE_OVER_GAP : LINE_OVER_GAP) * gap) return NO_RETRACE;
  // A line stands out only where its surroundings are dark: the path must leave the proximity
  // of the turning pose (small arm circles, all within θ½ of each other, show no reversal).
  // (A pass is judged by its depth instead.)
  if (!red && farthest < o.tau) return NO_RETRACE;
  return { count, last, error: sum / count, deep };
}

/**
 * Turning points: frames t where the path comes back along the way it went
 * (Ψ(t−k) ≈ Ψ(t+k), a line perpendicular to the identity axis in Z) or along the mirror of
 * it (Ψ(t−k) ≈ W Ψ(t+k), perpendicular in Z*, through a symmetric pose at t). A reversal has
 * at least minSteps retracing steps (stillness and plain motion have none), is the local
 * maximum of that count, and is looked for from integer and half-integer centres (a reversal
 * between two rows of a plot read at a lower rate than it was recorded).
 *
 * A real subject is never exactly symmetric: the pose it passes through keeps a small
 * asymmetry A₀ (D*_tt > 0), and since Ψa·WΨb = Sa·Sb − Aa·Ab, every pair mirrored about t
 * carries the same offset, D*(t−k, t+k) ≈ D*_tt + (what the mirror fails to retrace). The
 * mirrored test therefore measures the excess over D*_tt (docs/motion-graphs.md §4.2). Its centre is a local minimum of D*_tt: a symmetric pose, or a deep pass up to
 * twice θ_s (in angle) off the axis — a real subject may turn through 20° of asymmetry between
 * knee raises 60° from it.
 */
export function turningPoints(m: Matrices, o: TurningOptions): TurningPoint[] {
  const { D, Dstar, n } = m;
  const best = (M: Float32Array, red: Float32Array | null, floor: number, t: number, kmax: number): Retrace => {
    const a = retraceFrom(m, M, red, floor, t, kmax, 0, o);
    const b = retraceFrom(m, M, red, floor, t, kmax, 1, o);
    return b.count > a.count ? b : a;
  };
  const ordinary: Retrace[] = new Array(n).fill(NO_RETRACE);
  const mirrored: Retrace[] = new Array(n).fill(NO_RETRACE);
  for (let t = 1; t < n - 1; t++) {
    const kmax = Math.min(t, n - 1 - t);
    if (kmax < o.minSteps) continue;
    ordinary[t] = best(D, null, 0, t, kmax);
    const row = t * n;
    const self = Dstar[row + t]!;
    if (self <= PASS_OFF_AXIS * o.symDist && self <= Dstar[row - n + t - 1]! && self <= Dstar[row + n + t + 1]!) {
      const r = best(Dstar, D, self, t, kmax);
      if (self <= o.symDist || r.deep) mirrored[t] = r;
    }
  }
  const out: TurningPoint[] = [];
  const pick = (rs: Retrace[], isMirrored: boolean) => {
    // Local maxima of the count within ±radius (a reversal's neighbours retrace a little too).
    for (let t = 1; t < n - 1; t++) {
      const r = rs[t]!;
      if (r.count < o.minSteps) continue;
      const radius = Math.max(2, Math.min(o.suppress, r.last >> 1));
      let top = true;
      for (let u = Math.max(1, t - radius); u <= Math.min(n - 2, t + radius) && top; u++) {
        const c = rs[u]!.count;
        if (c > r.count || (c === r.count && u < t)) top = false;
      }
      if (top) out.push({ t, reach: r.last, mirrored: isMirrored, score: r.count, deep: !isMirrored || r.deep, error: r.error });
    }
  };
  pick(ordinary, false);
  pick(mirrored, true);
  out.sort((a, b) => a.t - b.t);
  return out;
}
