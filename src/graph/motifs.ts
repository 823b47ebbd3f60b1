/**
 * From the plot's readings to the motifs of chapter 3.2–3.4 as time spans, and the
 * whole-clip classification.
 *
 * The Z/Z* motifs (cycles and palindromes, symmetric / asymmetric / anti-) are exclusive:
 * each frame gets at most one, by precedence — a path that keeps reversing is palindromic
 * even though it also repeats; a mirrored reversal (through a symmetric pose) makes it
 * anti-palindromic. The plain-Z motifs (stillness, path repetition, path reversal, symmetric
 * path, state repetitions) are listed wherever they occur and may overlap anything.
 * Indices here are 0-based frame rows; the caller maps them to file frames.
 */
import type { MotifLabel, Ridge } from './types';
import type { Matrices, TurningPoint } from './signals';
import { median as medianOf } from '../similarity/sensitivity';

export interface Span {
  label: MotifLabel;
  a: number;
  b: number;
  /** Frames. */
  period?: number;
  /** Distance of the evidence (a line's mean D or D*, a dwell's spread), for the score. */
  evidence?: number;
}

/**
 * The brightness of a signal at distance d in the plot drawn at the proximity τ = d(θ½):
 * Z = exp(−β d) with β = ln 2 / τ, so 1 for an exact match and ½ at the proximity limit.
 */
export function brightness(d: number, tau: number): number {
  return Math.round(1000 * Math.pow(2, -Math.max(0, d) / tau)) / 1000;
}

const FAMILY: ReadonlySet<MotifLabel> = new Set<MotifLabel>([
  'symmetric-cycle', 'asymmetric-cycle', 'symmetric-palindrome', 'asymmetric-palindrome',
  'anti-phase-cycle', 'anti-palindrome',
]);
export const isFamily = (l: MotifLabel) => FAMILY.has(l);
export const PERIODIC: ReadonlySet<MotifLabel> = FAMILY;

const enum Fam { None = 0, Cycle, Palindrome, AntiPalindrome }

export interface FamilyInput {
  m: Matrices;
  tau: number;
  ridges: Ridge[];
  turning: TurningPoint[];
  symmetric: Uint8Array;
  /** Bridge gaps up to this many frames between runs of the same label. */
  gap: number;
  /** Drop runs shorter than this many frames. */
  minRun: number;
  /** Stillness spans [a, b]: dwells that may belong to a cycle (a stance between moves). */
  still: [number, number][];
  /** Two states closer than this are one (the cluster tolerance). */
  sameState: number;
}

/**
 * Smallest lag of the parallel ridges of the given colours covering each frame (∞ if none);
 * a ridge whose loop is mostly `crosshatch` frames (recurring reversals) covers none.
 */
function parallelCover(n: number, ridges: Ridge[], colours: ReadonlySet<Ridge['colour']>, crosshatch: Uint8Array): Float64Array {
  const lag = new Float64Array(n).fill(Infinity);
  // Prefix sums of the crosshatch frames, to count them inside a loop.
  const cum = new Int32Array(n + 1);
  for (let i = 0; i < n; i++) cum[i + 1] = cum[i]! + crosshatch[i]!;
  for (const r of ridges) {
    if (r.kind !== 'parallel' || !colours.has(r.colour)) continue;
    const loopA = Math.max(0, r.i0);
    const loopB = Math.min(n, r.j0);
    if (loopB > loopA && cum[loopB]! - cum[loopA]! > LOOP_CROSSHATCH * (loopB - loopA)) continue;
    // The two copies and the stretch between them: the path from the first copy's start to
    // the second copy's end goes round once.
    const a = Math.max(0, r.i0);
    const b = Math.min(n - 1, r.j1);
    for (let i = a; i <= b; i++) if (r.lag < lag[i]!) lag[i] = r.lag;
  }
  return lag;
}

/**
 * A motion cycle is a loop traversed again (thesis 3.4.3: the path ends where it started, and
 * the cycle is repeated). A parallel line whose loop — the frames from its first copy's start to
 * its second copy's — is mostly another motif's crosshatch (recurring reversals) is a path met
 * again after a sequence of other movements (an exercise routine coming back to its first
 * pose, 14_20's jumping-jack poses 33–37 s later), a path repetition, not a repeated cycle:
 * its frames are not a cycle's. Half: the loop is mostly the other motif.
 */
const LOOP_CROSSHATCH = 0.5;

/**
 * What a run was read from, as a distance: the mean error of its turning points (palindromes:
 * how closely the path retraces itself, or its mirror), else the depth of the parallel lines
 * covering it (cycles: how closely the path repeats).
 */
function runEvidence(f: FamilyInput, a: number, b: number, code: Fam): number {
  const tps = f.turning.filter((p) => p.t >= a && p.t <= b && (code === Fam.AntiPalindrome || !p.mirrored));
  if (code !== Fam.Cycle && tps.length) return median(tps.map((p) => p.error))!;
  const depths: number[] = [];
  for (const r of f.ridges) {
    if (r.kind !== 'parallel' || r.i0 > b || r.j1 < a) continue;
    depths.push(r.depth);
  }
  return median(depths) ?? f.tau;
}

/** How many of the turning points have frame i within their retraced stretch. */
function reversalCount(n: number, tps: TurningPoint[]): Uint16Array {
  const c = new Uint16Array(n);
  for (const p of tps) {
    const a = Math.max(0, p.t - p.reach);
    const b = Math.min(n - 1, p.t + p.reach);
    for (let i = a; i <= b; i++) c[i]!++;
  }
  return c;
}

/**
 * An anti-palindromic cycle turns at A and at A* and passes through X̄ between them: half its
 * turning points are mirrored. A palindrome with a stray mirrored one is still a palindrome.
 */
const ANTI_PALINDROME_SHARE = 1 / 3;
/** The turning points a frame's kind of reversal is judged from: two turns and two passes. */
const NEAREST_TURNS = 3;

/**
 * The turning points of a run of reversals, split where the reversals pause: a gap between
 * consecutive turning points over PAUSE times their median spacing ends one crosshatch and
 * starts the next (one exercise, then another). Each group holds the frames up to the middle of
 * the pause after it (`end`, inclusive; the last group has no end).
 */
function reversalGroups(tps: TurningPoint[]): { tps: TurningPoint[]; end: number }[] {
  if (tps.length < 3) return [{ tps, end: Infinity }];
  const gaps: number[] = [];
  for (let k = 1; k < tps.length; k++) gaps.push(tps[k]!.t - tps[k - 1]!.t);
  const limit = PAUSE * median(gaps)!;
  const out: { tps: TurningPoint[]; end: number }[] = [];
  let cur: TurningPoint[] = [tps[0]!];
  for (let k = 1; k < tps.length; k++) {
    if (gaps[k - 1]! > limit) {
      out.push({ tps: cur, end: (tps[k - 1]!.t + tps[k]!.t) >> 1 });
      cur = [];
    }
    cur.push(tps[k]!);
  }
  out.push({ tps: cur, end: Infinity });
  return out;
}
/** A pause in the reversals: a gap over twice their median spacing. */
const PAUSE = 2;

/** Median of the finite values; undefined when there are none (no ridge, no period). */
function median(values: number[]): number | undefined {
  const v = values.filter(Number.isFinite);
  return v.length === 0 ? undefined : medianOf(v);
}

/** Runs of equal non-zero codes, with gaps of up to `gap` frames bridged. */
function runs(code: Uint8Array, gap: number): { code: number; a: number; b: number }[] {
  const out: { code: number; a: number; b: number }[] = [];
  let i = 0;
  const n = code.length;
  while (i < n) {
    const c = code[i]!;
    if (c === 0) { i++; continue; }
    let b = i;
    let j = i + 1;
    while (j < n) {
      if (code[j] === c) { b = j; j++; continue; }
      // Look past a short gap for the same code.
      let k = j;
      while (k < n && k - b <= gap && code[k] !== c) k++;
      if (k < n && k - b <= gap && code[k] === c) { j = k; continue; }
      break;
    }
    out.push({ code: c, a: i, b });
    i = b + 1;
  }
  return out;
}

/**
 * The exclusive Z/Z* motifs. Per frame, by precedence: within a mirrored reversal (the path
 * comes back as its own mirror through a symmetric pose) → anti-palindrome; within recurring
 * reversals → palindrome; a repeated path (a parallel ridge in Z
 * or Z*) → cycle; a single reversal → palindrome. A cycle run whose mirrored path mostly
 * comes back sooner than the path itself (cyan ridges at a smaller lag than the red, e.g.
 * walking: P/2 against P) is anti-phase; other runs are symmetric or asymmetric by the share
 * of symmetric poses in them.
 */
export function familyMotifs(f: FamilyInput): Span[] {
  const { n } = f.m;
  const ordinary = f.turning.filter((p) => !p.mirrored);
  const mirrored = f.turning.filter((p) => p.mirrored);
  const rev = reversalCount(n, ordinary);
  const mrev = reversalCount(n, mirrored);
  const deep = reversalCount(n, mirrored.filter((p) => p.deep));
  // Frames of recurring reversals (or of a deep pass): the crosshatch itself. A shallow pass
  // alone is no reversal: a walker passes as near symmetric (its hips swing as sines, nearly
  // time-symmetric); it is one between turns at A and A*.
  const recurring = new Uint8Array(n);
  for (let i = 0; i < n; i++) if (deep[i]! >= 1 || (rev[i]! >= 1 && rev[i]! + mrev[i]! >= 2)) recurring[i] = 1;
  // Which frames are a cycle's: lines whose loops are not mostly crosshatch.
  const cycleRed = parallelCover(n, f.ridges, new Set(['red', 'white']), recurring);
  const cycleCyan = parallelCover(n, f.ridges, new Set(['cyan']), recurring);
  // Every line's lag, for the period of any run (a palindrome repeats too).
  const none = new Uint8Array(n);
  const red = parallelCover(n, f.ridges, new Set(['red', 'white']), none);
  const cyan = parallelCover(n, f.ridges, new Set(['cyan']), none);
  // 1. Per frame: reversals (a deep pass, or recurring ones), else a repeated path, else a
  // single reversal.
  const code = new Uint8Array(n);
  for (let i = 0; i < n; i++) {
    let c = Fam.None;
    if (recurring[i]) c = Fam.Palindrome;
    else if (Number.isFinite(cycleRed[i]!) || Number.isFinite(cycleCyan[i]!)) c = Fam.Cycle;
    else if (rev[i]! >= 1) c = Fam.Palindrome;
    code[i] = c;
  }
  // A single reversal beside recurring ones belongs to them (the crosshatch goes on to the
  // clip's last turn), not to the cycle its parallel lines also show. Only beside recurring
  // ones: a single reversal of a whole set of cycles (arm circles turned the other way) leaves
  // each cycle a cycle.
  const turns = (i: number) => rev[i]! + deep[i]! >= 1;
  const seeded = recurring.slice();
  for (let i = 1; i < n; i++) {
    if (!seeded[i - 1] || seeded[i]) continue;
    if (code[i] === Fam.Cycle && turns(i)) code[i] = Fam.Palindrome;
    if (code[i] === Fam.Palindrome) seeded[i] = 1;
  }
  const seededBack = recurring.slice();
  for (let i = n - 2; i >= 0; i--) {
    if (!seededBack[i + 1] || seededBack[i]) continue;
    if (code[i] === Fam.Cycle && turns(i)) code[i] = Fam.Palindrome;
    if (code[i] === Fam.Palindrome) seededBack[i] = 1;
  }
  extendOverDwells(f, code);
  // 2. Reversals are anti-palindromic where turns at A and A* alternate with mirrored passes
  // through X̄ (the red and the cyan crosshatch 180° out of phase, thesis Fig. 66): a frame is,
  // when a quarter of the turning points nearest to it in its run are mirrored — judged
  // locally, so that squats beside a jog in one take stay symmetric palindromes. Elsewhere only
  // the stretches of clear passes are (the side kicks' turn).
  for (const r of runs(code, f.gap)) {
    if (r.code !== Fam.Palindrome) continue;
    const all = f.turning.filter((p) => p.t >= r.a && p.t <= r.b);
    const groups = reversalGroups(all);
    for (let i = r.a; i <= r.b; i++) {
      const tps = groups.find((g) => i <= g.end)?.tps ?? all;
      const near = tps.slice().sort((x, y) => Math.abs(x.t - i) - Math.abs(y.t - i)).slice(0, NEAREST_TURNS);
      const share = near.length ? near.filter((p) => p.mirrored).length / near.length : 0;
      if (share >= ANTI_PALINDROME_SHARE || deep[i]! >= 1) code[i] = Fam.AntiPalindrome;
    }
  }
  const out: Span[] = [];
  for (const r of runs(code, f.gap)) {
    if (r.b - r.a + 1 < f.minRun) continue;
    let sym = 0;
    for (let i = r.a; i <= r.b; i++) sym += f.symmetric[i]!;
    const symmetric = sym >= 0.5 * (r.b - r.a + 1);
    const redLags0: number[] = [];
    for (let i = r.a; i <= r.b; i++) redLags0.push(red[i]!);
    const P0 = median(redLags0) ?? (median(Array.from(cyan.subarray(r.a, r.b + 1))) ?? NaN) * 2;
    const P = Number.isFinite(P0) ? lagPeriod(f.m, r.a, r.b, P0) ?? P0 : P0;
    const antiPhase = Number.isFinite(P) && isAntiPhase(f.m, f.tau, r.a, r.b, P);
    const redLags: number[] = [];
    const cyanLags: number[] = [];
    for (let i = r.a; i <= r.b; i++) { redLags.push(red[i]!); cyanLags.push(cyan[i]!); }
    let period = Number.isFinite(P) && median(redLags) !== undefined ? P : median(redLags);
    const half = median(cyanLags);
    let label: MotifLabel;
    switch (r.code as Fam) {
      case Fam.AntiPalindrome: label = 'anti-palindrome'; break;
      case Fam.Palindrome: label = symmetric ? 'symmetric-palindrome' : 'asymmetric-palindrome'; break;
      default: label = antiPhase ? 'anti-phase-cycle' : symmetric ? 'symmetric-cycle' : 'asymmetric-cycle';
    }
    // A mirrored half period without a full one in view (a clip under one cycle long).
    if ((label === 'anti-phase-cycle' || label === 'anti-palindrome') && period === undefined && half !== undefined) period = 2 * half;
    if (period === undefined) period = reversalPeriod(f.turning, r.a, r.b);
    const span: Span = { label, a: r.a, b: r.b, evidence: runEvidence(f, r.a, r.b, r.code as Fam) };
    if (period !== undefined) span.period = period;
    out.push(span);
  }
  return out;
}

/**
 * A cycle whose phrase starts or ends in a dwell (a karate stance before the first move, after
 * the last) covers that dwell too: the still state is one of the cycle's, the path repeats from
 * it; so does a run of reversals that sets out from its standing state (toe touches).  Parallel ridges inside a flat block of similar poses are fragments (the row minima
 * wander), so the ridge coverage alone stops short of the block's ends.
 */
function extendOverDwells(f: FamilyInput, code: Uint8Array): void {
  const { D, n } = f.m;
  // The dwell ends (or starts) at most one move away from the run: half a second.
  const reach = Math.round(f.gap * 2.5);
  for (const r of runs(code, f.gap)) {
    if (r.code !== Fam.Cycle && r.code !== Fam.Palindrome) continue;
    // Does the cycle come back to the still state (its middle frame t) outside the dwell?
    const step = Math.max(1, Math.floor((r.b - r.a) / 400));
    const recurs = (t: number, a: number, b: number) => {
      for (let u = r.a; u <= r.b; u += step) if ((u < a || u > b) && D[t * n + u]! <= f.sameState) return true;
      return false;
    };
    let lo = r.a;
    let hi = r.b;
    // Dwells one after another (a stance read as several still spans) extend the run in turn.
    for (const [a, b] of f.still) {
      if (b >= hi && a <= hi + reach && a > lo && recurs((a + b) >> 1, a, b)) hi = b;
    }
    for (const [a, b] of [...f.still].reverse()) {
      if (a <= lo && b >= lo - reach && b < hi && recurs((a + b) >> 1, a, b)) lo = a;
    }
    for (let i = lo; i <= hi; i++) if (code[i] === Fam.None) code[i] = r.code;
  }
}

/**
 * A cycle or a run of reversals also covers the frames next to it whose pose it comes back to:
 * the stance a drill starts from and returns to, the standing pose toe touches set out from.
 * The path is at a state of the motif there (thesis 3.2: a state is where the path returns): a
 * pose within the drift of a state's returns (RETURN_DRIFT, in distance) of a frame of the
 * motif, after the path has left it, recurs. Frames another Z/Z* motif reads are left to it; a
 * stance the motif never returns to (a ready stance before a drill) stays outside. Applied to
 * the motifs once the graph is built: it adds frames to a motif, not states or paths.
 */
export function extendOverReturns(spans: Span[], m: Matrices, sameState: number): Span[] {
  const { D, n } = m;
  const tol = RETURN_DRIFT * sameState;
  const covered = new Uint8Array(n);
  for (const s of spans) if (isFamily(s.label)) covered.fill(1, Math.max(0, s.a), Math.min(n, s.b + 1));
  return spans.map((s0) => {
    if (!isFamily(s0.label)) return s0;
    const s = { ...s0 };
    // Does the motif come back to the pose of row i, once the path has left it? Scanned from
    // the motif's end nearest to i, every row (the same forwards and backwards in time).
    const recurs = (i: number) => {
      const row = i * n;
      let left = false;
      const [from, to, dir] = i < s.a ? [s.a, s.b, 1] : [s.b, s.a, -1];
      for (let u = from; dir > 0 ? u <= to : u >= to; u += dir) {
        if (D[row + u]! > tol) left = true;
        else if (left) return true;
      }
      return false;
    };
    while (s.a > 0 && !covered[s.a - 1] && recurs(s.a - 1)) covered[--s.a] = 1;
    while (s.b < n - 1 && !covered[s.b + 1] && recurs(s.b + 1)) covered[++s.b] = 1;
    return s;
  });
}
/** A state's returns drift up to 1.5 × the cluster tolerance in angle (2.25 in distance). */
const RETURN_DRIFT = 2.25;

/** median_i M(i, i+k) over rows i in [a, b − k], at most ~200 rows. */
function lagProfileAt(M: Float32Array, n: number, a: number, b: number, k: number, buf: number[]): number {
  buf.length = 0;
  const stride = Math.max(1, Math.floor((b - a + 1 - k) / 200));
  for (let i = a; i + k <= b && i + k < n; i += stride) buf.push(M[i * n + i + k]!);
  return median(buf) ?? Infinity;
}

/**
 * The period of a run from its lag profile r(k) = median_i D(i, i+k) (docs/motion-graphs.md §3): the
 * first deep minimum after the identity lobe (under half of the profile's peak so far),
 * looked for up to 1.6 × the ridges' lag `hint`, refined to a fraction of a frame by a
 * parabola through the minimum and its neighbours.
 */
export function lagPeriod(m: Matrices, a: number, b: number, hint: number): number | undefined {
  const { D, n } = m;
  const K = Math.min(Math.floor(0.75 * (b - a)), Math.ceil(1.6 * hint));
  if (K < 3) return undefined;
  const buf: number[] = [];
  const r = new Float64Array(K + 2);
  for (let k = 0; k <= K + 1 && k < n; k++) r[k] = lagProfileAt(D, n, a, b, k, buf);
  let peak = 0;
  for (let k = 1; k <= K; k++) {
    if (r[k]! > peak) peak = r[k]!;
    if (k >= 0.4 * hint && r[k]! <= 0.5 * peak && r[k]! <= r[k - 1]! && r[k]! <= r[k + 1]!) {
      const den = r[k - 1]! - 2 * r[k]! + r[k + 1]!;
      const shift = den > 0 ? (0.5 * (r[k - 1]! - r[k + 1]!)) / den : 0;
      return k + Math.max(-0.5, Math.min(0.5, shift));
    }
  }
  return undefined;
}

/**
 * Anti-phase test on the lag profiles of a run (docs/motion-graphs.md §3): r(k) = median_i D(i, i+k) and
 * r*(k) the same of D*. In anti-phase motion the mirrored path comes back half a period on:
 * r* dips near P/2 to well under r there (cyan stripes between the red), and well under its
 * own level elsewhere. A limp breaks this; a symmetric cycle has r* ≈ r.
 */
export function isAntiPhase(m: Matrices, tau: number, a: number, b: number, P: number): boolean {
  const { D, Dstar, n } = m;
  const k0 = Math.max(1, Math.floor(0.3 * P));
  const k1 = Math.ceil(0.7 * P);
  if (b - a < k1) return false;
  const rows = b - a + 1;
  const stride = Math.max(1, Math.floor(rows / 200));
  let best = Infinity;
  let bestR = Infinity;
  let peak = 0;
  const vs: number[] = [];
  const ws: number[] = [];
  for (let k = 1; k <= Math.min(Math.ceil(P), b - a); k++) {
    vs.length = 0;
    ws.length = 0;
    for (let i = a; i + k <= b && i + k < n; i += stride) { vs.push(Dstar[i * n + i + k]!); ws.push(D[i * n + i + k]!); }
    const rs = median(vs)!;
    if (rs > peak) peak = rs;
    if (k >= k0 && k <= k1 && rs < best) { best = rs; bestR = median(ws)!; }
  }
  return best <= tau && best <= ANTI_PHASE_RATIO * bestR && best <= ANTI_PHASE_RATIO * peak;
}

/** r*(P/2) against r(P/2) and against r*'s own peak; walking trials measure 0.18–0.47. */
export const ANTI_PHASE_RATIO = 0.6;

/** Twice the median spacing of the ordinary turning points inside [a, b] (X → Y → X). */
function reversalPeriod(tps: TurningPoint[], a: number, b: number): number | undefined {
  const ts = tps.filter((p) => !p.mirrored && p.t >= a && p.t <= b).map((p) => p.t);
  if (ts.length < 2) return undefined;
  const gaps: number[] = [];
  for (let k = 1; k < ts.length; k++) gaps.push(ts[k]! - ts[k - 1]!);
  return 2 * median(gaps)!;
}

/**
 * Union of intervals, merged when overlapping or within `gap`; keeps the median period and
 * the length-weighted mean evidence.
 */
export function mergeSpans(spans: Span[], gap: number): Span[] {
  const byLabel = new Map<MotifLabel, Span[]>();
  for (const s of spans) {
    const l = byLabel.get(s.label);
    if (l) l.push(s); else byLabel.set(s.label, [s]);
  }
  const out: Span[] = [];
  for (const [label, list] of byLabel) {
    list.sort((x, y) => x.a - y.a);
    let cur: Span | null = null;
    let periods: number[] = [];
    let ev = 0;
    let w = 0;
    const flush = () => {
      if (!cur) return;
      const p = median(periods);
      const o: Span = { label, a: cur.a, b: cur.b };
      if (p !== undefined) o.period = p;
      if (w > 0) o.evidence = ev / w;
      out.push(o);
    };
    const add = (s: Span) => {
      if (s.evidence === undefined) return;
      const len = s.b - s.a + 1;
      ev += s.evidence * len;
      w += len;
    };
    for (const s of list) {
      if (cur && s.a <= cur.b + gap) {
        cur.b = Math.max(cur.b, s.b);
        if (s.period !== undefined) periods.push(s.period);
      } else {
        flush();
        cur = { label, a: s.a, b: s.b };
        periods = s.period !== undefined ? [s.period] : [];
        ev = 0;
        w = 0;
      }
      add(s);
    }
    flush();
  }
  return out.sort((x, y) => x.a - y.a || x.b - y.b);
}

/** Plain-Z motifs read directly from ridges, turning points, stillness and symmetric runs. */
export function plainMotifs(input: {
  m: Matrices; ridges: Ridge[]; turning: TurningPoint[]; still: [number, number][];
  symmetric: Uint8Array; minRun: number; gap: number; reversalContrast: number;
}): Span[] {
  const { D, Dstar, n } = input.m;
  const spans: Span[] = [];
  // Stillness: the spread of the dwell, its largest D from the middle pose.
  for (const [a, b] of input.still) {
    const t = (a + b) >> 1;
    let spread = 0;
    for (let i = a; i <= b; i++) spread = Math.max(spread, D[t * n + i]!);
    spans.push({ label: 'stillness', a, b, evidence: spread });
  }
  for (const r of input.ridges) {
    if (r.colour === 'cyan') continue;
    if (r.kind === 'parallel') spans.push({ label: 'path-repetition', a: r.i0, b: Math.min(n - 1, r.j1), period: r.lag, evidence: r.depth });
    else if (r.contrast <= input.reversalContrast) spans.push({ label: 'path-reversal', a: r.i0, b: Math.min(n - 1, r.j0), evidence: r.depth });
  }
  for (const p of input.turning) {
    if (p.mirrored) continue;
    spans.push({ label: 'path-reversal', a: Math.max(0, p.t - p.reach), b: Math.min(n - 1, p.t + p.reach), evidence: p.error });
  }
  // Symmetric path: a run of symmetric poses (the white identity axis), as white as its
  // median D*_ii.
  const sym = input.symmetric;
  let i = 0;
  while (i < n) {
    if (!sym[i]) { i++; continue; }
    let b = i;
    while (b + 1 < n && (sym[b + 1] || (b + 2 < n && sym[b + 2]))) b++;
    if (b - i + 1 >= input.minRun) {
      const self: number[] = [];
      for (let k = i; k <= b; k++) self.push(Dstar[k * n + k]!);
      spans.push({ label: 'symmetric-path', a: i, b, evidence: median(self) });
    }
    i = b + 1;
  }
  return mergeSpans(spans, input.gap);
}
