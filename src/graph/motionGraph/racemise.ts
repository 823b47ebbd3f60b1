import type { GraphEdge, GraphNode, MotionGraph } from '../types';

/**
 * Racemisation (docs/motion-graphs.md §6.9; thesis 3.6.2): adds the mirror of every state and path that lacks one
 * (W A = A*, W xy = (xy)*), flagged `inferred` so the view draws them dotted. Symmetric
 * states and paths are their own mirrors. Inferred items carry their originals' frames.
 */
export function racemise(graph: MotionGraph): MotionGraph {
  const nodes = graph.nodes.map((nd) => ({ ...nd }));
  const edges = graph.edges.map((e) => ({ ...e }));
  const byId = new Map(nodes.map((nd) => [nd.id, nd]));
  const mirrorOfNode = new Map<string, string>();
  for (const nd of nodes) {
    if (nd.symmetric) { mirrorOfNode.set(nd.id, nd.id); continue; }
    if (nd.mirrorOf) { mirrorOfNode.set(nd.id, nd.mirrorOf); continue; }
    const id = `${nd.id}*`;
    const name = nd.name.endsWith('*') ? nd.name.slice(0, -1) : nd.name + '*';
    const twin: GraphNode = { ...nd, id, name, mirrorOf: nd.id, x: -nd.x, inferred: true };
    nd.mirrorOf = id;
    mirrorOfNode.set(nd.id, id);
    mirrorOfNode.set(id, nd.id);
    byId.set(id, twin);
  }
  const added: GraphNode[] = [...byId.values()].filter((nd) => nd.inferred && !nodes.includes(nd));
  const outEdges: GraphEdge[] = [...edges];
  for (const e of edges) {
    if (e.symmetric || e.mirrorOf) continue;
    const from = mirrorOfNode.get(e.from) ?? e.from;
    const to = mirrorOfNode.get(e.to) ?? e.to;
    const id = `${e.id}*`;
    e.mirrorOf = id;
    outEdges.push({ ...e, id, name: `(${e.name})*`, from, to, mirrorOf: e.id, inferred: true });
  }
  return { nodes: [...nodes, ...added], edges: outEdges };
}
