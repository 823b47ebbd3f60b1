/**
 * The Markov controller (docs/conventions.md §9, docs/synthesis.md §4). Path adjacency δ(m_i, n_j); the
 * transition matrix P_ij = E(j) δ(m_i, n_j) / Σ_k E(k) δ(m_i, n_k) with Markov weights
 * E(j) = exp(−β_m |f(α_j) − f(t)|²): the path feature f(α_j) = Δx_j turned to the figure's
 * heading (and bent by its steering turn), the workspace feature f(t) = x_target − x(t).
 * β_m is given as a length scale ℓ in metres, β_m = 1/ℓ²: displacements that miss the
 * target by ℓ more weigh e times less.
 *
 * Modes: `target` steers; `random` is the plain random walk on the graph (E = 1, no turn); `hold`
 * aims at where the figure stands (f(t) = 0) and keeps to still paths (dwells) where the row
 * has any.
 */
import { drawIndex, type Random } from './random';
import { endPose, onFloor, type FloorPose } from './floor';
import { TRACK } from './paths';
import type { SynthesisModel } from './model';
import { steeringTurn, turningRadius } from './steering';

export type DriveMode = 'target' | 'random' | 'hold';

export interface MarkovOptions {
  /** ℓ (metres), β_m = 1/ℓ². */
  lengthScale_m: number;
  /** The most a path may be bent by at a transition, degrees; 0 is the thesis's pure controller. */
  maxTurnDeg: number;
  /** Within this distance of the target (metres) the target is reached. */
  reach_m: number;
}

export const DEFAULT_MARKOV: Readonly<MarkovOptions> = Object.freeze({ lengthScale_m: 0.5, maxTurnDeg: 15, reach_m: 0.5 });

/** Where the walk stands and what it aims at when it chooses a path. */
export interface Situation {
  pose: FloorPose;
  mode: DriveMode;
  /** Floor point (x, z) aimed at in `target` mode. */
  target: [number, number] | null;
}

/** One row of P with the steering turn of every candidate. */
export interface TransitionRow {
  /** Candidate path indices (those starting where the current path ends; all paths at the start). */
  paths: Int32Array;
  /** Their probabilities (sum 1). */
  p: Float64Array;
  /** Their steering turns, radians. */
  turns: Float64Array;
}

/**
 * Where path j starts when it follows path i ending at `pose`: the heading carries on, and the
 * floor position is shifted so that the foot the old path ends standing on stays where it is —
 * the new path's foot lands on the old one's foothold (docs/synthesis.md §5.1). With neither
 * foot on the floor (a jump), and at the first path (i = null), the roots meet.
 */
export function followingStart(model: SynthesisModel, i: number | null, j: number, pose: FloorPose): FloorPose {
  if (i === null) return pose;
  const a = model.paths[i]!.track;
  const b = model.paths[j]!.track;
  const e = a.length - TRACK;
  const side = a[e + 8]! > a[e + 5]! ? 3 : 0;
  if (!(a[e + 5 + side]! > 0)) return pose;
  const [dx, dz] = onFloor(pose.heading, b[3 + side]! - a[e + 3 + side]!, b[4 + side]! - a[e + 4 + side]!);
  return { x: pose.x - dx, z: pose.z - dz, heading: pose.heading };
}

/**
 * ln E(j) and the turn of path j following path i in a situation (the random walk: ln E = 0,
 * no turn). f(α_j) is the displacement path j will make from where the figure stands.
 */
export function markovWeight(model: SynthesisModel, i: number | null, j: number, s: Situation, o: MarkovOptions): { logE: number; turn: number } {
  if (s.mode === 'random') return { logE: 0, turn: 0 };
  const p = model.paths[j]!;
  const beta = 1 / (o.lengthScale_m * o.lengthScale_m);
  const f: [number, number] = s.mode === 'target' && s.target ? [s.target[0] - s.pose.x, s.target[1] - s.pose.z] : [0, 0];
  const maxTurn = (o.maxTurnDeg * Math.PI) / 180;
  const turn = s.mode === 'target' && s.target ? steeringTurn(p, s.pose.heading, f, maxTurn, turningRadius(model, maxTurn), o.reach_m) : 0;
  const e = endPose(p, turn, followingStart(model, i, j, s.pose));
  const gx = e.x - s.pose.x;
  const gz = e.z - s.pose.z;
  const logE = -beta * ((gx - f[0]) ** 2 + (gz - f[1]) ** 2);
  // Hold: a still path (a dwell) wherever the row has one, else the one that moves least.
  return { logE: s.mode === 'hold' && !p.still ? logE - HOLD_PENALTY : logE, turn };
}

/** ln E taken off every moving path in hold mode: e⁻²⁰ ≈ 2·10⁻⁹, so a dwell is all but certain when there is one. */
const HOLD_PENALTY = 20;

/** Row `current` of P (null: the first path, drawn from all paths by the same weights). */
export function transitionRow(model: SynthesisModel, current: number | null, s: Situation, o: MarkovOptions): TransitionRow {
  const paths = current === null ? Int32Array.from(model.paths, (p) => p.index) : model.next[current]!;
  const logE = new Float64Array(paths.length);
  const turns = new Float64Array(paths.length);
  paths.forEach((j, k) => {
    const w = markovWeight(model, current, j, s, o);
    logE[k] = w.logE;
    turns[k] = w.turn;
  });
  return { paths, p: normaliseLogWeights(logE), turns };
}

/** exp(l_k) / Σ exp(l), computed from the largest so that far targets do not underflow every weight. */
export function normaliseLogWeights(logE: Float64Array): Float64Array {
  let max = -Infinity;
  for (const l of logE) max = Math.max(max, l);
  const p = new Float64Array(logE.length);
  let sum = 0;
  for (let k = 0; k < p.length; k++) { p[k] = Math.exp(logE[k]! - max); sum += p[k]!; }
  for (let k = 0; k < p.length; k++) p[k] = p[k]! / sum;
  return p;
}

/**
 * The whole matrix P (n × n, row-major) in one situation: row i as if path i had just ended
 * where the figure stands (E(j) depends on path j and on where the figure is).
 */
export function transitionMatrix(model: SynthesisModel, s: Situation, o: MarkovOptions): Float64Array {
  const n = model.paths.length;
  const P = new Float64Array(n * n);
  for (let i = 0; i < n; i++) {
    const row = transitionRow(model, i, s, o);
    row.paths.forEach((j, k) => { P[i * n + j] = row.p[k]!; });
  }
  return P;
}

/** A path chosen by the walk: which, its turn, where it starts and ends on the floor. */
export interface PlannedPath {
  path: number;
  turn: number;
  start: FloorPose;
  end: FloorPose;
  /** The row it was drawn from. */
  row: TransitionRow;
}

/**
 * The walk on the paths: at the end of each path the next is drawn from row i of P with the
 * seeded random numbers. It knows only floor poses; the player turns plans into frames.
 */
export class MarkovWalk {
  readonly model: SynthesisModel;
  options: MarkovOptions;
  mode: DriveMode = 'target';
  target: [number, number] | null = null;
  /** The path being played (null before the first), and the floor pose where the next one starts. */
  current: number | null = null;
  pose: FloorPose = { x: 0, z: 0, heading: 0 };
  private readonly random: Random;

  constructor(model: SynthesisModel, random: Random, options: Partial<MarkovOptions> = {}) {
    this.model = model;
    this.random = random;
    this.options = { ...DEFAULT_MARKOV, ...options };
  }

  reset(pose: FloorPose): void {
    this.current = null;
    this.pose = { ...pose };
  }

  situation(): Situation {
    return { pose: this.pose, mode: this.mode, target: this.target };
  }

  /** The row the next path will be drawn from. */
  row(): TransitionRow {
    return transitionRow(this.model, this.current, this.situation(), this.options);
  }

  next(): PlannedPath {
    if (this.model.paths.length === 0) throw new RangeError('synthesis: the model has no paths to walk on');
    const row = this.row();
    const k = drawIndex(row.p, this.random);
    const path = row.paths[k]!;
    const turn = row.turns[k]!;
    const start = followingStart(this.model, this.current, path, this.pose);
    const end = endPose(this.model.paths[path]!, turn, start);
    this.current = path;
    this.pose = end;
    return { path, turn, start, end, row };
  }
}
