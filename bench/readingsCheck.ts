/**
 * The thesis's readings of the annotated real segments (tests/fixtures/readings.json) checked
 * against the program's: per-frame motif labels and the motion graph's shape within a frame
 * range. Shared by `npm run readings` (bench/readings.ts) and the real-data tests, so both
 * measure the same thing. The fixture is ground truth from the thesis and the annotation; this
 * module only compares.
 */
import { readFileSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { readMotion, type MotionReading } from '../src/graph/index';
import type { GraphEdge, Motif, MotifLabel, MotionGraph } from '../src/graph/types';
import type { SynthMotionName, SynthResult } from '../src/mocap/synth';
import { matricesInput, type TrialMatrices } from './graphData';
import { analysisInput } from '../src/graph/input';

export interface GraphShape {
  /** At least this many symmetric states visited inside the frames. */
  symmetricStates?: number;
  /** At least this many mirror pairs A / A* visited inside the frames. */
  mirrorPairs?: number;
  /** A reversible symmetric edge between two symmetric states, run both ways inside the frames. */
  reversibleSymmetricEdge?: boolean;
  /** Reversible edges from one symmetric state X̄ to A and to A* (a mirror pair), each other's mirror. */
  reversibleThroughSymmetric?: boolean;
  /** A loop of a symmetric state, itself symmetric, traversed at least twice inside the frames. */
  symmetricLoop?: boolean;
  /** At least this many pairs of paths named as mirrors, (xy)*, traversed inside the frames. */
  mirroredPaths?: number;
  /** A loop (a path back to its own state) traversed at least twice inside the frames. */
  loop?: boolean;
  /** A reversible edge run both ways inside the frames. */
  reversibleEdge?: boolean;
}

export interface ReadingSegment {
  trial: string;
  segment: string;
  /** AMC frames, 1-based, inclusive. */
  from: number;
  to: number;
  reading: MotifLabel;
  reason: string;
}

export interface ReadingsFixture {
  shapes: Record<string, GraphShape & { why: string }>;
  segments: ReadingSegment[];
}

const HERE = dirname(fileURLToPath(import.meta.url));
export const READINGS_FIXTURE = resolve(HERE, '..', 'tests', 'fixtures', 'readings.json');

export function loadReadings(file = READINGS_FIXTURE): ReadingsFixture {
  return JSON.parse(readFileSync(file, 'utf8')) as ReadingsFixture;
}

export const FAMILY_LABELS: ReadonlySet<MotifLabel> = new Set<MotifLabel>([
  'symmetric-cycle', 'asymmetric-cycle', 'symmetric-palindrome', 'asymmetric-palindrome', 'anti-phase-cycle', 'anti-palindrome',
]);

/**
 * The found label of every frame in [from, to] (1-based): the Z/Z* motif covering it (they are
 * exclusive), else 'stillness' when a stillness motif covers it, else null.
 */
export function frameLabels(motifs: readonly Motif[], from: number, to: number): (MotifLabel | null)[] {
  const out: (MotifLabel | null)[] = new Array(to - from + 1).fill(null);
  for (const m of motifs) {
    if (m.label !== 'stillness' && !FAMILY_LABELS.has(m.label)) continue;
    const a = Math.max(from, m.from);
    const b = Math.min(to, m.to);
    for (let f = a; f <= b; f++) {
      const k = f - from;
      if (FAMILY_LABELS.has(m.label) || out[k] === null) out[k] = m.label;
    }
  }
  return out;
}

/** Motifs are reported at the analysis rows; a row stands for the frames up to the next. */
export function spreadMotifs(motifs: readonly Motif[], frameStep: number): Motif[] {
  return motifs.map((m) => ({ ...m, to: m.to + frameStep - 1 }));
}

export interface SegmentResult {
  /** Share of the segment's frames whose found label is the expected one. */
  agreement: number;
  frames: number;
  /** Most frequent found label ('—' for none) and its share. */
  found: string;
  foundShare: number;
  /** Unmet graph-shape requirements (empty: the graph has the thesis's shape). */
  shapeFailures: string[];
}

export function judgeSegment(r: MotionReading, seg: { from: number; to: number; reading: MotifLabel }, shape: GraphShape): SegmentResult {
  const labels = frameLabels(spreadMotifs(r.motifs, r.rowFrame(1) - r.rowFrame(0)), seg.from, seg.to);
  let agree = 0;
  const count = new Map<string, number>();
  for (const l of labels) {
    if (l === seg.reading) agree++;
    const key = l ?? '—';
    count.set(key, (count.get(key) ?? 0) + 1);
  }
  const [found, c] = [...count.entries()].sort((a, b) => b[1] - a[1])[0]!;
  return {
    agreement: agree / labels.length,
    frames: labels.length,
    found,
    foundShare: c / labels.length,
    shapeFailures: checkShape(r.graph, shape, seg.from, seg.to),
  };
}

/** Traversals of an edge that lie mostly inside [from, to]. */
function spansIn(e: GraphEdge, from: number, to: number) {
  return e.spans.filter((s) => {
    const a = Math.max(from, s.from);
    const b = Math.min(to, s.to);
    return b >= a && b - a + 1 >= 0.5 * (s.to - s.from + 1);
  });
}

/** Does the graph, restricted to the frames [from, to], have the thesis's shape? */
export function checkShape(g: MotionGraph, shape: GraphShape, from: number, to: number): string[] {
  const fails: string[] = [];
  const visited = new Set(g.nodes.filter((x) => x.frames.some((f) => f >= from && f <= to)).map((x) => x.id));
  const byId = new Map(g.nodes.map((x) => [x.id, x]));
  const edges = g.edges.map((e) => ({ e, spans: spansIn(e, from, to) })).filter((x) => x.spans.length > 0);
  const sym = g.nodes.filter((x) => x.symmetric && visited.has(x.id));
  if (shape.symmetricStates !== undefined && sym.length < shape.symmetricStates) {
    fails.push(`${sym.length} symmetric state(s), the thesis has ${shape.symmetricStates}`);
  }
  if (shape.mirrorPairs !== undefined) {
    const pairs = g.nodes.filter((x) => x.mirrorOf && visited.has(x.id) && visited.has(x.mirrorOf) && x.id < x.mirrorOf).length;
    if (pairs < shape.mirrorPairs) fails.push(`${pairs} mirror pair(s) A / A*, the thesis has ${shape.mirrorPairs}`);
  }
  if (shape.reversibleSymmetricEdge) {
    const ok = edges.some(({ e, spans }) => e.reversible && e.symmetric && e.from !== e.to
      && byId.get(e.from)!.symmetric && byId.get(e.to)!.symmetric
      && spans.some((s) => s.backward) && spans.some((s) => !s.backward));
    if (!ok) fails.push('no reversible symmetric edge x̄y̅ run both ways');
  }
  if (shape.reversibleThroughSymmetric) {
    const ok = sym.some((X) => {
      const rev = edges.filter(({ e }) => e.reversible && (e.from === X.id || e.to === X.id) && e.from !== e.to);
      return rev.some(({ e }) => {
        const a = e.from === X.id ? e.to : e.from;
        const A = byId.get(a)!;
        return !A.symmetric && A.mirrorOf !== null && rev.some(({ e: f }) => f !== e && (f.from === A.mirrorOf || f.to === A.mirrorOf) && (f.mirrorOf === e.id || e.mirrorOf === f.id));
      });
    });
    if (!ok) fails.push('no reversible xa and (xa)* from a symmetric X̄ to A and A*');
  }
  if (shape.symmetricLoop) {
    const ok = edges.some(({ e, spans }) => e.from === e.to && e.symmetric && byId.get(e.from)!.symmetric && spans.length >= 2);
    if (!ok) fails.push('no symmetric loop x̄x̄ traversed twice');
  }
  if (shape.loop && !edges.some(({ e, spans }) => e.from === e.to && spans.length >= 2)) fails.push('no loop xx traversed twice');
  if (shape.reversibleEdge && !edges.some(({ e, spans }) => e.reversible && spans.some((s) => s.backward) && spans.some((s) => !s.backward))) {
    fails.push('no reversible edge run both ways');
  }
  if (shape.mirroredPaths !== undefined) {
    const inside = new Set(edges.map(({ e }) => e.id));
    const pairs = edges.filter(({ e }) => e.mirrorOf && inside.has(e.mirrorOf) && e.id < e.mirrorOf).length;
    if (pairs < shape.mirroredPaths) fails.push(`${pairs} mirrored path pair(s) xy / (xy)*, the thesis has ${shape.mirroredPaths}`);
  }
  return fails;
}

/** Rows [a, b) of a trial's D and D*, as a clip of their own. */
export function cutRows(m: TrialMatrices, a: number, b: number): { D: Float32Array; Dstar: Float32Array; n: number } {
  const n = b - a;
  const D = new Float32Array(n * n);
  const Dstar = new Float32Array(n * n);
  for (let i = 0; i < n; i++) {
    const src = (a + i) * m.n + a;
    D.set(m.D.subarray(src, src + n), i * n);
    Dstar.set(m.Dstar.subarray(src, src + n), i * n);
  }
  return { D, Dstar, n };
}

/** The reading of a whole trial loaded every `step`-th frame (AMC frames 1-based). */
export function readTrial(m: TrialMatrices): MotionReading {
  return readMotion(matricesInput(m));
}

/** The reading of the frames [from, to] of a trial, analysed alone. */
export function readSegmentAlone(m: TrialMatrices, from: number, to: number): MotionReading {
  const a = Math.max(0, Math.ceil((from - m.frameOffset) / m.step));
  const b = Math.min(m.n, Math.floor((to - m.frameOffset) / m.step) + 1);
  const c = cutRows(m, a, b);
  return readMotion(analysisInput({ ...c, fps: m.fps }, { frameOffset: m.frameOffset + a * m.step, frameStep: m.step }));
}

/**
 * What each synthetic gallery motion is by construction (src/mocap/synth/: the motif it was
 * built to show): its whole-clip label and the graph shape of that motif. The side kicks show
 * three motifs (thesis 3.5.6), so they are judged by their graph and the anti-palindromic turn.
 */
export const GALLERY_READINGS: Record<SynthMotionName, { label: MotifLabel | null; shape: GraphShape }> = {
  'still': { label: 'stillness', shape: { symmetricStates: 1 } },
  'jumping-jacks': { label: 'symmetric-palindrome', shape: { symmetricStates: 2, reversibleSymmetricEdge: true } },
  'walking': { label: 'anti-phase-cycle', shape: { mirrorPairs: 1, mirroredPaths: 1 } },
  'walking-in-place': { label: 'anti-phase-cycle', shape: { mirrorPairs: 1, mirroredPaths: 1 } },
  'jogging-in-place': { label: 'anti-palindrome', shape: { symmetricStates: 1, mirrorPairs: 1, reversibleThroughSymmetric: true } },
  'limping': { label: 'asymmetric-cycle', shape: { loop: true } },
  'side-kicks': { label: null, shape: { symmetricStates: 1, mirrorPairs: 1, mirroredPaths: 1, loop: true } },
  'butterfly': { label: 'symmetric-cycle', shape: { symmetricStates: 1, symmetricLoop: true } },
  'arm-wave': { label: 'asymmetric-palindrome', shape: { reversibleEdge: true } },
  'walking-turns': { label: 'anti-phase-cycle', shape: { mirrorPairs: 1, mirroredPaths: 1 } },
};

/** Unmet expectations of a gallery motion's reading (empty: read as built). */
export function judgeGallery(name: SynthMotionName, r: MotionReading, synth: SynthResult): string[] {
  const want = GALLERY_READINGS[name];
  const fails = checkShape(r.graph, want.shape, 1, synth.nFrames);
  if (want.label && r.classification.labels[0] !== want.label) fails.unshift(`classified ${r.classification.labels.join(', ') || '—'}, built as ${want.label}`);
  if (name === 'side-kicks') {
    const turn = synth.meta.expected.antiPalindromeFrames[0]! + 1;
    if (!r.motifs.some((m) => m.label === 'anti-palindrome' && m.from <= turn && m.to >= turn)) fails.push('no anti-palindrome over the turn');
  }
  return fails;
}
