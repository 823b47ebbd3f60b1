/**
 * Motion graphs by program (thesis chapter 3; docs/motion-graphs.md): reads a
 * clip's Z/Z* plot — stillness, turning points, symmetric poses, ridges parallel and
 * perpendicular to the identity axis in Z and Z* — into the motifs of chapter 3.2–3.4, a
 * whole-clip classification and the motion graph of states and paths.
 *
 * Pure computation (no DOM): runs in workers, Node tests and the CLI.
 */
import { resolveThresholds, type GraphThresholds } from './thresholds';
import { distanceOfAngle } from '../similarity/sensitivity';
import { stillnessSpans, symmetricFrames, turningPoints, type Matrices } from './signals';
import { findRidges } from './ridges';
import { brightness, extendOverReturns, familyMotifs, isFamily, mergeSpans, plainMotifs, PERIODIC, type Span } from './motifs';
import { buildMotionGraph, type CycleAnchor } from './motionGraph';
import { agreeWithGraph } from './agreement';
import type { Classification, Motif, MotifLabel, MotionAnalysis, MotionGraph, Ridge } from './types';

export { DEFAULT_THRESHOLDS, resolveThresholds, type GraphThresholds } from './thresholds';
export { racemise } from './motionGraph';
export { toDot, toGraphML, motifsToCsv, toNodeLink } from './export';
export * from './types';

export interface MotionInput {
  /** Full n×n D, row-major. */
  D: Float32Array;
  /** Full n×n D*, row-major. */
  Dstar: Float32Array;
  n: number;
  /** Frame rate of the rows (after any subsampling). */
  fps: number;
  /** Horizontal root track (n × 2), metres: gives each path traversal its displacement. */
  rootXZ?: Float64Array;
  /** Heading per frame, radians about +y (with rootXZ). */
  heading?: Float64Array;
  /** 1-based file frame number of row 0 (default 1). */
  frameOffset?: number;
  /** File frames between consecutive rows when the clip was subsampled (default 1). */
  frameStep?: number;
}

/** Everything read from the plot, for views and debugging (analyzeMotion's inner result). */
export interface MotionReading extends MotionAnalysis {
  /** Ridges in analysis rows (see `rowFrame`). */
  ridges: Ridge[];
  /** Turning points: frame (1-based), reach in frames, mirrored (anti-palindromic). */
  turning: { frame: number; reach: number; mirrored: boolean }[];
  /** File frame of an analysis row (the plot is read at about ANALYSIS_FPS). */
  rowFrame: (row: number) => number;
  thresholds: GraphThresholds;
}

/** Rate (frames per second) at which the plot is read; faster clips are subsampled. */
export const ANALYSIS_FPS = 60;

/** Every stride-th row and column of D and D*. */
function decimate(input: MotionInput, stride: number): Matrices {
  const n = Math.ceil(input.n / stride);
  const D = new Float32Array(n * n);
  const Dstar = new Float32Array(n * n);
  const N = input.n;
  for (let r = 0; r < n; r++) {
    const src = r * stride * N;
    const dst = r * n;
    for (let c = 0; c < n; c++) {
      D[dst + c] = input.D[src + c * stride]!;
      Dstar[dst + c] = input.Dstar[src + c * stride]!;
    }
  }
  return { D, Dstar, n };
}

/** A return counts when the plot falls below half of what it rose to since the diagonal. */
const VALLEY = 0.5;
/** Reversals must retrace far better than the path's own spread (walking's weak ones do not). */
const REVERSAL_VALLEY = 0.3;
/** Steps of an anti-diagonal that may fail in a row before a reversal's line is taken to end. */
const MAX_MISSES = 2;
/**
 * A perpendicular ridge away from the axis counts as a path reversal only when nearly exact
 * (its depth ≤ 5 % of the rise before it): the walking trials show faint anti-diagonal
 * valleys (10–25 %) where nothing is retraced; the palindromes of the gallery are 0–2 %.
 */
const RIDGE_REVERSAL_CONTRAST = 0.05;

function checkInput(input: MotionInput): void {
  const { D, Dstar, n, fps } = input;
  if (!Number.isInteger(n) || n < 1) throw new RangeError(`analyzeMotion: n must be a positive integer, got ${n}`);
  if (!(D instanceof Float32Array) || D.length !== n * n) throw new RangeError(`analyzeMotion: D must be a Float32Array of n×n = ${n * n} values, got ${D?.length}`);
  if (!(Dstar instanceof Float32Array) || Dstar.length !== n * n) throw new RangeError(`analyzeMotion: Dstar must be a Float32Array of n×n = ${n * n} values, got ${Dstar?.length}`);
  if (!Number.isFinite(fps) || fps <= 0) throw new RangeError(`analyzeMotion: fps must be positive, got ${fps}`);
}

/**
 * The full reading: motifs, classification, motion graph, plus the ridges found. Motif and
 * graph frames are 1-based file frames (frameOffset + row · frameStep).
 */
export function readMotion(input: MotionInput, options?: Partial<GraphThresholds>): MotionReading {
  checkInput(input);
  const th = resolveThresholds(options);
  // The plot is read at about ANALYSIS_FPS: the motifs live on tenths of a second, and at
  // 120 fps sensor noise makes the valleys' minima jitter from row to row.
  const stride = Math.max(1, Math.round(input.fps / ANALYSIS_FPS));
  const m: Matrices = stride > 1 ? decimate(input, stride) : { D: input.D, Dstar: input.Dstar, n: input.n };
  const n = m.n;
  const fps = input.fps / stride;
  const offset = input.frameOffset ?? 1;
  const step = (input.frameStep ?? 1) * stride;
  const frameOf = (i: number) => offset + i * step;

  const tau = distanceOfAngle(th.thetaHalf);
  const symDist = distanceOfAngle(th.thetaS);
  const stillDist = distanceOfAngle(th.stillnessAngle);
  // The path has "moved" once it is twice the stillness angle from where it was.
  const leaveMin = distanceOfAngle(2 * th.stillnessAngle);
  const clusterDist = distanceOfAngle(th.clusterTolerance);
  const sec = (s: number) => Math.max(1, Math.round(s * fps));
  const minRidge = Math.max(3, sec(th.minRidge));

  const symmetric = symmetricFrames(m, symDist);
  const still = stillnessSpans(m, stillDist, Math.max(2, sec(th.minStillness)));
  const turning = turningPoints(m, {
    tau, valley: REVERSAL_VALLEY, leaveMin, minSteps: Math.max(2, Math.round(minRidge / 3)), suppress: sec(0.1),
    symDist, maxMisses: MAX_MISSES,
  });
  const ridges = findRidges(m, tau, VALLEY, leaveMin, minRidge);

  const family = familyMotifs({ m, tau, ridges, turning, symmetric, gap: sec(0.2), minRun: minRidge, still, sameState: clusterDist });
  const plain = plainMotifs({ m, ridges, turning, still, symmetric, minRun: minRidge, gap: sec(0.1), reversalContrast: RIDGE_REVERSAL_CONTRAST });

  // A shallow pass through symmetry is a state of the graph only where it is part of an
  // anti-palindrome (between reversals at A and A*).
  const anti = family.filter((s) => s.label === 'anti-palindrome');
  const keyTurns = turning.filter((p) => p.deep || anti.some((s) => p.t >= s.a && p.t <= s.b));
  // Cycles with nothing that dwells or turns get an anchor at their start.
  // Adjacent cyclic runs are one cycle seen with changing evidence: one anchor for them all,
  // typed by the longest of them.
  const anchors: CycleAnchor[] = [];
  let group: Span[] = [];
  const flush = () => {
    if (group.length === 0) return;
    const main = group.reduce((x, y) => (y.b - y.a > x.b - x.a ? y : x));
    const period = main.period ?? group.find((x) => x.period)?.period;
    const region: Span = { ...main, a: group[0]!.a, b: group[group.length - 1]!.b, period };
    // A cycle that turns back at its states has them already (the turning points).
    const turns = keyTurns.filter((p) => p.t >= region.a && p.t <= region.b).length;
    if (period && turns < 2) {
      anchors.push({ t: anchorPhase(m, region), a: region.a, b: region.b, period, antiPhase: main.label === 'anti-phase-cycle' });
    }
    group = [];
  };
  for (const s of family) {
    if (!s.label.endsWith('cycle')) continue;
    if (group.length && s.a > group[group.length - 1]!.b + sec(0.5)) flush();
    group.push(s);
  }
  flush();
  const periodic = family
    .filter((s) => s.period !== undefined && (s.label.endsWith('cycle') || turning.filter((p) => p.t >= s.a && p.t <= s.b).length >= 2))
    .map((s) => ({ a: s.a, b: s.b, period: s.period! }));
  const graph = buildMotionGraph({
    m, still, turning: keyTurns, anchors, periodic, symDist, clusterDist, proximity: tau, valley: VALLEY, leaveMin,
    mergeFrames: sec(0.1), symmetric, frameOf,
  });
  if (input.rootXZ && input.heading) addMoves(graph, input, offset);
  const graphSpans = graphMotifs(graph, m, offset, step);
  // The labels say what the graph says: a path run both ways is a palindrome's.
  const agreed = extendOverReturns(agreeWithGraph(family, graph, n, (f) => Math.round((f - offset) / step), minRidge, tau), m, clusterDist);

  const spans = [...agreed, ...plain, ...graphSpans].sort((a, b) => a.a - b.a || a.b - b.b || a.label.localeCompare(b.label));
  const motifs: Motif[] = spans.map((s) => {
    const mo: Motif = { label: s.label, from: frameOf(s.a), to: frameOf(s.b), score: brightness(s.evidence ?? tau, tau) };
    if (s.period !== undefined && (PERIODIC.has(s.label) || s.label === 'path-repetition')) mo.period_s = round3(s.period / fps);
    return mo;
  });
  const classification = classify(spans, n, symmetric, fps);
  const turningOut = turning.map((p) => ({ frame: frameOf(p.t), reach: p.reach * step, mirrored: p.mirrored }));
  return { motifs, classification, graph, ridges, turning: turningOut, rowFrame: frameOf, thresholds: th };
}

/** Each traversal's root displacement in the body frame at its start (docs/motion-graphs.md §6.8). */
function addMoves(graph: MotionGraph, input: MotionInput, offset: number): void {
  const xz = input.rootXZ!;
  const hd = input.heading!;
  if (xz.length < 2 * input.n || hd.length < input.n) throw new RangeError(`analyzeMotion: rootXZ needs 2·n = ${2 * input.n} values and heading n = ${input.n}, got ${xz.length} and ${hd.length}`);
  const inStep = input.frameStep ?? 1;
  const row = (f: number) => Math.min(input.n - 1, Math.max(0, Math.round((f - offset) / inStep)));
  for (const e of graph.edges) {
    for (const s of e.spans) {
      const a = row(s.from);
      const b = row(s.to);
      const dx = xz[2 * b]! - xz[2 * a]!;
      const dz = xz[2 * b + 1]! - xz[2 * a + 1]!;
      // World → body frame: rotate by −heading about +y (CMU faces +z at heading 0).
      const c = Math.cos(hd[a]!);
      const sn = Math.sin(hd[a]!);
      s.move = [round3(dx * c - dz * sn), round3(dx * sn + dz * c)];
    }
  }
}

/**
 * The entry point the CLI and the page call: motifs (frames 1-based), the whole-clip
 * classification and the motion graph.
 */
export function analyzeMotion(input: MotionInput, options?: Partial<GraphThresholds>): MotionAnalysis {
  const r = readMotion(input, options);
  return { motifs: r.motifs, classification: r.classification, graph: r.graph };
}

/**
 * Where to anchor a cycle. A plain cycle is anchored at the phase of its first period that
 * returns most closely a period later; an anti-phase cycle at the phase whose mirror comes back most clearly half a period later
 * against the pose itself — the largest D − D* there: far from the pose (an asymmetric A, well
 * off the symmetry axis) yet close to its mirror — so that A and A* are found even when the
 * mirror relation is weak, and never at the mildest phase, which a real walker may pass within
 * θ_s of symmetric.
 */
function anchorPhase(m: Matrices, s: Span): number {
  if (!s.period) return s.a;
  const { D, Dstar, n } = m;
  const P = s.period;
  let best = s.a;
  let bestScore = -Infinity;
  const anti = s.label === 'anti-phase-cycle';
  for (let i = s.a; i < Math.min(s.b, s.a + P); i++) {
    // Anti-phase: the mirror half a period on, against the pose itself (largest D − D*). Plain
    // cycle: the clearest return a period on (a real take may start before the cycle settles).
    const [lo, hi] = anti ? [0.3, 0.7] : [0.7, 1.3];
    for (let j = Math.ceil(i + lo * P); j <= Math.min(n - 1, s.b, Math.floor(i + hi * P)); j++) {
      const score = anti ? D[i * n + j]! - Dstar[i * n + j]! : -D[i * n + j]!;
      if (score > bestScore) { bestScore = score; best = i; }
    }
  }
  return best;
}

function round3(x: number): number {
  return Math.round(x * 1000) / 1000;
}

/**
 * Motifs read off the graph: a path that leaves a state and comes back to it is a state
 * repetition (a loop xx); one that ends in the mirror of where it began, a reflected state
 * repetition (A → A*). Spans are converted back to rows for merging.
 */
function graphMotifs(graph: MotionGraph, m: Matrices, offset: number, step: number): Span[] {
  const row = (f: number) => Math.min(m.n - 1, Math.max(0, Math.round((f - offset) / step)));
  const byId = new Map(graph.nodes.map((nd) => [nd.id, nd]));
  const out: Span[] = [];
  for (const e of graph.edges) {
    const from = byId.get(e.from)!;
    let label: MotifLabel | null = null;
    if (e.from === e.to) label = 'state-repetition';
    else if (from.mirrorOf === e.to) label = 'reflected-state-repetition';
    if (!label) continue;
    // The evidence: how close the traversal's end comes to its start (D), or to its mirror (D*).
    const M = label === 'state-repetition' ? m.D : m.Dstar;
    for (const s of e.spans) {
      const a = row(s.from);
      const b = row(s.to);
      out.push({ label, a, b, evidence: M[a * m.n + b]! });
    }
  }
  return mergeSpans(out, 0);
}

/** A label is dominant when its motifs cover at least this share of the clip. */
const DOMINANT = 0.2;

/**
 * Whole-clip classification: the Z/Z* motifs and stillness covering at least a fifth of the
 * clip, by the share they cover; when none does, the plain motifs that do (e.g. a single jump:
 * symmetric path, path reversal); none at all when nothing covers a fifth.
 */
function classify(spans: Span[], n: number, symmetric: Uint8Array, fps: number): Classification {
  let sym = 0;
  for (let i = 0; i < n; i++) sym += symmetric[i]!;
  const symmetricFraction = n > 0 ? round3(sym / n) : 0;
  const cover = new Map<MotifLabel, number>();
  const periods = new Map<MotifLabel, { p: number; w: number }[]>();
  for (const s of spans) {
    const len = s.b - s.a + 1;
    cover.set(s.label, (cover.get(s.label) ?? 0) + len);
    if (s.period !== undefined && PERIODIC.has(s.label)) {
      const l = periods.get(s.label) ?? [];
      l.push({ p: s.period, w: len });
      periods.set(s.label, l);
    }
  }
  const rank = (pred: (l: MotifLabel) => boolean) =>
    [...cover.entries()]
      .filter(([l, c]) => pred(l) && c >= DOMINANT * n)
      .sort((a, b) => b[1] - a[1] || a[0].localeCompare(b[0]));
  let ranked = rank((l) => isFamily(l) || l === 'stillness');
  if (ranked.length === 0) ranked = rank(() => true);
  const labels = ranked.map(([l]) => l);
  let period_s: number | null = null;
  for (const l of labels) {
    const ps = periods.get(l);
    if (!ps || ps.length === 0) continue;
    // Coverage-weighted median period.
    ps.sort((a, b) => a.p - b.p);
    const total = ps.reduce((s, x) => s + x.w, 0);
    let acc = 0;
    for (const x of ps) { acc += x.w; if (acc >= total / 2) { period_s = round3(x.p / fps); break; } }
    break;
  }
  return { labels, period_s, symmetricFraction };
}
