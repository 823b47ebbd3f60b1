/**
 * Exports of the motion graph and motifs: DOT (Graphviz), GraphML, node-link JSON, CSV.
 * Names keep the thesis notation as Unicode (U+0305 overline, ₁ subscripts, *).
 */
import type { Motif, MotionGraph } from './types';

function dotString(s: string): string {
  return '"' + s.replace(/\\/g, '\\\\').replace(/"/g, '\\"') + '"';
}

/** One motif as text: `label from-to [period_s] score` (for the DOT and GraphML exports). */
function motifText(m: Motif): string {
  return `${m.label} ${m.from}-${m.to}${m.period_s !== undefined ? ` period=${m.period_s}` : ''} score=${m.score}`;
}

/**
 * Graphviz DOT. Reversible paths are `dir=both` (double-headed), racemised (inferred) items
 * dotted, symmetric states drawn as double circles; weak states and paths (low score) drawn
 * lighter. With `motifs`, the reading is carried as a graph attribute, one motif per line.
 */
export function toDot(graph: MotionGraph, name = 'motion_graph', motifs?: readonly Motif[]): string {
  const lines: string[] = [`digraph ${dotString(name)} {`, '  rankdir=LR;', '  node [shape=circle];'];
  if (motifs) lines.push(`  motifs=${dotString(motifs.map(motifText).join('\n'))};`);
  for (const nd of graph.nodes) {
    const attrs = [
      `label=${dotString(nd.name)}`,
      `symmetric=${nd.symmetric}`,
      `frames=${dotString(nd.frames.join(' '))}`,
      `score=${nd.score}`,
      `color=${dotString(grey(nd.score))}`,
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
      `score=${e.score}`,
      `color=${dotString(grey(e.score))}`,
    ];
    if (e.reversible) attrs.push('dir=both');
    if (e.mirrorOf) attrs.push(`mirrorOf=${dotString(e.mirrorOf)}`);
    if (e.inferred) attrs.push('style=dotted');
    lines.push(`  ${dotString(e.from)} -> ${dotString(e.to)} [id=${dotString(e.id)}, ${attrs.join(', ')}];`);
  }
  lines.push('}');
  return lines.join('\n') + '\n';
}

/** Black for a score of 1, fading to light grey as the reading weakens (score ½ and below). */
function grey(score: number): string {
  const v = Math.round(Math.max(0, Math.min(1, 2 * (1 - score))) * 0xc0);
  const h = v.toString(16).padStart(2, '0');
  return `#${h}${h}${h}`;
}

function xml(s: string): string {
  return s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;').replace(/"/g, '&quot;');
}

/**
 * GraphML with typed keys; frames and spans as space-separated text; each state's and path's
 * score; with `motifs`, the reading as graph data (one motif per line).
 */
export function toGraphML(graph: MotionGraph, motifs?: readonly Motif[]): string {
  const out: string[] = [
    '<?xml version="1.0" encoding="UTF-8"?>',
    '<graphml xmlns="http://graphml.graphdrawing.org/xmlns" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:schemaLocation="http://graphml.graphdrawing.org/xmlns http://graphml.graphdrawing.org/xmlns/1.0/graphml.xsd">',
    '  <key id="n_name" for="node" attr.name="name" attr.type="string"/>',
    '  <key id="n_symmetric" for="node" attr.name="symmetric" attr.type="boolean"/>',
    '  <key id="n_mirrorOf" for="node" attr.name="mirrorOf" attr.type="string"/>',
    '  <key id="n_frames" for="node" attr.name="frames" attr.type="string"/>',
    '  <key id="n_inferred" for="node" attr.name="inferred" attr.type="boolean"><default>false</default></key>',
    '  <key id="n_score" for="node" attr.name="score" attr.type="double"/>',
    '  <key id="e_name" for="edge" attr.name="name" attr.type="string"/>',
    '  <key id="e_reversible" for="edge" attr.name="reversible" attr.type="boolean"/>',
    '  <key id="e_symmetric" for="edge" attr.name="symmetric" attr.type="boolean"/>',
    '  <key id="e_mirrorOf" for="edge" attr.name="mirrorOf" attr.type="string"/>',
    '  <key id="e_spans" for="edge" attr.name="spans" attr.type="string"/>',
    '  <key id="e_inferred" for="edge" attr.name="inferred" attr.type="boolean"><default>false</default></key>',
    '  <key id="e_score" for="edge" attr.name="score" attr.type="double"/>',
    '  <key id="g_motifs" for="graph" attr.name="motifs" attr.type="string"/>',
    '  <graph id="motion_graph" edgedefault="directed">',
  ];
  if (motifs) out.push(`    <data key="g_motifs">${xml(motifs.map(motifText).join('\n'))}</data>`);
  for (const nd of graph.nodes) {
    out.push(`    <node id="${xml(nd.id)}">`);
    out.push(`      <data key="n_name">${xml(nd.name)}</data>`);
    out.push(`      <data key="n_symmetric">${nd.symmetric}</data>`);
    if (nd.mirrorOf) out.push(`      <data key="n_mirrorOf">${xml(nd.mirrorOf)}</data>`);
    out.push(`      <data key="n_frames">${nd.frames.join(' ')}</data>`);
    out.push(`      <data key="n_score">${nd.score}</data>`);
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
    out.push(`      <data key="e_score">${e.score}</data>`);
    if (e.inferred) out.push('      <data key="e_inferred">true</data>');
    out.push('    </edge>');
  }
  out.push('  </graph>', '</graphml>');
  return out.join('\n') + '\n';
}

/** Motifs as CSV: label,from,to,period_s,score (frames 1-based; period empty when none). */
export function motifsToCsv(motifs: readonly Motif[]): string {
  const rows = ['label,from,to,period_s,score'];
  for (const m of motifs) rows.push(`${m.label},${m.from},${m.to},${m.period_s ?? ''},${m.score}`);
  return rows.join('\n') + '\n';
}

/**
 * Node-link JSON (the shape d3-force and networkx's node_link_graph read); states and paths
 * carry their score, and with `motifs` the reading sits in `graph.motifs`.
 */
export function toNodeLink(graph: MotionGraph, motifs?: readonly Motif[]): { directed: true; multigraph: true; graph: { motifs?: Motif[] }; nodes: unknown[]; links: unknown[] } {
  return {
    directed: true,
    multigraph: true,
    graph: motifs ? { motifs: motifs.map((m) => ({ ...m })) } : {},
    nodes: graph.nodes.map((nd) => ({ ...nd })),
    links: graph.edges.map((e) => ({ ...e, source: e.from, target: e.to, key: e.id })),
  };
}
