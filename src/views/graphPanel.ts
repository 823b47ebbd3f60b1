/**
 * The motion graph panel (docs/motion-graphs.md §6; thesis Figs. 10, 64–71): states laid out in
 * the composite basis — symmetric states on the vertical symmetry axis, A on one side and
 * A* opposite — paths as arrows, double-headed when reversible, loops for paths that return
 * to their state, racemised mirrors dotted. Labels in the thesis's notation (overbar, *,
 * subscripts). Hover a state or path to highlight its frames, click to play them; thresholds
 * and the racemisation toggle live in the panel; the drawing exports as SVG.
 *
 * The panel draws and reports; it computes nothing. The page's graph job runs the analysis
 * (in the graph worker) and calls `setAnalysis`; hover/play/threshold changes come back
 * through callbacks and as DOM events on the host ('graph-hover', 'graph-play',
 * 'graph-thresholds', detail as in the callbacks).
 */
import { select, type Selection } from 'd3';
import { DRAWING_HEIGHT, DRAWING_WIDTH, layoutGraph } from '../graph/drawing';
import { DEFAULT_THRESHOLDS, racemise, type GraphThresholds } from '../graph/index';
import type { GraphEdge, GraphNode, MotionAnalysis, MotionGraph } from '../graph/types';
import { downloadBlob } from './download';
import { ensureGraphStyle, scoreOpacity } from './graphStyles';
import { plainName, setNotation } from './notation';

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
  /** Thresholds edited in the panel; the page re-runs the analysis and calls setAnalysis. */
  onThresholds?: (t: GraphThresholds) => void;
  /** Initial thresholds shown in the controls (default DEFAULT_THRESHOLDS). */
  thresholds?: GraphThresholds;
  /** Show the panel's own SVG button (default true; off when the page has its own exports). */
  svgButton?: boolean;
  /**
   * The drawing alone (no title, racemise box or thresholds) under this test id instead of the
   * page's graph view's ids: a second, smaller view of a graph elsewhere on the page.
   */
  drawingOnly?: string;
}

export interface GraphView {
  /** Draws a new analysis (null clears the view). */
  setAnalysis(a: MotionAnalysis | null): void;
  setRacemic(on: boolean): void;
  /** The time cursor (1-based file frame): the state or path it is in is marked. */
  setCursor(frame: number | null): void;
  /** A state or path marked by its id (the racemised graph's, when shown racemised) instead of by the cursor ('' marks none); null: the cursor's again. */
  setLit(id: string | null): void;
  setThresholds(t: GraphThresholds): void;
  /** A standalone SVG document of the drawing (styles inlined). */
  toSVG(): string;
  /** The graph as drawn: the analysis's, or racemised when the toggle is on. */
  shownGraph(): MotionGraph | null;
  readonly svg: SVGSVGElement;
  destroy(): void;
}

const W = DRAWING_WIDTH;
const H = DRAWING_HEIGHT;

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

function framesOfNode(n: GraphNode): GraphFrames {
  return { kind: 'node', id: n.id, name: n.name, frames: n.frames, spans: n.dwell.map(([from, to]) => ({ from, to })), inferred: !!n.inferred };
}

function framesOfEdge(e: GraphEdge): GraphFrames {
  return { kind: 'edge', id: e.id, name: e.name, frames: [], spans: e.spans.map((s) => ({ ...s })), inferred: !!e.inferred };
}

/** Mounts the motion-graph panel into `host` (e.g. `<section id="graph-panel">`). */
export function mountGraphView(host: HTMLElement, opts: GraphViewOptions = {}): GraphView {
  ensureGraphStyle();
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
  if (opts.drawingOnly) {
    for (const el of root.querySelectorAll<HTMLElement>('.mg-head, .mg-controls')) el.hidden = true;
    for (const el of root.querySelectorAll('[data-testid]')) el.removeAttribute('data-testid');
  }
  const svgSel = select(root).append('svg')
    .attr('class', 'mg-svg')
    .attr('viewBox', `0 0 ${W} ${H}`)
    // A group, not an image: its states and paths are buttons (an image's content is presentational).
    .attr('role', 'group')
    .attr('aria-label', 'Motion graph in the composite basis')
    .attr('data-testid', opts.drawingOnly ?? 'graph-svg-drawing');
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
  const bg = svgSel.append('rect').attr('class', 'mg-bg').attr('width', W).attr('height', H).attr('rx', 6);
  const axis = svgSel.append('g');
  const axisLine = axis.append('line').attr('class', 'mg-axis').attr('x1', W / 2).attr('x2', W / 2).attr('y1', 10).attr('y2', H - 10);
  const axisWords = axis.append('g');
  /** The drawing's box (it grows with the graph: docs/motion-graphs.md §6.10). */
  let box: [number, number, number, number] = [0, 0, W, H];
  function setBox(b: [number, number, number, number], axisX: number, words: { text: string; x: number; y: number; anchor: string }[]): void {
    box = b;
    svgSel.attr('viewBox', b.join(' '));
    bg.attr('x', b[0]).attr('y', b[1]).attr('width', b[2]).attr('height', b[3]);
    axisLine.attr('x1', axisX).attr('x2', axisX).attr('y1', b[1] + 10).attr('y2', b[1] + b[3] - 10);
    axisWords.selectAll('*').remove();
    for (const w of words) {
      axisWords.append('text').attr('class', 'mg-axis-label').attr('x', w.x).attr('y', w.y)
        .attr('text-anchor', w.anchor).attr('dominant-baseline', 'central').text(w.text);
    }
  }
  const edgeLayer = svgSel.append('g').attr('class', 'mg-edges');
  const nodeLayer = svgSel.append('g').attr('class', 'mg-nodes');
  const empty = svgSel.append('text').attr('class', 'mg-empty').attr('x', W / 2).attr('y', H / 2).text('No clip analysed yet');

  const classEl = root.querySelector<HTMLElement>('.mg-class')!;
  const racemicBox = root.querySelector<HTMLInputElement>('.mg-head input[type="checkbox"]')!;
  const form = root.querySelector<HTMLFormElement>('form')!;
  let analysis: MotionAnalysis | null = null;
  let racemic = false;
  let thresholds: GraphThresholds = { ...(opts.thresholds ?? DEFAULT_THRESHOLDS) };
  let cursorFrame: number | null = null;
  let litId: string | null = null;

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
  const svgButton = root.querySelector<HTMLButtonElement>('.mg-head button')!;
  if (opts.svgButton === false) svgButton.remove();
  svgButton.addEventListener('click', () => downloadBlob(new Blob([toSVG()], { type: 'image/svg+xml' }), 'motion-graph.svg'));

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
    if (!g || g.nodes.length === 0) {
      setBox([0, 0, W, H], W / 2, [
        { text: 'symmetry axis (S)', x: W / 2 + 6, y: 18, anchor: 'start' },
        { text: 'A', x: 12, y: H - 12, anchor: 'start' },
        { text: 'A*', x: W - 12, y: H - 12, anchor: 'end' },
      ]);
      return;
    }
    const drawing = layoutGraph(g);
    setBox(drawing.viewBox, drawing.axisX, drawing.axisLabels);
    for (const { edge: e, d, lx, ly } of drawing.edges) {
      const marker = e.inferred ? 'mg-arrow-dim' : 'mg-arrow';
      const grp = edgeLayer.append('g')
        .attr('class', `mg-edge${e.inferred ? ' inferred' : ''}${e.symmetric ? ' symmetric' : ''}`)
        .attr('data-id', e.id)
        .attr('data-testid', opts.drawingOnly ? null : `graph-edge-${e.id}`)
        .attr('tabindex', opts.drawingOnly ? -1 : 0)
        .attr('role', 'button')
        .attr('aria-label', `path ${plainName(e.name)}${e.reversible ? ', reversible' : ''}, ${e.spans.length} traversal${e.spans.length === 1 ? '' : 's'}`)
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
    for (const { node: p, x, y, r } of drawing.nodes) {
      const grp = nodeLayer.append('g')
        .attr('class', `mg-node${p.symmetric ? ' symmetric' : ''}${p.inferred ? ' inferred' : ''}`)
        .attr('data-id', p.id)
        .attr('data-testid', opts.drawingOnly ? null : `graph-node-${p.id}`)
        .attr('transform', `translate(${x.toFixed(1)},${y.toFixed(1)})`)
        .attr('tabindex', opts.drawingOnly ? -1 : 0)
        .attr('role', 'button')
        .attr('aria-label', `state ${plainName(p.name)}${p.symmetric ? ', symmetric' : ''}, ${p.frames.length} visit${p.frames.length === 1 ? '' : 's'}`)
        .attr('data-score', p.score)
        .attr('opacity', scoreOpacity(p.score));
      grp.append('circle').attr('r', r);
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
    if (litId !== null) { svgSel.selectAll(`[data-id="${CSS.escape(litId)}"]`).classed('mg-cursor', true); return; }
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
    clone.setAttribute('width', String(Math.round(box[2])));
    clone.setAttribute('height', String(Math.round(box[3])));
    clone.querySelectorAll('.mg-hot, .mg-cursor').forEach((el) => el.classList.remove('mg-hot', 'mg-cursor'));
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + new XMLSerializer().serializeToString(clone);
  }

  showThresholds();
  draw();
  return {
    setAnalysis(a) { analysis = a; draw(); },
    setRacemic(on) { racemic = on; racemicBox.checked = on; draw(); },
    setCursor(frame) { cursorFrame = frame; markCursor(); },
    setLit(id) { litId = id; markCursor(); },
    setThresholds(t) { thresholds = { ...t }; showThresholds(); },
    toSVG,
    shownGraph: shown,
    svg,
    destroy() { root.remove(); },
  };
}
