/**
 * Returns inside long paths (docs/synthesis.md §3). A graph state is a region of the body's
 * configuration space the movement keeps coming back to; where the plot reader anchored no
 * state, a long path may still pass a pose of its own again (a red line parallel to the
 * identity axis: the path repeats) or its mirror image (cyan: anti-phase). A start–walk–stop
 * take reads as start → A → stop with the whole walk one path; its steps are such returns.
 *
 * Each long path is cut at the returns of its best-returning pose R: the frames where it comes
 * back to R (D) or to R's mirror R* (D*) within the proximity θ. The pieces run between R and R*
 * like walking's A ⇄ A*, which is what lets a figure keep walking and steer on such a take.
 */
import { distanceOfAngle } from '../similarity/sensitivity';
import { stateDistance } from '../similarity/reference';
import { mirrorState } from '../mocap/state';
import type { SynthesisSource } from './source';
import type { SynthesisState, Traversal } from './paths';

export interface ReturnOptions {
  /** Proximity of a return, degrees (the plot reader's θ½: "the same place of the plot"). 0 turns the search off. */
  toleranceDeg: number;
  /** Only paths at least this long (seconds) are searched. */
  minPath_s: number;
  /** The shortest loop: a return at least this long after the pose (seconds). */
  minLoop_s: number;
  /** Pieces at least this long (seconds): returns closer to each other or to the path's ends are dropped. */
  minPiece_s: number;
}

export const DEFAULT_RETURNS: Readonly<ReturnOptions> = Object.freeze({ toleranceDeg: 15, minPath_s: 1, minLoop_s: 0.4, minPiece_s: 0.25 });

/** Rows per second at which returns are looked for (then refined at the full rate). */
const SEARCH_FPS = 30;

interface Visit { frame: number; mirrored: boolean }

/**
 * The traversals with every long one cut at its returns, and the states those cuts add (each R
 * with its mirror R*, or one symmetric state). `name` gives each new state's name.
 */
export function splitAtReturns(
  traversals: Traversal[], source: SynthesisSource, options: Partial<ReturnOptions> = {}, name: (symmetric: boolean) => string,
): { traversals: Traversal[]; states: SynthesisState[] } {
  const o = { ...DEFAULT_RETURNS, ...options };
  if (!(o.toleranceDeg > 0)) return { traversals, states: [] };
  const { state } = source;
  const fps = state.fps;
  const J = state.joints.length;
  const mirror = mirrorState(state.psi, state.twin) as Float64Array;
  const pose = (f: number) => state.psi.subarray(f * J * 4, (f + 1) * J * 4);
  const poseW = (f: number) => mirror.subarray(f * J * 4, (f + 1) * J * 4);
  const d = (i: number, j: number) => stateDistance(pose(i), pose(j), state.weights);
  const dStar = (i: number, j: number) => stateDistance(pose(i), poseW(j), state.weights);
  const tol = distanceOfAngle(o.toleranceDeg);
  const symmetricDist = distanceOfAngle(15);
  const step = Math.max(1, Math.round(fps / SEARCH_FPS));
  const minLoop = Math.round(o.minLoop_s * fps);
  const minPiece = Math.round(o.minPiece_s * fps);

  const out: Traversal[] = [];
  const states: SynthesisState[] = [];
  for (const t of traversals) {
    if (t.edge === null || (t.b - t.a) / fps < o.minPath_s) { out.push(t); continue; }
    // The best return: a pair (i, j) inside the path (its ends are states already), j a local
    // minimum of D(i, ·) or D*(i, ·), at least a loop apart.
    let best = Infinity;
    let anchor = -1;
    const lo = t.a + minPiece;
    const hi = t.b - minPiece;
    for (let i = lo; i <= hi - minLoop; i += step) {
      for (let j = i + minLoop; j <= hi; j += step) {
        for (const f of [d, dStar]) {
          const v = f(i, j);
          if (v < best && v <= f(i, j - step) && v <= f(i, Math.min(t.b, j + step))) { best = v; anchor = i; }
        }
      }
    }
    if (!(best <= tol)) { out.push(t); continue; }
    const visits = chainVisits(anchor, t.a, t.b, (f) => Math.min(d(anchor, f), dStar(anchor, f)), (f) => dStar(anchor, f) < d(anchor, f), tol, step, minPiece);
    const inside = visits.filter((v) => v.frame - t.a >= minPiece && t.b - v.frame >= minPiece);
    if (inside.length === 0) { out.push(t); continue; }
    const symmetric = dStar(anchor, anchor) <= symmetricDist;
    const id = `r${states.length}`;
    const r: SynthesisState = { id, name: name(symmetric), symmetric, mirror: id, origin: 'return' };
    states.push(r);
    let rStar = r;
    if (!symmetric) {
      rStar = { id: `${id}*`, name: `${r.name}*`, symmetric: false, mirror: id, origin: 'return' };
      r.mirror = rStar.id;
      states.push(rStar);
    }
    let from = t.from;
    let a = t.a;
    for (const v of inside) {
      const s = v.mirrored ? rStar.id : r.id;
      out.push({ edge: t.edge, from, to: s, a, b: v.frame });
      from = s;
      a = v.frame;
    }
    out.push({ edge: t.edge, from, to: t.to, a, b: t.b });
  }
  return { traversals: out, states };
}

/**
 * The anchor and its returns in [a, b]: local minima of g (distance to the anchor's pose or its
 * mirror) within the tolerance, each after g has risen above it since the last (a new return,
 * not the same valley), at least `minGap` apart; refined to the full frame rate.
 */
function chainVisits(
  anchor: number, a: number, b: number, g: (f: number) => number, isMirror: (f: number) => boolean, tol: number, step: number, minGap: number,
): Visit[] {
  const visits: Visit[] = [{ frame: anchor, mirrored: false }];
  for (const dir of [1, -1]) {
    let last = anchor;
    let left = false;
    let bestF = -1;
    for (let f = anchor + dir * step; f >= a && f <= b; f += dir * step) {
      const v = g(f);
      if (v > tol) {
        if (bestF >= 0) { visits.push({ frame: bestF, mirrored: isMirror(bestF) }); last = bestF; bestF = -1; }
        left = true;
        continue;
      }
      if (!left || Math.abs(f - last) < minGap) continue;
      if (bestF < 0 || v < g(bestF)) bestF = f;
    }
    if (bestF >= 0) visits.push({ frame: bestF, mirrored: isMirror(bestF) });
  }
  // Full-rate refinement: the deepest frame within a search step of each visit.
  for (const v of visits) {
    if (v.frame === anchor) continue;
    let bestF = v.frame;
    for (let f = Math.max(a, v.frame - step + 1); f <= Math.min(b, v.frame + step - 1); f++) if (g(f) < g(bestF)) bestF = f;
    v.frame = bestF;
    v.mirrored = isMirror(bestF);
  }
  visits.sort((x, y) => x.frame - y.frame);
  return visits.filter((v, k) => k === 0 || v.frame - visits[k - 1]!.frame >= minGap);
}
