/**
 * Exports of the motion graph and motifs: DOT (Graphviz), GraphML, node-link JSON, CSV.
 * Names keep the thesis notation as Unicode (U+0305 overline, ₁ subscripts, *).
 */
import type { Motif, MotionGraph } from './types';

function dotString(s: string): string {
  return '"' + s.replace(/\\/g, '\\\\').replace(/"/g, '\\"') + '"';
}

/**
 * Graphviz DOT. Reversible paths are `dir=both` (double-headed), racemised (inferred) items
 * dotted, symmetric states drawn as double circles.
 */
export function toDot(graph: MotionGraph, name = 'motion_graph'): string {
  const lines: string[] = [`digraph ${dotString(name)} {`, '  rankdir=LR;', '  node [shape=circle];'];
  for (const nd of graph.nodes) {
    const attrs = [
      `label=${dotString(nd.name)}`,
      `symmetric=${nd.symmetric}`,
      `frames=${dotString(nd.frames.join(' '))}`,
    ];
    if (nd.mirrorOf) attrs.push(`mirrorOf=${dotString(nd.mirrorOf)}`);
    if (nd.symmetric) attrs.push('shape=doublecircle');
    if (nd.inferred) attrs.push('style=dotted');
    lines.push(`  ${dotString(nd.id)} [${attrs.join(', ')}];`);
  }
  for (const e of graph.edges) {
    const attrs = [
      `label=${dotString(e.name)}`,
      `reversible=${e.reversible}`,
      `symmetric=${e.symmetric}`,
      `spans=${dotString(e.spans.map((s) => `${s.from}-${s.to}${s.backward ? 'b' : ''}`).join(' '))}`,
    ];
    if (e.reversible) attrs.push('dir=both');
    if (e.mirrorOf) attrs.push(`mirrorOf=${dotString(e.mirrorOf)}`);
    if (e.inferred) attrs.push('style=dotted');
    lines.push(`  ${dotString(e.from)} -> ${dotString(e.to)} [id=${dotString(e.id)}, ${attrs.join(', ')}];`);
  }
  lines.push('}');
  return lines.join('\n') + '\n';
}

function xml(s: string): string {
  return s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;').replace(/"/g, '&quot;');
}

/** GraphML with typed keys; frames and spans as space-separated text. */
export function toGraphML(graph: MotionGraph): string {
  const out: string[] = [
    '<?xml version="1.0" encoding="UTF-8"?>',
    '<graphml xmlns="http://graphml.graphdrawing.org/xmlns" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:schemaLocation="http://graphml.graphdrawing.org/xmlns http://graphml.graphdrawing.org/xmlns/1.0/graphml.xsd">',
    '  <key id="n_name" for="node" attr.name="name" attr.type="string"/>',
    '  <key id="n_symmetric" for="node" attr.name="symmetric" attr.type="boolean"/>',
    '  <key id="n_mirrorOf" for="node" attr.name="mirrorOf" attr.type="string"/>',
    '  <key id="n_frames" for="node" attr.name="frames" attr.type="string"/>',
    '  <key id="n_inferred" for="node" attr.name="inferred" attr.type="boolean"><default>false</default></key>',
    '  <key id="e_name" for="edge" attr.name="name" attr.type="string"/>',
    '  <key id="e_reversible" for="edge" attr.name="reversible" attr.type="boolean"/>',
    '  <key id="e_symmetric" for="edge" attr.name="symmetric" attr.type="boolean"/>',
    '  <key id="e_mirrorOf" for="edge" attr.name="mirrorOf" attr.type="string"/>',
    '  <key id="e_spans" for="edge" attr.name="spans" attr.type="string"/>',
    '  <key id="e_inferred" for="edge" attr.name="inferred" attr.type="boolean"><default>false</default></key>',
    '  <graph id="motion_graph" edgedefault="directed">',
  ];
  for (const nd of graph.nodes) {
    out.push(`    <node id="${xml(nd.id)}">`);
    out.push(`      <data key="n_name">${xml(nd.name)}</data>`);
    out.push(`      <data key="n_symmetric">${nd.symmetric}</data>`);
    if (nd.mirrorOf) out.push(`      <data key="n_mirrorOf">${xml(nd.mirrorOf)}</data>`);
    out.push(`      <data key="n_frames">${nd.frames.join(' ')}</data>`);
    if (nd.inferred) out.push('      <data key="n_inferred">true</data>');
    out.push('    </node>');
  }
  for (const e of graph.edges) {
    out.push(`    <edge id="${xml(e.id)}" source="${xml(e.from)}" target="${xml(e.to)}">`);
    out.push(`      <data key="e_name">${xml(e.name)}</data>`);
    out.push(`      <data key="e_reversible">${e.reversible}</data>`);
    out.push(`      <data key="e_symmetric">${e.symmetric}</data>`);
    if (e.mirrorOf) out.push(`      <data key="e_mirrorOf">${xml(e.mirrorOf)}</data>`);
    out.push(`      <data key="e_spans">${e.spans.map((s) => `${s.from}-${s.to}${s.backward ? 'b' : ''}`).join(' ')}</data>`);
    if (e.inferred) out.push('      <data key="e_inferred">true</data>');
    out.push('    </edge>');
  }
  out.push('  </graph>', '</graphml>');
  return out.join('\n') + '\n';
}

/** Motifs as CSV: label,from,to,period_s (frames 1-based; period empty when none). */
export function motifsToCsv(motifs: Motif[]): string {
  const rows = ['label,from,to,period_s'];
  for (const m of motifs) rows.push(`${m.label},${m.from},${m.to},${m.period_s ?? ''}`);
  return rows.join('\n') + '\n';
}

/** Node-link JSON (the shape d3-force and networkx's node_link_graph read). */
export function toNodeLink(graph: MotionGraph): { directed: true; multigraph: true; nodes: unknown[]; links: unknown[] } {
  return {
    directed: true,
    multigraph: true,
    nodes: graph.nodes.map((nd) => ({ ...nd })),
    links: graph.edges.map((e) => ({ ...e, source: e.from, target: e.to, key: e.id })),
  };
}
