import { writeFileSync } from 'node:fs';
import { loadTrial, matricesInput, REAL_TRIALS } from '../bench/graphData';
import { readMotion } from '../src/graph/index';
const out: Record<string, unknown> = {};
for (const t of REAL_TRIALS) {
  const t0 = Date.now();
  const m = loadTrial('/work/shared/data', t, 4);
  const r = readMotion(matricesInput(m));
  out[t] = r.graph;
  console.log(t, m.n, r.graph.nodes.length, r.graph.edges.length, Date.now() - t0, 'ms');
}
writeFileSync('/tmp/d14/graphs.json', JSON.stringify(out));
