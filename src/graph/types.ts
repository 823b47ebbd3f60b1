/**
 * Shapes of the motion-graph analysis: motifs (chapter 3.2–3.4), the whole-clip
 * classification and the motion graph (docs/motion-graphs.md). Plain data, JSON-ready: the CLI writes it
 * as is, the page draws it. Frame numbers are 1-based file frames (frameOffset + index·step).
 */

export const MOTIF_LABELS = [
  'stillness',
  'state-repetition',
  'path-repetition',
  'path-reversal',
  'symmetric-path',
  'reflected-state-repetition',
  'symmetric-cycle',
  'asymmetric-cycle',
  'symmetric-palindrome',
  'asymmetric-palindrome',
  'anti-phase-cycle',
  'anti-palindrome',
] as const;

export type MotifLabel = (typeof MOTIF_LABELS)[number];

export interface Motif {
  label: MotifLabel;
  /** First frame (1-based, inclusive). */
  from: number;
  /** Last frame (1-based, inclusive). */
  to: number;
  /** Period of a cyclic or palindromic motif, seconds. */
  period_s?: number;
  /**
   * How strongly the plot shows it, in (0, 1]: the brightness, at the proximity θ½, of the
   * signal it was read from — Z = 2^(−d/d(θ½)) of the line's, stillness's or pass's distance d
   * (docs/motion-graphs.md §8). 1 is exact; ½ is a line at the proximity limit.
   */
  score: number;
}

export interface Classification {
  /** Dominant labels, most dominant first. */
  labels: MotifLabel[];
  /** Period of the dominant periodic label, seconds; null when none is periodic. */
  period_s: number | null;
  /** Share of frames whose pose is symmetric (D*_ii ≤ d(θ_s)). */
  symmetricFraction: number;
}

export interface GraphNode {
  id: string;
  /** Thesis notation: capital letter; U+0305 overline for symmetric states, '*' for mirrors. */
  name: string;
  symmetric: boolean;
  /** Id of the mirror state A* (another node), or null (none found, or symmetric: W X = X). */
  mirrorOf: string | null;
  /** Frames (1-based) of each visit: the turning frame, the middle of a dwell. */
  frames: number[];
  /** Dwell spans of the visits, [from, to] 1-based inclusive (one frame for a passing visit). */
  dwell: [number, number][];
  /** Composite-basis coordinates: x antisymmetric (0 on the axis, A < 0 < A*), y symmetric. */
  x: number;
  y: number;
  /** Added by racemisation (drawn dotted); its frames are those of its mirror. */
  inferred?: boolean;
  /** How tightly its visits agree, in (0, 1]: Z of their mean distance to the state's medoid. */
  score: number;
}

export interface EdgeSpan {
  /** First frame (1-based, inclusive). */
  from: number;
  /** Last frame (1-based, inclusive). */
  to: number;
  /** True when this traversal runs from the edge's `to` node to its `from` node. */
  backward: boolean;
  /**
   * Horizontal root displacement over the traversal, metres, in the body frame at its start
   * ([sideways x, forward z]); present when rootXZ and heading were given. The path feature
   * Δx the Markov walk uses (docs/motion-graphs.md §6.8; it turns it to the figure's heading).
   */
  move?: [number, number];
}

export interface GraphEdge {
  id: string;
  /** Thesis notation: `xy`, `(xy)*`, subscripts `xy₁`; U+0305 overline when symmetric. */
  name: string;
  from: string;
  to: string;
  /** Traversed both ways along the same route (a double-headed arrow). */
  reversible: boolean;
  /** Id of the mirrored path (xy)*, or null. */
  mirrorOf: string | null;
  /** Every state along the path is symmetric. */
  symmetric: boolean;
  spans: EdgeSpan[];
  inferred?: boolean;
  /**
   * How closely its traversals follow one route, in (0, 1]: Z of their mean distance (along
   * the best alignment, reversed for backward ones) to the first; 1 for a single traversal.
   */
  score: number;
}

export interface MotionGraph {
  nodes: GraphNode[];
  edges: GraphEdge[];
}

/** A line read from the plot (docs/motion-graphs.md §3): parallel or perpendicular to the identity axis. */
export interface Ridge {
  kind: 'parallel' | 'perpendicular';
  /** red: Z only; cyan: Z* only (mirrored); white: both. */
  colour: 'red' | 'cyan' | 'white';
  /** Row range (frame i, 0-based) and the column at each end. */
  i0: number; i1: number; j0: number; j1: number;
  /** Mean lag j − i (parallel) in frames; for perpendicular, the centre (i + j)/2. */
  lag: number;
  /** Mean D (red/white) or D* (cyan) along the ridge. */
  depth: number;
  /** Mean ratio of the ridge's depth to the highest value between it and the diagonal. */
  contrast: number;
}

export interface MotionAnalysis {
  motifs: Motif[];
  classification: Classification;
  graph: MotionGraph;
}
