/**
 * Steering within limits (docs/synthesis.md §4.3–4.4): the bounded turn a path may be bent by at
 * a transition, and whether a model can steer at all — how fast its cycles of paths can turn the
 * figure left and right, which decides whether a target behind it can be reached.
 */
import { inBody, wrapAngle } from './floor';
import type { SynthesisModel } from './model';
import type { SynthesisPath } from './paths';

/** A path moving the root less than this (metres) is still: turning it steers nothing. */
export const STILL_MOVE_M = 0.05;

export function moves(p: SynthesisPath): boolean {
  return Math.hypot(p.move[0], p.move[1]) >= STILL_MOVE_M;
}

/**
 * The turn (radians, |turn| ≤ maxTurn) to bend path p by, started at heading `heading`, toward
 * the workspace feature f = x_target − x(t) (floor frame). The bend turns the figure's direction
 * of travel toward the target; its displacement turns by about half of it, so a path already
 * pointing at the target needs none and keeps the larger Markov weight.
 *
 * With a bounded turn the figure curves at best on a circle of radius `radius` (a typical path's
 * length over the largest turn); a target inside that circle, beside the figure and closer than
 * the circle lets it come, would be circled for ever. The bend is then withheld and the figure
 * walks on until the target lies outside the circle it can turn on — the shortest way to a point
 * for a vehicle with a turning limit.
 */
export function steeringTurn(p: SynthesisPath, heading: number, f: [number, number], maxTurn: number, radius: number, reach: number): number {
  if (!(maxTurn > 0) || !moves(p)) return 0;
  // The target in the frame of the path's own direction of travel (lateral a, ahead b).
  const travel = heading + Math.atan2(p.move[0], p.move[1]);
  const [a, b] = inBody(travel, f[0], f[1]);
  if (Math.hypot(Math.abs(a) - radius, b) < radius - reach) return 0;
  const want = wrapAngle(Math.atan2(a, b));
  return Math.max(-maxTurn, Math.min(maxTurn, want));
}

/**
 * How much wider the figure really turns than the estimate below: the estimate has every path
 * bent by the full limit, but the Markov choice and the paths' own turns slow the turning down.
 * Measured on the test clips (docs/synthesis.md §4.4): at 1 a target beside the figure is
 * circled for ever on 131_01 (2 of 10 runs arrive); at 1.5 every walking clip arrives 10 of 10.
 */
const TURN_MARGIN = 1.5;

/** The radius of the tightest circle bends of at most maxTurn per path can keep the figure on: a typical moving path's length over maxTurn. */
export function turningRadius(model: SynthesisModel, maxTurn: number): number {
  const lengths = model.paths.filter(moves).map((p) => Math.hypot(p.move[0], p.move[1]));
  if (!(maxTurn > 0) || lengths.length === 0) return Infinity;
  return (TURN_MARGIN * lengths.reduce((s, x) => s + x, 0)) / lengths.length / maxTurn;
}

export interface SteeringReport {
  /** Some path moves the root (≥ 5 cm). */
  moves: boolean;
  /** The fastest the figure can keep turning left and right through cycles of paths, degrees per second. */
  leftDegPerS: number;
  rightDegPerS: number;
  /** It can turn round (180°) either way within the time given. */
  canSteer: boolean;
  message: string;
}

/**
 * How fast cycles of paths can turn the figure: the largest mean turn rate Σ(turn_j + bend) /
 * Σ duration_j over cycles of the path adjacency (a maximum-ratio cycle, found by bisection on
 * the rate with Bellman–Ford over the states), each moving path bent by the most allowed.
 */
export function steeringReport(model: SynthesisModel, maxTurnDeg: number, seconds: number): SteeringReport {
  const maxTurn = (maxTurnDeg * Math.PI) / 180;
  const paths = model.paths;
  const anyMove = paths.some(moves);
  const rate = (sign: 1 | -1) => maxCycleRate(model, (p) => sign * p.turn + (moves(p) ? maxTurn : 0));
  const left = (rate(1) * 180) / Math.PI;
  const right = (rate(-1) * 180) / Math.PI;
  const need = 180 / seconds;
  const canSteer = anyMove && left >= need && right >= need;
  const fmt = (x: number) => `${Math.max(0, x).toFixed(x < 10 ? 1 : 0)}°/s`;
  let message: string;
  if (paths.length === 0) message = 'cannot walk: no path of the motion graph can follow another';
  else if (!anyMove) message = `cannot move: no path moves the root more than ${STILL_MOVE_M * 100} cm`;
  else if (canSteer) message = `steers: turns up to ${fmt(left)} left and ${fmt(right)} right`;
  else {
    message = `cannot steer at these settings: it turns at most ${fmt(left)} left and ${fmt(right)} right, ` +
      `too little to turn round in ${seconds} s` + (maxTurnDeg > 0 ? '; allow a larger turn per path' : '; allow a turn per path (max turn)');
  }
  return { moves: anyMove, leftDegPerS: left, rightDegPerS: right, canSteer, message };
}

/** The largest Σ w / Σ duration over cycles (radians per second), or −∞ when there is no cycle. */
function maxCycleRate(model: SynthesisModel, w: (p: SynthesisPath) => number): number {
  const ids = [...new Set(model.paths.flatMap((p) => [p.from, p.to]))];
  const at = new Map(ids.map((s, i) => [s, i]));
  const arcs = model.paths.map((p) => ({ u: at.get(p.from)!, v: at.get(p.to)!, w: w(p), t: Math.max(1e-6, p.duration_s) }));
  if (arcs.length === 0) return -Infinity;
  // Is there a cycle with Σ (w − λ t) > 0? Longest-path relaxation that keeps improving.
  const positive = (lambda: number): boolean => {
    const dist = new Float64Array(ids.length);
    for (let round = 0; round <= ids.length; round++) {
      let changed = false;
      for (const a of arcs) {
        const d = dist[a.u]! + a.w - lambda * a.t;
        if (d > dist[a.v]! + 1e-12) { dist[a.v] = d; changed = true; }
      }
      if (!changed) return false;
    }
    return true;
  };
  let lo = Math.min(...arcs.map((a) => a.w / a.t)) - 1;
  let hi = Math.max(...arcs.map((a) => a.w / a.t)) + 1;
  if (!positive(lo)) return -Infinity;
  for (let k = 0; k < 40; k++) {
    const mid = (lo + hi) / 2;
    if (positive(mid)) lo = mid; else hi = mid;
  }
  return lo;
}
