/**
 * Thresholds of the plot reader, all as joint angles or seconds so they transfer between
 * clips, frame rates and subsamplings (docs/motion-graphs.md §2). A joint turned by θ from
 * another has d = 1 − cos(θ/2) (`distanceOfAngle` in src/similarity/sensitivity.ts, the one
 * conversion of the project); D is the weighted mean of d over the joints, so an angle
 * threshold θ means "the joints differ by about θ".
 */

export interface GraphThresholds {
  /**
   * θ½ (degrees): two states are "proximate" (a light pixel, Z ≥ ½) when D ≤ d(θ½). Ridges,
   * returns and turning points are read at this level.
   */
  thetaHalf: number;
  /** θ_s (degrees): a pose is symmetric when D*_ii ≤ d(θ_s). */
  thetaS: number;
  /** Minimum stillness (seconds): the shortest dwell that counts as stillness. */
  minStillness: number;
  /**
   * Stillness angle (degrees): during stillness every pair of states stays within this
   * angle (the bright square on the identity axis).
   */
  stillnessAngle: number;
  /**
   * Cluster tolerance (degrees): key states closer than this are the same; a repeated turn
   * follows its drift, and paths match, up to 1.5 times it (docs/motion-graphs.md §4.5, §4.7).
   */
  clusterTolerance: number;
  /** Shortest ridge (seconds) read as a repeated or reversed path. */
  minRidge: number;
}

/**
 * Defaults chosen on the CMU trials and the synthetic gallery (docs/motion-graphs.md §2, §4;
 * docs/readings.md §3 has the measurements): θ½ = 15° keeps the walking trials' mirrored
 * half-period valleys (row minima of D*: 7.6–14.6°) while random lags sit at 14–24°; θ_s = 15°
 * takes in the real symmetric exercises (D*_ii 7.5–12.3°, p10–p90; a lopsided subject up to
 * 15°) and 5 % of a walker's frames; stillness 4° over 0.3 s holds for the calibration pose
 * (under 2° of sensor noise) and never for walking (15–23° in 0.3 s); the cluster tolerance
 * 8° merges one state's returns (walking: 2.4–5.9°) and keeps apart A and A* (16–24°) and a
 * side-kick stance from the half-turned pose (10°).
 */
export const DEFAULT_THRESHOLDS: Readonly<GraphThresholds> = Object.freeze({
  thetaHalf: 15,
  thetaS: 15,
  minStillness: 0.3,
  stillnessAngle: 4,
  clusterTolerance: 8,
  minRidge: 0.25,
});

/** Merges user options over the defaults and rejects nonsense with a clear message. */
export function resolveThresholds(options?: Partial<GraphThresholds>): GraphThresholds {
  const t: GraphThresholds = { ...DEFAULT_THRESHOLDS, ...(options ?? {}) };
  const angles: (keyof GraphThresholds)[] = ['thetaHalf', 'thetaS', 'stillnessAngle', 'clusterTolerance'];
  for (const k of angles) {
    const v = t[k];
    if (!Number.isFinite(v) || v <= 0 || v >= 180) throw new RangeError(`graph threshold ${k} must be an angle in (0°, 180°), got ${v}`);
  }
  for (const k of ['minStillness', 'minRidge'] as const) {
    const v = t[k];
    if (!Number.isFinite(v) || v < 0) throw new RangeError(`graph threshold ${k} must be a duration ≥ 0 s, got ${v}`);
  }
  return t;
}
