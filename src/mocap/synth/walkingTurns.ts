/**
 * Walking with turns: the synthesiser's walk, steered on the floor by a fixed programme of
 * straight stretches and left and right curves, so that its motion graph offers choices — each
 * step (a path A → A* or A* → A) is straight, curves left or curves right (docs/synthesis.md §8).
 *
 * Only the heading and the place on the floor change; the pose in the body frame is the straight
 * walk's, so Ψ (which leaves heading and position out) is exactly the straight walk's and so is
 * the motion graph — its traversals differ only in their root displacement and heading change.
 *
 * How the body turns without its feet sliding: the heading changes only while exactly one foot
 * is on the floor, about the vertical through that foot's contact point (the ball, or the heel
 * while the foot rolls onto it), as a person pivots on the stance foot. The turn of each step is
 * spread over its single support by a raised cosine, so the turn rate starts and ends at zero.
 */
import { DEG } from '../../lib/constants';
import { qaxis, qmul, qrotate, type Vec3 } from '../quat';
import { FOOT } from './skeleton';
import type { BodyFrame } from './body';
import type { SynthPlan, SynthPlanParams } from './plan';
import { walking } from './walking';

/** Heading change per step in a curve, degrees (a turning circle of about 1.2 m at 0.65 m a step). */
export const TURN_PER_STEP_DEG = 45;

/** The programme, repeated: gait cycles and the turn per step (+ left, − right, 0 straight). */
const PROGRAMME: ReadonlyArray<{ cycles: number; turn: number }> = [
  { cycles: 2, turn: 0 }, { cycles: 2, turn: 1 }, { cycles: 1, turn: 0 }, { cycles: 2, turn: -1 },
  { cycles: 1, turn: 1 }, { cycles: 1, turn: -1 }, { cycles: 1, turn: 0 },
];

type PlanExpected = ReturnType<SynthPlan['expected']>;

/** The pivot schedule is integrated at 1200 Hz and interpolated to the clip's frames. */
const GRID_HZ = 1200;
/** A contact point is on the floor under this height (m) and moving slower than this (m/s). */
const FLOOR_EPS = 0.002;
const STILL_SPEED = 0.02;
/** Gaps in a support shorter than this many grid steps (30 ms) are bridged. */
const BRIDGE = 36;

/** Turn per step (degrees) of the programme at time t. */
function turnAt(t: number, period: number): number {
  const total = PROGRAMME.reduce((s, p) => s + p.cycles, 0) * period;
  let u = t - Math.floor(t / total) * total;
  for (const p of PROGRAMME) {
    if (u < p.cycles * period) return p.turn * TURN_PER_STEP_DEG;
    u -= p.cycles * period;
  }
  return 0;
}

/** World point of a body-frame point of a frame (the encoder's convention: x' = c x + s z, z' = −s x + c z). */
function toWorld(f: BodyFrame, p: Vec3): Vec3 {
  const c = Math.cos(f.heading);
  const s = Math.sin(f.heading);
  return [f.originX + c * p[0] + s * p[2], p[1], f.originZ - s * p[0] + c * p[2]];
}

/** Ball and heel contact points of one foot, world frame (the right foot is the mirror of the left). */
function contacts(f: BodyFrame, side: 0 | 1): [Vec3, Vec3] {
  const leg = side === 0 ? f.legL : f.legR;
  const m = (v: Vec3): Vec3 => (side === 0 ? v : [-v[0], v[1], v[2]]);
  const r = qmul(qaxis(1, leg.yaw * DEG), qaxis(0, leg.pitch * DEG));
  const at = (v: Vec3): Vec3 => {
    const d = qrotate(r, m(v));
    return toWorld(f, [leg.ankle[0] + d[0], leg.ankle[1] + d[1], leg.ankle[2] + d[2]]);
  };
  return [at(FOOT.ball), at(FOOT.heel)];
}

/**
 * The synthesiser's walk steered by the programme: each frame is the straight walk's with its
 * origin and heading moved by the rigid motion T(t) of the floor that pivots about the stance
 * foot.
 */
export function walkingTurns(r: SynthPlanParams): SynthPlan {
  const walk = walking(r);
  const n = Math.ceil(r.duration * GRID_HZ) + 2;
  const dt = 1 / GRID_HZ;
  // The straight walk's contact points on the grid, and which of them rest on the floor.
  const pts = new Float64Array(n * 12);
  for (let k = 0; k < n; k++) {
    const f = walk.frameAt(k * dt);
    const c = [...contacts(f, 0), ...contacts(f, 1)];
    c.forEach((p, q) => pts.set(p, k * 12 + q * 3));
  }
  /** The resting contact point (0 ball, 1 heel) of a foot at grid step k, or −1. */
  const resting = (k: number, side: 0 | 1): number => {
    for (const q of [0, 1]) {
      const o = k * 12 + (side * 2 + q) * 3;
      const a = Math.max(0, k - 1) * 12 + (side * 2 + q) * 3;
      const b = Math.min(n - 1, k + 1) * 12 + (side * 2 + q) * 3;
      const span = (Math.min(n - 1, k + 1) - Math.max(0, k - 1)) * dt;
      const speed = Math.hypot(pts[b]! - pts[a]!, pts[b + 2]! - pts[a + 2]!) / span;
      if (pts[o + 1]! < FLOOR_EPS && speed < STILL_SPEED) return q;
    }
    return -1;
  };
  // Single support: exactly one foot resting. Each run of it carries one step's turn.
  const pivotSide = new Int8Array(n).fill(-1);
  for (let k = 0; k < n; k++) {
    const l = resting(k, 0) >= 0;
    const rr = resting(k, 1) >= 0;
    if (l !== rr) pivotSide[k] = l ? 0 : 1;
  }
  // T(t): heading psi and translation (tx, tz), new = R(psi)·straight + t.
  const psi = new Float64Array(n);
  const tx = new Float64Array(n);
  const tz = new Float64Array(n);
  let k = 0;
  while (k < n) {
    if (pivotSide[k]! < 0) { if (k > 0) { psi[k] = psi[k - 1]!; tx[k] = tx[k - 1]!; tz[k] = tz[k - 1]!; } k++; continue; }
    const side = pivotSide[k]! as 0 | 1;
    // A support is one run even where the contact hands over from heel to ball for a moment.
    let e = k;
    for (let g = k + 1; g < n && g - e <= BRIDGE; g++) {
      if (pivotSide[g] === side) e = g;
      else if (pivotSide[g] !== -1) break;
    }
    const len = e - k + 1;
    const turn = turnAt(((k + e) / 2) * dt, r.period) * DEG;
    for (let j = k; j <= e; j++) {
      let p = j > 0 ? psi[j - 1]! : 0;
      let x = j > 0 ? tx[j - 1]! : 0;
      let z = j > 0 ? tz[j - 1]! : 0;
      const q = resting(j, side);
      // Raised cosine over the support: the steps' weights sum to 1, zero rate at both ends.
      const dpsi = (turn * (1 - Math.cos((2 * Math.PI * (j - k + 0.5)) / len))) / len;
      if (q >= 0 && dpsi !== 0) {
        const o = j * 12 + (side * 2 + q) * 3;
        const c = Math.cos(p);
        const s = Math.sin(p);
        // The pivot where T has put the contact point; T is turned about it by dpsi.
        const px = c * pts[o]! + s * pts[o + 2]! + x;
        const pz = -s * pts[o]! + c * pts[o + 2]! + z;
        const cd = Math.cos(dpsi);
        const sd = Math.sin(dpsi);
        const rx = x - px;
        const rz = z - pz;
        x = cd * rx + sd * rz + px;
        z = -sd * rx + cd * rz + pz;
        p += dpsi;
      }
      psi[j] = p; tx[j] = x; tz[j] = z;
    }
    k = e + 1;
  }
  const at = (a: Float64Array, t: number): number => {
    const u = Math.min(n - 1, Math.max(0, t * GRID_HZ));
    const i = Math.min(n - 2, Math.floor(u));
    return a[i]! + (a[i + 1]! - a[i]!) * (u - i);
  };
  return {
    frameAt(t) {
      const f = walk.frameAt(t);
      const p = at(psi, t);
      const c = Math.cos(p);
      const s = Math.sin(p);
      return { ...f, originX: c * f.originX + s * f.originZ + at(tx, t), originZ: -s * f.originX + c * f.originZ + at(tz, t), heading: f.heading + p };
    },
    expected(fps, nFrames) {
      // The programme's stretches, as labelled spans of frames.
      const segments: PlanExpected['segments'] = [];
      for (let i = 0; i < nFrames; i++) {
        const turn = turnAt(i / fps, r.period);
        const label = turn > 0 ? 'left' : turn < 0 ? 'right' : 'straight';
        const last = segments[segments.length - 1];
        if (last && last.label === label) last.to = i + 1;
        else segments.push({ label, from: i, to: i + 1 });
      }
      return { ...walk.expected(fps, nFrames), segments };
    },
  };
}
