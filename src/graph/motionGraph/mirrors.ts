/**
 * Mirrored paths (docs/motion-graphs.md §6.5): (xy)* runs from X* to Y* along the mirror of
 * xy's route; whole paths pair as mirrors even where their end states were not found to, and
 * then make their ends a mirror pair; the mirror of a reversible path is reversible.
 */
import { MIRROR_PATH } from './rules';
import { pathDistance, reverse } from './pathDistance';
import { mirrorOfState } from './paths';
import type { Edge, GraphInput, States } from './types';

/** The edges' mirrors and symmetry. */
export interface EdgeMirrors {
  /** The mirror edge of each edge, or −1. */
  edgeMirror: Int32Array;
  /** An edge is symmetric when both its states are and 80 % of its poses are (§6.4). */
  edgeSym: boolean[];
}

/**
 * Pairs mirrored edges, in three steps (§6.5): by their states' mirrors, then whole paths
 * (adding mirror pairs of states to `states.mirror`), then reversibility passed to the mirror
 * (flags set on `edges`).
 */
export function pairMirroredPaths(g: GraphInput, edges: Edge[], states: States): EdgeMirrors {
  const edgeMirror = new Int32Array(edges.length).fill(-1);
  const edgeSym = edges.map((e) => {
    let s = 0;
    let c = 0;
    for (const { p } of e.spans) for (let i = p.a; i <= p.b; i++) { s += g.symmetric[i]!; c++; }
    return states.symmetric[e.from]! && states.symmetric[e.to]! && s >= 0.8 * c;
  });
  pairByStates(g, edges, states, edgeMirror, edgeSym);
  pairWholePaths(g, edges, states, edgeMirror, edgeSym);
  // The mirror of a path run both ways is run both ways (W commutes with reversing time): a
  // short take may show xa once and (xa)* back and forth, the thesis draws both double-headed.
  for (let x = 0; x < edges.length; x++) {
    const y = edgeMirror[x]!;
    if (y >= 0 && edges[y]!.reversible && edges[x]!.from !== edges[x]!.to) edges[x]!.reversible = true;
  }
  return { edgeMirror, edgeSym };
}

/** The first traversal's samples in the edge's direction. */
function orient(s: Edge['spans'][number]): Int32Array {
  return s.backward ? reverse(s.p.samples) : s.p.samples;
}

/**
 * How far a path is from another's mirror: the D* distance of their traversals, measured above
 * what the mirror reads at a symmetric end they share. A real pass through symmetry keeps an
 * asymmetry, and every pair of poses mirrored about it carries about that offset (§4.2):
 * D*(Ψ_i, WΨ_j) ≈ D*(x, x') + what the mirror fails to explain, x and x' the two traversals'
 * frames at the symmetric state. Without it, the short paths of a jog from its passes to the
 * knee tops, mirrors of each other, read as no closer to the mirror than to themselves.
 */
function mirrorDistance(g: GraphInput, states: States, e: Edge, ref: Int32Array, other: Int32Array): number {
  const { Dstar, n } = g.m;
  const L = ref.length - 1;
  let floor = Infinity;
  if (states.symmetric[e.from]) floor = Math.min(floor, Dstar[ref[0]! * n + other[0]!]!);
  if (states.symmetric[e.to]) floor = Math.min(floor, Dstar[ref[L]! * n + other[L]!]!);
  const d = pathDistance(Dstar, n, ref, other);
  return floor === Infinity ? d : Math.max(0, d - floor);
}

/**
 * (xy)* runs from X* to Y* (or back, when either is reversible) and looks more like the mirror
 * of xy than like xy itself: D* distance under 2 d(θ½) and under 0.7 of the D distance.
 */
function pairByStates(g: GraphInput, edges: Edge[], states: States, edgeMirror: Int32Array, edgeSym: boolean[]): void {
  const { D, n } = g.m;
  for (let x = 0; x < edges.length; x++) {
    if (edgeMirror[x]! >= 0 || edgeSym[x]) continue;
    const e = edges[x]!;
    const mf = mirrorOfState(states, e.from);
    const mt = mirrorOfState(states, e.to);
    if (mf < 0 || mt < 0) continue;
    let best = -1;
    let bestD = Infinity;
    for (let y = 0; y < edges.length; y++) {
      if (y === x || edgeMirror[y]! >= 0 || edgeSym[y]) continue;
      const f = edges[y]!;
      const fwd = f.from === mf && f.to === mt;
      const bwd = f.from === mt && f.to === mf && (f.reversible || e.reversible);
      if (!fwd && !bwd) continue;
      const ref = orient(e.spans[0]!);
      let other = orient(f.spans[0]!);
      if (!fwd) other = reverse(other);
      // It looks more like the mirror of xy than like xy itself, and is close to it.
      const d = mirrorDistance(g, states, e, ref, other);
      if (d <= 2 * g.proximity && d < MIRROR_PATH * pathDistance(D, n, ref, other) && d < bestD) { bestD = d; best = y; }
    }
    if (best >= 0) { edgeMirror[x] = best; edgeMirror[best] = x; }
  }
}

/**
 * Whole paths pair as mirrors even where their end states were not found to (a real subject's
 * stances on the two sides are a little different; the kicks from them mirror each other more
 * closely): a path whose traversal is close under D* to another's is its mirror, and their
 * asymmetric ends become mirror pairs. A symmetric end is its own mirror.
 */
function pairWholePaths(g: GraphInput, edges: Edge[], states: States, edgeMirror: Int32Array, edgeSym: boolean[]): void {
  const { D, n } = g.m;
  const { symmetric, mirror } = states;
  const endsMirror = (a: number, b: number) => (symmetric[a]! || symmetric[b]!)
    ? a === b && symmetric[a]!
    : a !== b && (mirror[a] === b || (mirror[a]! < 0 && mirror[b]! < 0));
  for (let x = 0; x < edges.length; x++) {
    if (edgeMirror[x]! >= 0 || edgeSym[x]) continue;
    const e = edges[x]!;
    let best = -1;
    let bestD = Infinity;
    let bestFlip = false;
    for (let y = x + 1; y < edges.length; y++) {
      if (edgeMirror[y]! >= 0 || edgeSym[y]) continue;
      const f = edges[y]!;
      for (const flip of [false, true]) {
        if (flip && !(e.reversible || f.reversible)) continue;
        const [ff, ft] = flip ? [f.to, f.from] : [f.from, f.to];
        if (!endsMirror(e.from, ff) || !endsMirror(e.to, ft)) continue;
        const ref = orient(e.spans[0]!);
        const other = flip ? reverse(orient(f.spans[0]!)) : orient(f.spans[0]!);
        const d = mirrorDistance(g, states, e, ref, other);
        if (d <= 2 * g.proximity && d < MIRROR_PATH * pathDistance(D, n, ref, other) && d < bestD) { bestD = d; best = y; bestFlip = flip; }
      }
    }
    if (best < 0) continue;
    edgeMirror[x] = best;
    edgeMirror[best] = x;
    const f = edges[best]!;
    const [ff, ft] = bestFlip ? [f.to, f.from] : [f.from, f.to];
    for (const [a, b] of [[e.from, ff], [e.to, ft]] as const) {
      if (!symmetric[a]! && a !== b && mirror[a]! < 0 && mirror[b]! < 0) { mirror[a] = b; mirror[b] = a; }
    }
  }
}
