/**
 * The synthesis model of one recording (docs/synthesis.md §2–3): its paths — graph traversals,
 * backward plays of reversible edges, dwells, all mirrored, long paths cut at their returns —
 * kept to the largest strongly connected component of the path adjacency, with what was pruned.
 */
import type { MotionGraph } from '../graph/types';
import { racemise } from '../graph/index';
import { largestComponent } from './components';
import { graphStates, graphTraversals, playedPaths, type SynthesisPath, type SynthesisState } from './paths';
import { splitAtReturns, type ReturnOptions } from './returns';
import type { SynthesisSource } from './source';
import { skatingShare } from './measures';

export interface SynthesisModel {
  source: SynthesisSource;
  /** The racemised motion graph the paths were read from. */
  graph: MotionGraph;
  states: SynthesisState[];
  /** The paths the walk uses (the largest strongly connected component); `index` is the position here. */
  paths: SynthesisPath[];
  /** Paths left out: the walk could enter them but not come back (or never reach them). */
  pruned: SynthesisPath[];
  /** Paths left out because alone they skate more than the bound allows (docs/synthesis.md §5.3); `index` is the position here. */
  sliding: SynthesisPath[];
  /** For each kept path, the kept paths that may follow it (they start where it ends), ascending. */
  next: Int32Array[];
  /** The kept paths starting in each state. */
  starting: Map<string, Int32Array>;
}

export interface ModelOptions {
  /** The search for returns inside long paths (§3); false turns it off. */
  returns?: Partial<ReturnOptions> | false;
  /**
   * The most foot skating a kept path may have over its own frames, as a multiple of the
   * recording's own share (docs/synthesis.md §5.3); false keeps every path.
   */
  maxPathSkate?: number | false;
}

/** The foot-skating bound: a walk skates at most this multiple of the recording's own share (docs/synthesis.md §5.3). */
export const SKATE_BOUND = 1.5;

/** Share of a path's steps (the step into each of its frames after the first) on which a foot skates in the recording (or its mirror image). */
export function pathSkate(source: SynthesisSource, path: { frames: Int32Array; mirrored: boolean }): number {
  const fr = path.frames;
  const skating = path.mirrored ? source.skatingMirror : source.skating;
  let n = 0;
  for (let k = 1; k < fr.length; k++) n += skating[Math.max(fr[k]!, fr[k - 1]!)]!;
  return fr.length > 1 ? n / (fr.length - 1) : 0;
}

/** Capital letters not yet used by the graph's state names, for the states the returns add. */
function freeNames(states: SynthesisState[]): (symmetric: boolean) => string {
  const used = new Set(states.map((s) => s.name.replace(/[\u0305*₀-₉]/g, '')));
  const pick = (order: string) => {
    for (const c of order) if (!used.has(c)) { used.add(c); return c; }
    return `R${used.size}`;
  };
  return (symmetric) => (symmetric ? `${pick('XYZWVUTSQPONMLKJ')}\u0305` : pick('ABCDEFGHIJKLMNOP'));
}

export function buildSynthesisModel(source: SynthesisSource, graph: MotionGraph, options: ModelOptions = {}): SynthesisModel {
  const g = racemise(graph);
  const states = graphStates(g);
  let traversals = graphTraversals(g, source);
  if (options.returns !== false) {
    const r = splitAtReturns(traversals, source, options.returns ?? {}, freeNames(states));
    traversals = r.traversals;
    states.push(...r.states);
  }
  const all = playedPaths(traversals, states, g, source);
  // A path that alone skates more than a walk may cannot be in a short walk that keeps the bound:
  // it is left out before the component is found. When that leaves the walk nothing that
  // moves, every path stays (the bound is then out of reach; the measures say so).
  const limit = options.maxPathSkate ?? SKATE_BOUND;
  const component = (ok: (i: number) => boolean): number[] => {
    const idx = all.map((_, i) => i).filter(ok);
    return largestComponent(idx.map((i) => all[i]!.from), idx.map((i) => all[i]!.to), idx.map((i) => all[i]!.duration_s)).map((k) => idx[k]!);
  };
  let slides = new Set<number>();
  if (limit !== false) {
    const bound = limit * skatingShare(source.skating);
    all.forEach((p, i) => { if (pathSkate(source, p) > bound) slides.add(i); });
  }
  let keep = component((i) => !slides.has(i));
  if (slides.size && !keep.some((i) => !all[i]!.still)) {
    slides = new Set();
    keep = component(() => true);
  }
  const kept = new Set(keep);
  const paths = keep.map((i, k) => ({ ...all[i]!, index: k }));
  const pruned = all.filter((_, i) => !kept.has(i) && !slides.has(i)).map((p, k) => ({ ...p, index: k }));
  const sliding = [...slides].map((i, k) => ({ ...all[i]!, index: k }));
  const startingLists = new Map<string, number[]>();
  paths.forEach((p) => {
    const l = startingLists.get(p.from) ?? [];
    l.push(p.index);
    startingLists.set(p.from, l);
  });
  const starting = new Map([...startingLists].map(([s, l]) => [s, Int32Array.from(l)] as const));
  const next = paths.map((p) => starting.get(p.to) ?? new Int32Array(0));
  return { source, graph: g, states, paths, pruned, sliding, next, starting };
}
