/**
 * What the motion graph is built from and the intermediate shapes its steps hand on: visits
 * (key states seen at a frame), states (clusters of visits), paths (the frames between
 * consecutive visits) and edges (paths that follow one route). Rows are 0-based until the
 * output maps them to file frames with `frameOf`.
 */
import type { Matrices, TurningPoint } from '../signals';

export type VisitKind = 'still' | 'turn' | 'anchor' | 'return' | 'start' | 'end';

/** A key state seen at a frame: a dwell, a turning point, an anchor of a cycle or its return, an end of the clip. */
export interface Visit {
  /** Representative frame (the turning frame, the middle of a dwell). */
  t: number;
  /** Dwell [a, b], inclusive. */
  a: number;
  b: number;
  kind: VisitKind;
  /** The state (cluster, then node) it belongs to; −1 before clustering. */
  node: number;
  /** A mirrored turning point: the path passes through symmetry here (anti-palindrome). */
  pass?: boolean;
  /** A reflected return (§6.1): the kind of the visit it is the reflection of. */
  reflects?: VisitKind;
  /** A plain cycle's return (§6.2): the frame of the visit its chain matched it against. */
  of?: number;
}

export interface CycleAnchor {
  /** The anchoring phase (frame). */
  t: number;
  /** The cyclic run [a, b] and its period (frames). */
  a: number;
  b: number;
  period: number;
  /** Anti-phase: the state's mirror comes half a period after it. */
  antiPhase: boolean;
}

export interface GraphInput {
  m: Matrices;
  still: [number, number][];
  turning: TurningPoint[];
  /** Cyclic runs: a phase to anchor a cycle that has no natural key state. */
  anchors: CycleAnchor[];
  /** Runs that repeat (cycles, recurring reversals), with their period in frames. */
  periodic: { a: number; b: number; period: number }[];
  symDist: number;
  clusterDist: number;
  /** Proximity (d(θ½)): how close a pass through a mirror state must come. */
  proximity: number;
  /** Valley ratio and minimum departure for a return (as for ridges). */
  valley: number;
  leaveMin: number;
  /** Visits closer than this many frames are one visit. */
  mergeFrames: number;
  symmetric: Uint8Array;
  frameOf: (i: number) => number;
}

/** The graph's states: each one's visits, medoid frame, symmetry and mirror partner (−1: none). */
export interface States {
  members: Visit[][];
  medoid: number[];
  symmetric: boolean[];
  mirror: Int32Array;
}

/** One traversal between consecutive visits: from state, to state, rows [a, b], its samples. */
export interface PathSpan {
  from: number;
  to: number;
  a: number;
  b: number;
  samples: Int32Array;
}

/** An edge: the traversals of one route, forwards or (when reversible) backwards. */
export interface Edge {
  from: number;
  to: number;
  /** Each traversal, whether it runs backwards, and its distance to the first (the route). */
  spans: { p: PathSpan; backward: boolean; dist: number }[];
  reversible: boolean;
}
