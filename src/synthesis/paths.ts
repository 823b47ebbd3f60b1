/**
 * The paths α_j a figure can be driven along (docs/synthesis.md §2–3): every traversal of a
 * motion-graph edge, played as recorded; the backward play of each traversal of a reversible
 * edge (a palindrome run backwards is a legal move); each dwell in a state (a still path, the
 * state to itself); and the mirror image of all of them (racemisation: WΨ with the root track
 * mirrored, x → −x in the body frame, from the mirror state to the mirror state).
 *
 * Each path carries its root track in the frame of its own start: where the root is (sideways x,
 * forward z, metres) and how far the heading has turned, frame by frame. Δx_j, the path
 * feature of the Markov weights, is that track's last point.
 */
import type { GraphEdge, GraphNode, MotionGraph } from '../graph/types';
import { clipIndex, type SynthesisSource } from './source';

export interface SynthesisState {
  id: string;
  /** Thesis notation (A, A*, X̅ …), as the graph names it; states found by the synthesis get the next free letters. */
  name: string;
  symmetric: boolean;
  /** Id of W(state): the mirror state, itself when symmetric. */
  mirror: string;
  /** Where it comes from: the graph, the graph's racemisation, or a return inside a long path (§3). */
  origin: 'graph' | 'inferred' | 'return';
}

/** What every played path is, whatever it is made of (a clip's frames, a camera recording's body images). */
export interface PlayedVariant {
  /** Position in its model's path list. */
  index: number;
  /** The graph edge's name (`aa*`, `(xa)*` …; its mirror's for a mirrored path), null for a dwell. */
  edge: string | null;
  /** State ids at its start (n_j) and end (m_j). */
  from: string;
  to: string;
  /** The recording's frames it is made of, first ≤ last, in the recording's own numbering. */
  span: [number, number];
  /** Played from the last frame to the first. */
  backward: boolean;
  /** Played as its mirror image, its track mirrored (x → −x). */
  mirrored: boolean;
  /** A dwell: the state held. */
  still: boolean;
  /** Frame indices into the recording, in the order played. */
  frames: Int32Array;
  duration_s: number;
}

export interface SynthesisPath extends PlayedVariant {
  /** Position in the model's path list (kept paths first, in `paths`; pruned ones in `pruned`). */
  index: number;
  /** The graph edge it traverses (its mirror for a mirrored path); null for a dwell. */
  edgeId: string | null;
  /** File frames it is made of, first ≤ last (1-based, as the graph's spans). */
  span: [number, number];
  /** Δx_j: root displacement over the path in the frame of its starting heading, [sideways x (left +), forward z], metres. */
  move: [number, number];
  /** Heading change over the path, radians (+ turns left). */
  turn: number;
  /**
   * Per frame k, TRACK numbers: root x, z (metres) and heading change (radians) relative to frame 0
   * in its frame; then for the left and the right foot (as played: a mirrored path's left foot is
   * the recording's right) where it stands relative to the root in the root's heading frame, and
   * how firmly (0–1).
   */
  track: Float64Array;
}

/** A traversal before it is multiplied into played variants: clip frames a ≤ b in recorded time order. */
export interface Traversal {
  edge: GraphEdge | null;
  /** States at frame a and at frame b. */
  from: string;
  to: string;
  a: number;
  b: number;
}

/** Numbers per frame in a path's track. */
export const TRACK = 9;

/** Dwells shorter than this (seconds) are a pass through the state, not a still path. */
export const MIN_DWELL_S = 0.1;

/** The states of a racemised graph, with their mirrors. */
export function graphStates(g: MotionGraph): SynthesisState[] {
  return g.nodes.map((nd: GraphNode) => ({
    id: nd.id, name: nd.name, symmetric: nd.symmetric,
    mirror: nd.symmetric ? nd.id : nd.mirrorOf ?? nd.id,
    origin: nd.inferred ? 'inferred' : 'graph',
  }));
}

/**
 * The recorded traversals of a graph's edges (spans) and its dwells, in clip frames. Spans that
 * fall outside the clip are an input error of the caller (a graph of another clip).
 */
export function graphTraversals(g: MotionGraph, source: SynthesisSource): Traversal[] {
  const clip = source.clip;
  return edgeTraversals(g, clip.fps, (f) => {
    const i = clipIndex(clip, f);
    if (i < 0) throw new RangeError(`synthesis: frame ${f} of the motion graph is not in ${clip.name} (frames ${clip.frameNumbers[0]}–${clip.frameNumbers[clip.nFrames - 1]})`);
    return i;
  });
}

/**
 * The traversals of a graph's edges and its dwells (held at least MIN_DWELL_S) in the frames of
 * any recording: `index` maps a graph frame to the recording's frame index (and throws outside
 * it), `fps` is the recording's.
 */
export function edgeTraversals(g: MotionGraph, fps: number, index: (graphFrame: number) => number): Traversal[] {
  const out: Traversal[] = [];
  for (const e of g.edges) {
    if (e.inferred) continue;
    for (const s of e.spans) {
      const a = index(s.from);
      const b = index(s.to);
      if (b <= a) continue;
      out.push({ edge: e, from: s.backward ? e.to : e.from, to: s.backward ? e.from : e.to, a, b });
    }
  }
  const minDwell = Math.max(2, Math.round(MIN_DWELL_S * fps));
  for (const nd of g.nodes) {
    if (nd.inferred) continue;
    for (const [d0, d1] of nd.dwell) {
      const a = index(d0);
      const b = index(d1);
      if (b - a + 1 >= minDwell) out.push({ edge: null, from: nd.id, to: nd.id, a, b });
    }
  }
  return out;
}

/** The played variants of the traversals: as recorded, backward (reversible edges), and all mirrored. */
export function playedPaths(traversals: Traversal[], states: SynthesisState[], g: MotionGraph, source: SynthesisSource): SynthesisPath[] {
  return playedVariants(traversals, states, g, (index, t, backward, mirrored) => makePath(source, index, t, backward, mirrored));
}

/**
 * Each traversal as recorded, backward when its edge is reversible, and the mirror image of both
 * (the mirrored edge, between the mirror states), made into paths by `make` (called with the
 * variant's edge and states, and its position in the list).
 */
export function playedVariants<P>(traversals: Traversal[], states: SynthesisState[], g: MotionGraph,
  make: (index: number, t: Traversal, backward: boolean, mirrored: boolean) => P): P[] {
  const mirrorState = new Map(states.map((s) => [s.id, s.mirror]));
  const edges = new Map(g.edges.map((e) => [e.id, e]));
  const out: P[] = [];
  const add = (t: Traversal, backward: boolean, mirrored: boolean) => {
    let edge = t.edge;
    if (mirrored && edge) edge = edge.mirrorOf ? edges.get(edge.mirrorOf) ?? edge : edge;
    let from = backward ? t.to : t.from;
    let to = backward ? t.from : t.to;
    if (mirrored) { from = mirrorState.get(from) ?? from; to = mirrorState.get(to) ?? to; }
    out.push(make(out.length, { edge, from, to, a: t.a, b: t.b }, backward, mirrored));
  };
  for (const t of traversals) {
    for (const mirrored of [false, true]) {
      add(t, false, mirrored);
      if (t.edge?.reversible) add(t, true, mirrored);
    }
  }
  return out;
}

/** One played path with its root track in the frame of its start. */
export function makePath(source: SynthesisSource, index: number, t: Traversal, backward: boolean, mirrored: boolean): SynthesisPath {
  const { clip, state } = source;
  const n = t.b - t.a + 1;
  const frames = new Int32Array(n);
  for (let k = 0; k < n; k++) frames[k] = backward ? t.b - k : t.a + k;
  const s0 = frames[0]!;
  const h0 = state.heading[s0]!;
  const c = Math.cos(h0);
  const s = Math.sin(h0);
  const x0 = state.rootXZ[2 * s0]!;
  const z0 = state.rootXZ[2 * s0 + 1]!;
  const track = new Float64Array(TRACK * n);
  const sign = mirrored ? -1 : 1;
  for (let k = 0; k < n; k++) {
    const f = frames[k]!;
    const dx = state.rootXZ[2 * f]! - x0;
    const dz = state.rootXZ[2 * f + 1]! - z0;
    const o = TRACK * k;
    // World → the start's body frame: turn by −h0 about +y (docs/synthesis.md §2).
    track[o] = sign * (dx * c - dz * s);
    track[o + 1] = dx * s + dz * c;
    track[o + 2] = sign * (state.heading[f]! - h0);
    for (const side of [0, 1]) {
      const h = 6 * f + 3 * (mirrored ? 1 - side : side);
      track[o + 3 + 3 * side] = sign * source.footholds[h]!;
      track[o + 4 + 3 * side] = source.footholds[h + 1]!;
      track[o + 5 + 3 * side] = source.footholds[h + 2]!;
    }
  }
  const e = TRACK * (n - 1);
  const still = t.edge === null;
  return {
    index, edgeId: t.edge?.id ?? null, edge: t.edge?.name ?? null, from: t.from, to: t.to,
    span: [clip.frameNumbers[t.a]!, clip.frameNumbers[t.b]!],
    backward, mirrored, still, frames,
    duration_s: (n - 1) / clip.fps,
    move: [track[e]!, track[e + 1]!],
    turn: track[e + 2]!,
    track,
  };
}
