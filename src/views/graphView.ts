/**
 * The motion graph view (docs/motion-graphs.md §6; thesis Figs. 10, 64–71): states laid out in
 * the composite basis — symmetric states on the vertical symmetry axis, A on one side and
 * A* opposite — paths as arrows, double-headed when reversible, loops for paths that return
 * to their state, racemised mirrors dotted. Labels in the thesis's notation (overbar, *,
 * subscripts). Hover a state or path to highlight its frames, click to play them; thresholds
 * and the racemisation toggle live in the panel; the drawing exports as SVG.
 *
 * Also here: the motif band, the motifs as coloured spans along the triangle's time axis, and
 * the span overlay, which lights a hovered state's visits or a path's traversals on the triangle.
 *
 * The view draws and reports; it computes nothing. The page runs analyzeMotion and calls
 * `setAnalysis`; hover/play/threshold changes come back through callbacks and as DOM events
 * on the host ('graph-hover', 'graph-play', 'graph-thresholds', detail as in the callbacks).
 */
import { forceCollide, forceSimulation, forceX, forceY, select, type Selection } from 'd3';
import { DEFAULT_THRESHOLDS, racemise, type GraphThresholds } from '../graph/index';
import type { GraphEdge, GraphNode, Motif, MotifLabel, MotionAnalysis, MotionGraph } from '../graph/types';
import { PLOT_MARGIN } from './triangle';
import { toScreen, type Viewport } from './triangleGeometry';

/** What a hovered or clicked state or path stands for: 1-based file frames, inclusive. */
export interface GraphFrames {
  kind: 'node' | 'edge';
  id: string;
  name: string;
  /** Turning or dwell frames of a state's visits (empty for a path). */
  frames: number[];
  /** Spans: a state's dwells, a path's traversals. */
  spans: { from: number; to: number; backward?: boolean }[];
  /** Added by racemisation: its frames are its mirror's (seen mirrored). */
  inferred: boolean;
}

export interface GraphViewOptions {
  onHover?: (f: GraphFrames | null) => void;
  onPlay?: (f: GraphFrames) => void;
  /** Thresholds edited in the panel; the page re-runs analyzeMotion and calls setAnalysis. */
  onThresholds?: (t: GraphThresholds) => void;
  /** Initial thresholds shown in the controls (default DEFAULT_THRESHOLDS). */
  thresholds?: GraphThresholds;
  /** Show the panel's own SVG button (default true; off when the page has its own exports). */
  svgButton?: boolean;
}

export interface GraphView {
  /** Draws a new analysis (null clears the view). */
  setAnalysis(a: MotionAnalysis | null): void;
  setRacemic(on: boolean): void;
  /** The time cursor (1-based file frame): the state or path it is in is marked. */
  setCursor(frame: number | null): void;
  setThresholds(t: GraphThresholds): void;
  /** A standalone SVG document of the drawing (styles inlined). */
  toSVG(): string;
  /** The graph as drawn: the analysis's, or racemised when the toggle is on. */
  shownGraph(): MotionGraph | null;
  readonly svg: SVGSVGElement;
  destroy(): void;
}

const W = 560;
const H = 380;
const PAD = 46;
const R = 15;
const OVERLINE = '\u0305';
const STYLE_ID = 'motion-graph-style';

/** Styles as attributes-in-CSS so the exported SVG looks the same on its own. */
const SVG_CSS = `
.mg-bg { fill: #15181e; }
.mg-axis { stroke: #5d6575; stroke-dasharray: 4 4; stroke-width: 1; }
.mg-axis-label { fill: #8d95a5; font: 12px system-ui, sans-serif; }
.mg-node circle { fill: #1d2129; stroke: #e4e7ee; stroke-width: 1.6; }
.mg-node.symmetric circle { stroke: #ffffff; fill: #2b3039; }
.mg-node.inferred circle { stroke-dasharray: 3 3; stroke: #8d95a5; }
.mg-node text { fill: #e4e7ee; font: 600 17px Georgia, 'Times New Roman', serif; text-anchor: middle; dominant-baseline: central; pointer-events: none; }
.mg-node.inferred text { fill: #8d95a5; }
.mg-edge path.line { fill: none; stroke: #c9ced8; stroke-width: 1.5; }
.mg-edge path.hit { fill: none; stroke: transparent; stroke-width: 12; }
.mg-edge.inferred path.line { stroke-dasharray: 4 4; stroke: #8d95a5; }
.mg-edge text { fill: #c9ced8; font: italic 15px Georgia, 'Times New Roman', serif; text-anchor: middle; dominant-baseline: central; pointer-events: none; paint-order: stroke; stroke: #15181e; stroke-width: 3px; }
.mg-edge.inferred text { fill: #8d95a5; }
.mg-hot circle, .mg-hot path.line { stroke: #7aa2f7 !important; stroke-width: 2.6 !important; }
.mg-hot text { fill: #a9c1ff !important; }
.mg-cursor circle { stroke: #ffd166; }
.mg-cursor path.line { stroke: #ffd166; }
.mg-arrow { fill: #c9ced8; }
.mg-arrow-dim { fill: #8d95a5; }
.mg-empty { fill: #8d95a5; font: 13px system-ui, sans-serif; text-anchor: middle; }
`;

const PANEL_CSS = `
.mg-panel { display: grid; gap: 6px; }
.mg-head { display: flex; flex-wrap: wrap; gap: 6px 14px; align-items: center; font-size: 12.5px; }
.mg-head .mg-title { font-size: 13px; text-transform: uppercase; letter-spacing: 0.06em; color: var(--muted, #8d95a5); font-weight: 600; }
.mg-class { color: var(--text, #e4e7ee); }
.mg-head label { color: var(--muted, #8d95a5); }
.mg-controls { display: flex; flex-wrap: wrap; gap: 4px 14px; font-size: 12px; color: var(--muted, #8d95a5); }
.mg-controls label { display: inline-flex; gap: 4px; align-items: center; }
.mg-controls input[type=number] { width: 4.2em; background: var(--panel-2, #1d2129); color: inherit; border: 1px solid var(--line, #2a2f39); border-radius: 4px; padding: 1px 3px; }
.mg-svg { width: 100%; height: auto; max-height: 460px; display: block; border-radius: 6px; }
.mg-band { width: 100%; display: block; }
.mg-band text { fill: var(--muted, #8d95a5); font: 10px system-ui, sans-serif; dominant-baseline: central; }
.mg-band rect.span { cursor: pointer; }
.mg-band rect.span:hover { stroke: #fff; stroke-width: 1; }
.mg-band .mg-band-hl { fill: rgba(122, 162, 247, 0.28); stroke: #7aa2f7; stroke-width: 1; }
.mg-band .mg-band-cursor { stroke: #ffe08a; stroke-width: 1.5; }
.mg-spans .mg-span-tri { fill: rgba(122, 162, 247, 0.16); stroke: #7aa2f7; stroke-width: 1.3; }
.mg-spans .mg-span-axis { fill: #7aa2f7; }
.mg-spans .mg-span-pair { fill: none; stroke: #ffffff; stroke-width: 1.5; }
.mg-spans .mg-span-ridge { fill: none; stroke: #ffffff; stroke-width: 2; stroke-opacity: 0.9; stroke-linecap: round; }
`;

function ensureStyle(): void {
  if (document.getElementById(STYLE_ID)) return;
  const st = document.createElement('style');
  st.id = STYLE_ID;
  st.textContent = PANEL_CSS;
  document.head.appendChild(st);
}

/**
 * How opaque a reading is drawn: a score of 1 (an exact match) fully, one at the proximity
 * limit (½) or below faintly — weak readings lighter.
 */
export function scoreOpacity(score: number): number {
  const s = Math.max(0, Math.min(1, 2 * score - 1));
  return Math.round((0.25 + 0.75 * s) * 100) / 100;
}

/** A motif label in words: 'anti-phase-cycle' → 'anti-phase cycle'. */
export function motifWords(label: string): string {
  return label.replace(/-/g, ' ').replace(/^anti /, 'anti-');
}

/** Splits a thesis-notation name into runs with and without an overline. */
export function notationRuns(name: string): { text: string; bar: boolean }[] {
  const runs: { text: string; bar: boolean }[] = [];
  const chars = [...name];
  for (let k = 0; k < chars.length; k++) {
    const ch = chars[k]!;
    if (ch === OVERLINE) continue;
    const bar = chars[k + 1] === OVERLINE;
    const last = runs[runs.length - 1];
    if (last && last.bar === bar) last.text += ch;
    else runs.push({ text: ch, bar });
  }
  return runs;
}

function setNotation(text: Selection<SVGTextElement, unknown, null, undefined>, name: string): void {
  text.selectAll('tspan').remove();
  for (const run of notationRuns(name)) {
    const t = text.append('tspan').text(run.text);
    if (run.bar) t.attr('text-decoration', 'overline').style('text-decoration', 'overline');
  }
}

interface Placed extends GraphNode { px: number; py: number }

/**
 * Screen positions: the composite-basis coordinates (x antisymmetric, y symmetric) scaled
 * into the box, then spread apart where states would overlap (symmetric states stay on the
 * axis, mirror pairs stay mirror images).
 */
function place(nodes: GraphNode[]): Placed[] {
  const maxX = Math.max(1e-9, ...nodes.map((n) => Math.abs(n.x)));
  const ys = nodes.map((n) => n.y);
  const minY = Math.min(...ys);
  const spanY = Math.max(...ys) - minY;
  const cx = W / 2;
  const target = nodes.map((n) => ({
    tx: n.symmetric ? cx : cx + (n.x / maxX) * (W / 2 - PAD) * 0.85 + Math.sign(n.x || -1) * 30,
    ty: spanY < 1e-6 ? H / 2 : PAD + ((n.y - minY) / spanY) * (H - 2 * PAD),
  }));
  const sim = nodes.map((n, k) => ({ ...target[k]!, x: target[k]!.tx, y: target[k]!.ty, fx: n.symmetric ? cx : undefined as number | undefined }));
  forceSimulation(sim)
    .force('x', forceX<(typeof sim)[number]>((d) => d.tx).strength(0.3))
    .force('y', forceY<(typeof sim)[number]>((d) => d.ty).strength(0.3))
    .force('collide', forceCollide(R * 2.6))
    .stop()
    .tick(120);
  const placed: Placed[] = nodes.map((n, k) => ({
    ...n,
    px: Math.max(PAD / 2, Math.min(W - PAD / 2, sim[k]!.x)),
    py: Math.max(PAD / 2, Math.min(H - PAD / 2, sim[k]!.y)),
  }));
  const byId = new Map(placed.map((p) => [p.id, p]));
  for (const p of placed) {
    const m = p.mirrorOf ? byId.get(p.mirrorOf) : undefined;
    if (!m || p.symmetric || m.symmetric || p.name.endsWith('*')) continue;
    // Keep the pair exactly mirrored about the axis: A left, A* right.
    const dx = Math.max(R * 1.6, (Math.abs(p.px - cx) + Math.abs(m.px - cx)) / 2);
    const y = (p.py + m.py) / 2;
    p.px = cx - dx; m.px = cx + dx;
    p.py = y; m.py = y;
  }
  return placed;
}

/** SVG path of an edge; parallel edges between one pair bow apart, loops sit above. */
function edgePath(a: Placed, b: Placed, bend: number, loopIndex: number): { d: string; lx: number; ly: number } {
  if (a.id === b.id) {
    const s = R + 4 + loopIndex * 10;
    const up = a.px >= W / 2 ? 1 : -1; // loops point away from the axis
    const x0 = a.px + up * R * 0.5;
    const y0 = a.py - R * 0.85;
    const x1 = a.px + up * R * 0.95;
    const y1 = a.py + R * 0.3 - R;
    const c1x = a.px + up * (s * 0.6);
    const c1y = a.py - R - s * 2.2;
    const c2x = a.px + up * (R + s * 2.2);
    const c2y = a.py - R - s * 0.4;
    return { d: `M${x0},${y0} C${c1x},${c1y} ${c2x},${c2y} ${x1},${y1}`, lx: a.px + up * (R + s * 1.1), ly: a.py - R - s * 1.5 };
  }
  const dx = b.px - a.px;
  const dy = b.py - a.py;
  const L = Math.hypot(dx, dy) || 1;
  const ux = dx / L;
  const uy = dy / L;
  const sx = a.px + ux * R;
  const sy = a.py + uy * R;
  const ex = b.px - ux * (R + 2);
  const ey = b.py - uy * (R + 2);
  const mx = (sx + ex) / 2 - uy * bend;
  const my = (sy + ey) / 2 + ux * bend;
  // The label sits beside the curve's midpoint (half the control offset), on its outer side.
  const side = bend === 0 ? 1 : Math.sign(bend);
  const off = bend / 2 + side * 11;
  return { d: `M${sx},${sy} Q${mx},${my} ${ex},${ey}`, lx: (sx + ex) / 2 - uy * off, ly: (sy + ey) / 2 + ux * off };
}

function framesOfNode(n: GraphNode): GraphFrames {
  return { kind: 'node', id: n.id, name: n.name, frames: n.frames, spans: n.dwell.map(([from, to]) => ({ from, to })), inferred: !!n.inferred };
}

function framesOfEdge(e: GraphEdge): GraphFrames {
  return { kind: 'edge', id: e.id, name: e.name, frames: [], spans: e.spans.map((s) => ({ ...s })), inferred: !!e.inferred };
}

/** Mounts the motion-graph panel into `host` (e.g. `<section id="graph-panel">`). */
export function mountGraphView(host: HTMLElement, opts: GraphViewOptions = {}): GraphView {
  ensureStyle();
  const root = document.createElement('div');
  root.className = 'mg-panel';
  root.innerHTML = `
    <div class="mg-head">
      <span class="mg-title">Motion graph</span>
      <span class="mg-class" data-testid="graph-classification">–</span>
      <label class="check"><input type="checkbox" data-testid="graph-racemic"> racemise (add mirrors, dotted)</label>
      <button type="button" data-testid="graph-svg">SVG</button>
    </div>
    <form class="mg-controls" data-testid="graph-thresholds">
      <label title="Proximity: two states count as the same when their joints differ by about this angle (Z ≥ ½); separate from the plot's colour θ½">proximity θ½ <input type="number" name="thetaHalf" min="1" max="60" step="0.5">°</label>
      <label title="A pose is symmetric when it differs from its mirror by less than this">θs <input type="number" name="thetaS" min="0.5" max="60" step="0.5">°</label>
      <label title="Shortest dwell that counts as stillness">stillness ≥ <input type="number" name="minStillness" min="0.05" max="10" step="0.05"> s</label>
      <label title="States closer than this are one node of the graph">cluster <input type="number" name="clusterTolerance" min="1" max="60" step="0.5">°</label>
    </form>`;
  host.appendChild(root);
  const svgSel = select(root).append('svg')
    .attr('class', 'mg-svg')
    .attr('viewBox', `0 0 ${W} ${H}`)
    .attr('role', 'img')
    .attr('aria-label', 'Motion graph in the composite basis')
    .attr('data-testid', 'graph-svg-drawing');
  const svg = svgSel.node()!;
  svgSel.append('style').text(SVG_CSS);
  const defs = svgSel.append('defs');
  for (const [id, cls] of [['mg-arrow', 'mg-arrow'], ['mg-arrow-dim', 'mg-arrow-dim']] as const) {
    defs.append('marker').attr('id', `${id}-end`).attr('viewBox', '0 0 10 10').attr('refX', 9).attr('refY', 5)
      .attr('markerWidth', 7).attr('markerHeight', 7).attr('orient', 'auto')
      .append('path').attr('d', 'M0,0 L10,5 L0,10 z').attr('class', cls);
    defs.append('marker').attr('id', `${id}-start`).attr('viewBox', '0 0 10 10').attr('refX', 1).attr('refY', 5)
      .attr('markerWidth', 7).attr('markerHeight', 7).attr('orient', 'auto')
      .append('path').attr('d', 'M10,0 L0,5 L10,10 z').attr('class', cls);
  }
  svgSel.append('rect').attr('class', 'mg-bg').attr('width', W).attr('height', H).attr('rx', 6);
  const axis = svgSel.append('g');
  axis.append('line').attr('class', 'mg-axis').attr('x1', W / 2).attr('x2', W / 2).attr('y1', 10).attr('y2', H - 10);
  axis.append('text').attr('class', 'mg-axis-label').attr('x', W / 2 + 6).attr('y', 18).text('symmetry axis (S)');
  axis.append('text').attr('class', 'mg-axis-label').attr('x', 12).attr('y', H - 12).text('A');
  axis.append('text').attr('class', 'mg-axis-label').attr('x', W - 22).attr('y', H - 12).text('A*');
  const edgeLayer = svgSel.append('g').attr('class', 'mg-edges');
  const nodeLayer = svgSel.append('g').attr('class', 'mg-nodes');
  const empty = svgSel.append('text').attr('class', 'mg-empty').attr('x', W / 2).attr('y', H / 2).text('No clip analysed yet');

  const classEl = root.querySelector<HTMLElement>('.mg-class')!;
  const racemicBox = root.querySelector<HTMLInputElement>('[data-testid="graph-racemic"]')!;
  const form = root.querySelector<HTMLFormElement>('form')!;
  let analysis: MotionAnalysis | null = null;
  let racemic = false;
  let thresholds: GraphThresholds = { ...(opts.thresholds ?? DEFAULT_THRESHOLDS) };
  let cursorFrame: number | null = null;

  const emit = (type: string, detail: unknown) => host.dispatchEvent(new CustomEvent(type, { detail, bubbles: true }));
  const hover = (f: GraphFrames | null) => { opts.onHover?.(f); emit('graph-hover', f); };
  const play = (f: GraphFrames) => { opts.onPlay?.(f); emit('graph-play', f); };

  function showThresholds(): void {
    for (const k of ['thetaHalf', 'thetaS', 'minStillness', 'clusterTolerance'] as const) {
      const input = form.elements.namedItem(k) as HTMLInputElement | null;
      if (input) input.value = String(thresholds[k]);
    }
  }
  form.addEventListener('change', () => {
    const next = { ...thresholds };
    for (const k of ['thetaHalf', 'thetaS', 'minStillness', 'clusterTolerance'] as const) {
      const v = Number((form.elements.namedItem(k) as HTMLInputElement).value);
      if (Number.isFinite(v) && v > 0) next[k] = v;
    }
    thresholds = next;
    showThresholds();
    opts.onThresholds?.(next);
    emit('graph-thresholds', next);
  });
  form.addEventListener('submit', (ev) => ev.preventDefault());
  racemicBox.addEventListener('change', () => { racemic = racemicBox.checked; draw(); });
  const svgButton = root.querySelector<HTMLButtonElement>('[data-testid="graph-svg"]')!;
  if (opts.svgButton === false) svgButton.remove();
  svgButton.addEventListener('click', () => {
    const blob = new Blob([toSVG()], { type: 'image/svg+xml' });
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = 'motion-graph.svg';
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  });

  function shown(): MotionGraph | null {
    if (!analysis) return null;
    return racemic ? racemise(analysis.graph) : analysis.graph;
  }

  function draw(): void {
    const g = shown();
    edgeLayer.selectAll('*').remove();
    nodeLayer.selectAll('*').remove();
    if (!analysis) {
      classEl.textContent = '–';
    } else {
      const c = analysis.classification;
      classEl.textContent = `${c.labels.join(', ') || 'no dominant motif'}${c.period_s ? ` · period ${c.period_s.toFixed(2)} s` : ''} · symmetric ${(100 * c.symmetricFraction).toFixed(0)} %`;
    }
    empty.attr('display', g && g.nodes.length ? 'none' : 'inline').text(analysis ? 'No states found' : 'No clip analysed yet');
    if (!g || g.nodes.length === 0) return;
    const placed = place(g.nodes);
    const byId = new Map(placed.map((p) => [p.id, p]));
    // Parallel edges between the same pair bow apart; loops stack.
    const pairCount = new Map<string, number>();
    const edges = g.edges.map((e) => {
      const key = [e.from, e.to].sort().join('|');
      const k = pairCount.get(key) ?? 0;
      pairCount.set(key, k + 1);
      return { e, k };
    });
    const pairTotal = new Map(pairCount);
    for (const { e, k } of edges) {
      const a = byId.get(e.from)!;
      const b = byId.get(e.to)!;
      const total = pairTotal.get([e.from, e.to].sort().join('|'))!;
      const sign = e.from < e.to ? 1 : -1;
      const bend = a === b || total === 1 ? 0 : (k - (total - 1) / 2) * 70 * sign;
      const { d, lx, ly } = edgePath(a, b, bend, k);
      const marker = e.inferred ? 'mg-arrow-dim' : 'mg-arrow';
      const grp = edgeLayer.append('g')
        .attr('class', `mg-edge${e.inferred ? ' inferred' : ''}${e.symmetric ? ' symmetric' : ''}`)
        .attr('data-id', e.id)
        .attr('data-testid', `graph-edge-${e.id}`)
        .attr('tabindex', 0)
        .attr('role', 'button')
        .attr('aria-label', `path ${e.name.replace(new RegExp(OVERLINE, 'g'), '')}${e.reversible ? ', reversible' : ''}, ${e.spans.length} traversal${e.spans.length === 1 ? '' : 's'}`)
        .attr('data-score', e.score)
        .attr('opacity', scoreOpacity(e.score));
      grp.append('path').attr('class', 'line').attr('d', d)
        .attr('marker-end', `url(#${marker}-end)`)
        .attr('marker-start', e.reversible ? `url(#${marker}-start)` : null);
      grp.append('path').attr('class', 'hit').attr('d', d);
      setNotation(grp.append('text').attr('x', lx).attr('y', ly), e.name);
      grp.append('title').text(`${e.name} (score ${e.score.toFixed(2)}): ${e.spans.map((s) => `${s.from}–${s.to}${s.backward ? ' (back)' : ''}`).join(', ')}`);
      bindItem(grp, framesOfEdge(e));
    }
    for (const p of placed) {
      const grp = nodeLayer.append('g')
        .attr('class', `mg-node${p.symmetric ? ' symmetric' : ''}${p.inferred ? ' inferred' : ''}`)
        .attr('data-id', p.id)
        .attr('data-testid', `graph-node-${p.id}`)
        .attr('transform', `translate(${p.px},${p.py})`)
        .attr('tabindex', 0)
        .attr('role', 'button')
        .attr('aria-label', `state ${p.name.replace(new RegExp(OVERLINE, 'g'), '')}${p.symmetric ? ', symmetric' : ''}, ${p.frames.length} visit${p.frames.length === 1 ? '' : 's'}`)
        .attr('data-score', p.score)
        .attr('opacity', scoreOpacity(p.score));
      grp.append('circle').attr('r', R);
      setNotation(grp.append('text'), p.name);
      grp.append('title').text(`${p.name} (score ${p.score.toFixed(2)}): frames ${p.frames.join(', ')}`);
      bindItem(grp, framesOfNode(p));
    }
    markCursor();
  }

  function bindItem(grp: Selection<SVGGElement, unknown, null, undefined>, f: GraphFrames): void {
    grp.on('pointerenter focus', () => { grp.classed('mg-hot', true); hover(f); })
      .on('pointerleave blur', () => { grp.classed('mg-hot', false); hover(null); })
      .on('click', () => play(f))
      .on('keydown', (ev: KeyboardEvent) => { if (ev.key === 'Enter' || ev.key === ' ') { ev.preventDefault(); play(f); } });
  }

  function markCursor(): void {
    const g = shown();
    svgSel.selectAll('.mg-cursor').classed('mg-cursor', false);
    if (!g || cursorFrame === null) return;
    const f = cursorFrame;
    const node = g.nodes.find((n) => !n.inferred && n.dwell.some(([a, b]) => f >= a - 1 && f <= b + 1));
    const edge = node ? undefined : g.edges.find((e) => !e.inferred && e.spans.some((s) => f >= s.from && f <= s.to));
    const id = node?.id ?? edge?.id;
    if (id) svgSel.selectAll(`[data-id="${CSS.escape(id)}"]`).classed('mg-cursor', true);
  }

  function toSVG(): string {
    const clone = svg.cloneNode(true) as SVGSVGElement;
    clone.setAttribute('xmlns', 'http://www.w3.org/2000/svg');
    clone.setAttribute('width', String(W));
    clone.setAttribute('height', String(H));
    clone.querySelectorAll('.mg-hot, .mg-cursor').forEach((el) => el.classList.remove('mg-hot', 'mg-cursor'));
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + new XMLSerializer().serializeToString(clone);
  }

  showThresholds();
  draw();
  return {
    setAnalysis(a) { analysis = a; draw(); },
    setRacemic(on) { racemic = on; racemicBox.checked = on; draw(); },
    setCursor(frame) { cursorFrame = frame; markCursor(); },
    setThresholds(t) { thresholds = { ...t }; showThresholds(); },
    toSVG,
    shownGraph: shown,
    svg,
    destroy() { root.remove(); },
  };
}

// ───────────────────────────── the motif band ─────────────────────────────

/** Colours by family: red for Z-only motifs, cyan for mirrored ones, grey/white symmetric. */
export const MOTIF_COLOURS: Record<MotifLabel, string> = {
  'stillness': '#8d95a5',
  'state-repetition': '#c77d7d',
  'path-repetition': '#ff8a8a',
  'path-reversal': '#ffb36b',
  'symmetric-path': '#e4e7ee',
  'reflected-state-repetition': '#5fd0d0',
  'symmetric-cycle': '#cfd6e6',
  'asymmetric-cycle': '#ff5c5c',
  'symmetric-palindrome': '#b8c4ff',
  'asymmetric-palindrome': '#ff9f43',
  'anti-phase-cycle': '#3fe0e0',
  'anti-palindrome': '#4da3ff',
};

export interface MotifBandOptions {
  onHover?: (m: Motif | null) => void;
  onClick?: (m: Motif) => void;
}

/** The triangle's time axis: frame x (0-based page frame) sits at left + (x − x0)·k pixels. */
export interface TimeAxis {
  /** Frame at the left edge of the plot (the triangle's viewport x0). */
  x0: number;
  /** Pixels per frame. */
  k: number;
  /** Left edge of the plot and its width, CSS pixels from the band's left. */
  left: number;
  width: number;
}

export interface MotifBand {
  /**
   * Motifs to draw (1-based file frames, as analyzeMotion gives them); `base` is the file
   * frame of page frame 0 (default 1).
   */
  setMotifs(motifs: Motif[], base?: number): void;
  /** Follows the triangle's zoom and pan exactly (its viewport and margins). */
  setAxis(axis: TimeAxis): void;
  /** The time window shown, 1-based frames [from, to] (an approximate axis, without setAxis). */
  setView(from: number, to: number): void;
  /** Width in CSS pixels of the time axis (and its left offset), with setView. */
  setWidth(width: number, left?: number): void;
  /** Spans of page frames [from, to) drawn over every lane (e.g. a hovered graph state). */
  setHighlights(spans: readonly { from: number; to: number }[] | null): void;
  /** The time cursor (page frame), or null. */
  setCursor(frame: number | null): void;
  readonly svg: SVGSVGElement;
  destroy(): void;
}

const LANE = 9;
const LANE_GAP = 2;
/** Lane order: the Z/Z* motifs first, then the plain ones. */
const LANE_ORDER: MotifLabel[] = [
  'anti-palindrome', 'anti-phase-cycle', 'symmetric-palindrome', 'asymmetric-palindrome', 'symmetric-cycle',
  'asymmetric-cycle', 'stillness', 'symmetric-path', 'path-repetition', 'path-reversal', 'state-repetition',
  'reflected-state-repetition',
];

/**
 * Mounts a band of motif lanes (one per label present) to sit under the triangle's time
 * axis: each motif a coloured span at the frames it covers, the lane names right of the plot;
 * hover and click report it.
 */
export function mountMotifBand(host: HTMLElement, opts: MotifBandOptions = {}): MotifBand {
  ensureStyle();
  const svgSel = select(host).append('svg').attr('class', 'mg-band').attr('data-testid', 'motif-band');
  const lanesG = svgSel.append('g');
  const marks = svgSel.append('g').attr('class', 'mg-band-marks').attr('pointer-events', 'none');
  const cursorLine = svgSel.append('line').attr('class', 'mg-band-cursor').attr('pointer-events', 'none');
  let motifs: Motif[] = [];
  let base = 1;
  let axis: TimeAxis | null = null;
  let from = 1;
  let to = 2;
  let width = host.clientWidth || 600;
  let left = 0;
  let highlights: readonly { from: number; to: number }[] | null = null;
  let cursor: number | null = null;
  let height = LANE;

  /** The mapping in use: page frame (cell centre) → x. */
  function xOf(f: number): number {
    if (axis) return axis.left + (f - axis.x0) * axis.k;
    // setView's window, 1-based [from, to]: page frame f is file frame f + 1.
    return left + ((f + 1 - from) / Math.max(1, to - from)) * (width - left);
  }
  function plotRange(): [number, number] {
    return axis ? [axis.left, axis.left + axis.width] : [left, width];
  }
  const pixelsPerFrame = () => (axis ? axis.k : (width - left) / Math.max(1, to - from));

  function draw(): void {
    lanesG.selectAll('*').remove();
    const lanes = LANE_ORDER.filter((l) => motifs.some((m) => m.label === l));
    height = Math.max(LANE, lanes.length * (LANE + LANE_GAP));
    const full = Math.max(host.clientWidth, axis ? axis.left + axis.width : width);
    svgSel.attr('width', full).attr('height', height).attr('viewBox', `0 0 ${full} ${height}`);
    const [x0, x1] = plotRange();
    const half = pixelsPerFrame() / 2;
    lanes.forEach((label, k) => {
      const y = k * (LANE + LANE_GAP);
      // Lane names sit right of the plot, where the triangle keeps its legend.
      lanesG.append('text').attr('x', x1 + 22).attr('y', y + LANE / 2).attr('text-anchor', 'start').text(motifWords(label));
      for (const m of motifs) {
        if (m.label !== label) continue;
        const a = Math.max(x0, xOf(m.from - base) - half);
        const b = Math.min(x1, xOf(m.to - base) + half);
        if (b <= a) continue;
        lanesG.append('rect').attr('class', 'span').attr('x', a).attr('y', y).attr('width', Math.max(1, b - a)).attr('height', LANE)
          .attr('rx', 2).attr('fill', MOTIF_COLOURS[label])
          // Weak readings lighter: the span's opacity follows its score.
          .attr('fill-opacity', scoreOpacity(m.score))
          .attr('data-label', label)
          .attr('data-score', m.score)
          .on('pointerenter', () => opts.onHover?.(m))
          .on('pointerleave', () => opts.onHover?.(null))
          .on('click', () => opts.onClick?.(m))
          .append('title').text(`${label}: frames ${m.from}–${m.to}${m.period_s ? `, period ${m.period_s.toFixed(2)} s` : ''}, score ${m.score.toFixed(2)}`);
      }
    });
    drawMarks();
  }

  function drawMarks(): void {
    marks.selectAll('*').remove();
    const [x0, x1] = plotRange();
    const half = pixelsPerFrame() / 2;
    for (const s of highlights ?? []) {
      const a = Math.max(x0, xOf(s.from) - half);
      const b = Math.min(x1, xOf(s.to - 1) + half);
      if (b < x0 || a > x1 || b < a) continue;
      marks.append('rect').attr('class', 'mg-band-hl').attr('x', a).attr('y', 0).attr('width', Math.max(2, b - a)).attr('height', height);
    }
    if (cursor === null || !motifs.length) { cursorLine.attr('visibility', 'hidden'); return; }
    const x = xOf(cursor);
    cursorLine.attr('x1', x).attr('x2', x).attr('y1', 0).attr('y2', height).attr('visibility', x >= x0 && x <= x1 ? 'visible' : 'hidden');
  }

  draw();
  return {
    setMotifs(m, b = 1) { motifs = m; base = b; draw(); },
    setAxis(a) { axis = { ...a }; draw(); },
    setView(f, t) { from = f; to = Math.max(f + 1, t); draw(); },
    setWidth(w, l = 0) { width = w; left = l; draw(); },
    setHighlights(h) { highlights = h; drawMarks(); },
    setCursor(f) { cursor = f; drawMarks(); },
    svg: svgSel.node()!,
    destroy() { svgSel.remove(); },
  };
}

// ───────────────────────────── frames on the triangle ─────────────────────────────

export interface SpanOverlay {
  /** The triangle's viewport (from its 'view' event) and clip length. */
  setViewport(vp: Viewport, n: number): void;
  /**
   * Spans of page frames [from, to) to light up: each its own sub-triangle and a mark on the
   * time axis; `pairs` also marks where the spans meet each other in the plot — cells for the
   * visits of a state, ridges (parallel, or across the axis for a reversed traversal) for the
   * traversals of a path.
   */
  setSpans(spans: readonly { from: number; to: number; backward?: boolean }[] | null, pairs?: 'cells' | 'ridges' | null): void;
  readonly svg: SVGSVGElement;
  destroy(): void;
}

/** Pairs drawn at most (n spans have n(n−1)/2). */
const MAX_PAIRS = 400;

/**
 * A layer over the triangle's plot (`.tri-plot`) for several highlighted spans at once: the
 * frames of a hovered motion-graph state or path. Reads back as data-spans="from-to …".
 */
export function mountSpanOverlay(plot: HTMLElement): SpanOverlay {
  const svgSel = select(plot).append('svg')
    .attr('class', 'tri-overlay mg-spans')
    .attr('aria-hidden', 'true')
    .attr('data-testid', 'triangle-highlights')
    .attr('data-spans', '');
  const clipId = `mg-spans-clip-${Math.random().toString(36).slice(2, 8)}`;
  const clipRect = svgSel.append('defs').append('clipPath').attr('id', clipId).append('rect');
  const inner = svgSel.append('g').attr('clip-path', `url(#${clipId})`);
  const axisMarks = svgSel.append('g');
  let vp: Viewport | null = null;
  let n = 0;
  let spans: readonly { from: number; to: number; backward?: boolean }[] = [];
  let pairs: 'cells' | 'ridges' | null = null;
  const M = PLOT_MARGIN;

  function pt(x: number, h: number): string {
    const p = toScreen(vp!, x, h);
    return `${(p.px + M.left).toFixed(1)},${(p.py + M.top).toFixed(1)}`;
  }

  function draw(): void {
    inner.selectAll('*').remove();
    axisMarks.selectAll('*').remove();
    svgSel.attr('data-spans', spans.map((s) => `${s.from}-${s.to}`).join(' '));
    if (!vp || n === 0) return;
    svgSel.attr('width', M.left + vp.width + M.right).attr('height', M.top + vp.height + M.bottom);
    clipRect.attr('x', M.left).attr('y', M.top).attr('width', vp.width).attr('height', vp.height);
    const clamp = (s: { from: number; to: number }) => ({ a: Math.max(0, s.from), b: Math.min(n, s.to) - 1 });
    for (const s of spans) {
      const { a, b } = clamp(s);
      if (b < a) continue;
      inner.append('path').attr('class', 'mg-span-tri').attr('d', `M${pt(a - 0.5, 0)}L${pt(b + 0.5, 0)}L${pt((a + b) / 2, (b - a + 1) / 2)}Z`);
      // A mark under the axis: visible however small the sub-triangle is on screen.
      const x0 = Math.max(0, toScreen(vp, a - 0.5, 0).px);
      const x1 = Math.min(vp.width, toScreen(vp, b + 0.5, 0).px);
      if (x1 < 0 || x0 > vp.width) continue;
      axisMarks.append('rect').attr('class', 'mg-span-axis')
        .attr('x', M.left + x0 - (x1 - x0 < 3 ? 1.5 : 0)).attr('y', M.top + vp.height + 1)
        .attr('width', Math.max(3, x1 - x0)).attr('height', 4);
    }
    if (!pairs || spans.length < 2) return;
    let drawn = 0;
    for (let p = 0; p < spans.length && drawn < MAX_PAIRS; p++) {
      for (let q = p + 1; q < spans.length && drawn < MAX_PAIRS; q++, drawn++) {
        const P = clamp(spans[p]!);
        const Q = clamp(spans[q]!);
        if (pairs === 'cells') {
          const i = (P.a + P.b) / 2;
          const j = (Q.a + Q.b) / 2;
          const c = toScreen(vp, (i + j) / 2, Math.abs(j - i) / 2);
          inner.append('circle').attr('class', 'mg-span-pair').attr('cx', c.px + M.left).attr('cy', c.py + M.top).attr('r', 4);
        } else {
          // Same direction: the ridge runs parallel to the axis, (a_p, a_q) → (b_p, b_q);
          // one of them reversed: it crosses it, (a_p, b_q) → (b_p, a_q).
          const rev = !!spans[p]!.backward !== !!spans[q]!.backward;
          const [i0, j0, i1, j1] = rev ? [P.a, Q.b, P.b, Q.a] : [P.a, Q.a, P.b, Q.b];
          inner.append('path').attr('class', 'mg-span-ridge')
            .attr('d', `M${pt((i0 + j0) / 2, Math.abs(j0 - i0) / 2)}L${pt((i1 + j1) / 2, Math.abs(j1 - i1) / 2)}`);
        }
      }
    }
  }

  return {
    setViewport(v, count) { vp = { ...v }; n = count; draw(); },
    setSpans(s, p = null) { spans = s ?? []; pairs = p; draw(); },
    svg: svgSel.node()!,
    destroy() { svgSel.remove(); },
  };
}
