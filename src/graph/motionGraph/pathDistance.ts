/**
 * How far apart two paths are (docs/motion-graphs.md §6.4): each traversal is resampled to 20
 * frames, and two are compared by the mean of D (or D*) along the best monotone alignment of
 * their samples (dynamic time warping).
 */

/** Samples per path traversal. */
const PATH_SAMPLES = 20;

/** PATH_SAMPLES frames evenly from a to b, both included. */
export function resample(a: number, b: number): Int32Array {
  const out = new Int32Array(PATH_SAMPLES);
  for (let k = 0; k < PATH_SAMPLES; k++) out[k] = Math.round(a + ((b - a) * k) / (PATH_SAMPLES - 1));
  return out;
}

/** The samples in reverse order: the path run backwards. */
export function reverse(s: Int32Array): Int32Array {
  const o = new Int32Array(s.length);
  for (let k = 0; k < s.length; k++) o[k] = s[s.length - 1 - k]!;
  return o;
}

/**
 * Distance between the traversals [a0, b0] and [a1, b1] (rows) of two paths, the second read
 * backwards when `backward`: the measure paths are clustered and mirrored by (for reports).
 */
export function traversalDistance(M: Float32Array, n: number, a0: number, b0: number, a1: number, b1: number, backward = false): number {
  const q = resample(a1, b1);
  return pathDistance(M, n, resample(a0, b0), backward ? reverse(q) : q);
}

/** DTW work arrays, kept between calls (a graph compares many pairs of paths). */
let DTW_COST = new Float64Array(0);
let DTW_STEPS = new Int32Array(0);

/**
 * Distance between two paths: the mean of M along the best monotone alignment of their
 * samples (dynamic time warping), so that two traversals of one route at different tempi,
 * or with dwell ends cut a little differently, still match.
 */
export function pathDistance(M: Float32Array, n: number, p: Int32Array, q: Int32Array): number {
  const L = p.length;
  const cost = DTW_COST.length >= L * L ? DTW_COST : (DTW_COST = new Float64Array(L * L));
  const steps = DTW_STEPS.length >= L * L ? DTW_STEPS : (DTW_STEPS = new Int32Array(L * L));
  for (let a = 0; a < L; a++) {
    const row = p[a]! * n;
    for (let b = 0; b < L; b++) {
      const c = M[row + q[b]!]!;
      const k = a * L + b;
      if (a === 0 && b === 0) { cost[k] = c; steps[k] = 1; continue; }
      let best = Infinity;
      let st = 0;
      // Normalised by the number of steps taken, so the diagonal is not favoured unfairly.
      if (a > 0 && b > 0 && cost[k - L - 1]! < best) { best = cost[k - L - 1]!; st = steps[k - L - 1]!; }
      if (a > 0 && cost[k - L]! < best) { best = cost[k - L]!; st = steps[k - L]!; }
      if (b > 0 && cost[k - 1]! < best) { best = cost[k - 1]!; st = steps[k - 1]!; }
      cost[k] = best + c;
      steps[k] = st + 1;
    }
  }
  return cost[L * L - 1]! / steps[L * L - 1]!;
}
