/**
 * Paths and edges (docs/motion-graphs.md §6.4, §4.7): the frames between consecutive visits
 * are paths; paths between the same two states that follow one route are one edge, run
 * backwards too when the reverse explains a path better than the mirror does.
 */
import { DRIFT, departs } from './rules';
import { pathDistance, resample, reverse } from './pathDistance';
import type { Edge, GraphInput, PathSpan, States, Visit } from './types';

/**
 * The traversals between consecutive visits in time order (§6.4); a revisit of the same
 * state with no departure in between is one dwell, not a path.
 */
export function pathsBetweenVisits(g: GraphInput, visits: Visit[]): PathSpan[] {
  const { D, n } = g.m;
  visits.sort((x, y) => x.t - y.t);
  const merged: Visit[] = [];
  for (const v of visits) {
    const p = merged[merged.length - 1];
    if (p && p.node === v.node && !departs(D, n, p, v, g.clusterDist)) {
      p.b = Math.max(p.b, v.b);
      continue;
    }
    merged.push({ ...v });
  }
  const paths: PathSpan[] = [];
  for (let k = 0; k + 1 < merged.length; k++) {
    const u = merged[k]!;
    const v = merged[k + 1]!;
    const a = u.b;
    const b = Math.max(v.a, a + 1);
    paths.push({ from: u.node, to: v.node, a, b, samples: resample(a, b) });
  }
  return paths;
}

/** A state's mirror: itself when symmetric, its partner or −1 otherwise. */
export function mirrorOfState(states: States, k: number): number {
  return states.symmetric[k] ? k : states.mirror[k]!;
}

/**
 * Edges (§6.4, §4.7): a path joins the edge between its two states whose route it follows
 * within 1.5 × the cluster tolerance (mean D along the best alignment); a path from Y to X
 * matching the reverse of an X → Y edge makes that edge reversible, when one end is a turning
 * or dwelling state and the reverse explains it better than the mirror.
 */
export function edgesOfPaths(g: GraphInput, paths: PathSpan[], states: States): Edge[] {
  const { D, Dstar, n } = g.m;
  // A path can only be run backwards from a state where the movement turns round or stops.
  const turns = states.members.map((vs) => vs.some((v) => v.kind === 'turn' || v.kind === 'still'));
  // Traversals of one route by a real subject differ as its returns to one state do (measured
  // on the exercise trials: repeats 4–11°, reversals 5–11°, as mean D along the alignment).
  const pathTol = DRIFT * g.clusterDist;
  const edges: Edge[] = [];
  for (const p of paths) {
    let best: Edge | null = null;
    let bestD = Infinity;
    let bestBackward = false;
    for (const e of edges) {
      const ref = e.spans[0]!;
      // ref's direction in e's orientation
      const refFwd = ref.backward ? reverse(ref.p.samples) : ref.p.samples;
      if (e.from === p.from && e.to === p.to) {
        const d = pathDistance(D, n, refFwd, p.samples);
        if (d <= pathTol && d < bestD) { bestD = d; best = e; bestBackward = false; }
      }
      if (e.from === p.to && e.to === p.from) {
        const d = pathDistance(D, n, refFwd, reverse(p.samples));
        // Walking's A* → A is the mirror of A → A*, and can look like its reverse too: the
        // better explanation wins.
        const mirrorable = mirrorOfState(states, e.from) === p.from && mirrorOfState(states, e.to) === p.to;
        const dm = mirrorable ? pathDistance(Dstar, n, refFwd, p.samples) : Infinity;
        if ((turns[p.from]! || turns[p.to]!) && d <= pathTol && d < bestD && d < dm) { bestD = d; best = e; bestBackward = true; }
      }
    }
    if (best) {
      best.spans.push({ p, backward: bestBackward, dist: bestD });
      if (bestBackward && best.from !== best.to) best.reversible = true;
    } else {
      edges.push({ from: p.from, to: p.to, spans: [{ p, backward: false, dist: 0 }], reversible: false });
    }
  }
  return edges;
}
