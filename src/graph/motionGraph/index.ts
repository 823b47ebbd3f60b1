/**
 * The motion graph (docs/motion-graphs.md §6; thesis 3.2, 3.5, 3.6.2): nodes are configuration
 * states where the path dwells, turns back or returns; edges are the paths between consecutive
 * visits, clustered by path similarity. Mirror pairs A / A* are found through D*, symmetric
 * states through D*_ii; a path matching another's reverse makes one reversible edge, one
 * matching another's mirror is its (xy)*; distinct paths between the same states get
 * subscripts. Indices are 0-based frame rows until `frameOf` maps them to file frames.
 */
import type { EdgeSpan, GraphEdge, GraphNode, MotionGraph } from '../types';
import { brightness } from '../motifs';
import { keyStateVisits } from './visits';
import { clusterVisits } from './clusters';
import { statesOfClusters } from './nodes';
import { edgesOfPaths, pathsBetweenVisits } from './paths';
import { pairMirroredPaths } from './mirrors';
import { nameEdges, nameStates } from './naming';
import { compositeLayout } from './layout';
import type { GraphInput } from './types';

export type { CycleAnchor, GraphInput, VisitKind } from './types';
export { racemise } from './racemise';
export { traversalDistance } from './pathDistance';

/** The motion graph of a reading, in the order of docs/motion-graphs.md §6. */
export function buildMotionGraph(g: GraphInput): MotionGraph {
  if (g.m.n < 2) return { nodes: [], edges: [] };
  const visits = keyStateVisits(g); // §6.1–6.2
  const clusters = clusterVisits(g, visits); // §6.3
  const { states, visits: stateVisits } = statesOfClusters(g, visits, clusters); // §6.3
  const paths = pathsBetweenVisits(g, stateVisits); // §6.4
  const edges = edgesOfPaths(g, paths, states); // §6.4
  const mirrors = pairMirroredPaths(g, edges, states); // §6.5
  const stateNames = nameStates(states); // §6.6
  const edgeNames = nameEdges(edges, stateNames.names, mirrors); // §6.6
  const layout = compositeLayout(g.m.D, g.m.Dstar, g.m.n, states.medoid, states.symmetric, states.mirror, stateNames.names); // §6.7
  const { D, n } = g.m;
  const { members, medoid, symmetric, mirror } = states;

  // States, in order of first visit; scores as docs/motion-graphs.md §8.
  const nodes: GraphNode[] = stateNames.order.map(({ k }) => {
    const vs = members[k]!.slice().sort((x, y) => x.t - y.t);
    return {
      id: nodeId(k),
      name: stateNames.names[k]!,
      symmetric: symmetric[k]!,
      mirrorOf: mirror[k]! >= 0 ? nodeId(mirror[k]!) : null,
      frames: vs.map((v) => g.frameOf(v.t)),
      dwell: vs.map((v) => [g.frameOf(v.a), g.frameOf(v.b)] as [number, number]),
      score: brightness(vs.reduce((acc, v) => acc + D[v.t * n + medoid[k]!]!, 0) / vs.length, g.proximity),
      x: layout.x[k]!,
      y: layout.y[k]!,
    };
  });
  // Paths, in order of first traversal.
  const { edgeMirror, edgeSym } = mirrors;
  const outEdges: GraphEdge[] = edgeNames.order.map(({ k }) => {
    const e = edges[k]!;
    const spans: EdgeSpan[] = e.spans
      .map(({ p, backward }) => ({ from: g.frameOf(p.a), to: g.frameOf(p.b), backward }))
      .sort((x, y) => x.from - y.from);
    return {
      id: edgeId(k),
      name: edgeNames.names[k]!,
      from: nodeId(e.from),
      to: nodeId(e.to),
      reversible: e.reversible,
      mirrorOf: edgeMirror[k]! >= 0 ? edgeId(edgeMirror[k]!) : null,
      symmetric: edgeSym[k]!,
      spans,
      // The first traversal is the route itself; the others' distances to it.
      score: e.spans.length > 1 ? brightness(e.spans.slice(1).reduce((acc, x) => acc + x.dist, 0) / (e.spans.length - 1), g.proximity) : 1,
    };
  });
  return { nodes, edges: outEdges };
}

const nodeId = (k: number) => `n${k}`;
const edgeId = (k: number) => `e${k}`;
