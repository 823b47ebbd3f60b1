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

export interface SynthesisModel {
  source: SynthesisSource;
  /** The racemised motion graph the paths were read from. */
  graph: MotionGraph;
  states: SynthesisState[];
  /** The paths the walk uses (the largest strongly connected component); `index` is the position here. */
  paths: SynthesisPath[];
  /** Paths left out: the walk could enter them but not come back (or never reach them). */
  pruned: SynthesisPath[];
  /** For each kept path, the kept paths that may follow it (they start where it ends), ascending. */
  next: Int32Array[];
  /** The kept paths starting in each state. */
  starting: Map<string, Int32Array>;
}

export interface ModelOptions {
  /** The search for returns inside long paths (§3); false turns it off. */
  returns?: Partial<ReturnOptions> | false;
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
  const keep = largestComponent(all.map((p) => p.from), all.map((p) => p.to), all.map((p) => p.duration_s));
  const kept = new Set(keep);
  const paths = keep.map((i, k) => ({ ...all[i]!, index: k }));
  const pruned = all.filter((_, i) => !kept.has(i)).map((p, k) => ({ ...p, index: k }));
  const startingLists = new Map<string, number[]>();
  paths.forEach((p) => {
    const l = startingLists.get(p.from) ?? [];
    l.push(p.index);
    startingLists.set(p.from, l);
  });
  const starting = new Map([...startingLists].map(([s, l]) => [s, Int32Array.from(l)] as const));
  const next = paths.map((p) => starting.get(p.to) ?? new Int32Array(0));
  return { source, graph: g, states, paths, pruned, next, starting };
}
