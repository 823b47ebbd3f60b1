/**
 * The motif band: the motifs of a clip (docs/motion-graphs.md §5) as coloured spans in lanes
 * under the triangle's time axis, one lane per label present.
 *
 * Keyboard: the band is one tab stop (the motif last focused); ← → move to the previous or
 * next motif in its lane, ↑ ↓ to the nearest one in the lane above or below, Home/End to the
 * lane's ends; focus lights a motif as hovering does, Enter or space goes there as a click does.
 */
import { select } from 'd3';
import type { Motif, MotifLabel } from '../graph/types';
import { ensureGraphStyle, scoreOpacity } from './graphStyles';
import { motifWords } from './notation';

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
  ensureGraphStyle();
  const svgSel = select(host).append('svg').attr('class', 'mg-band').attr('data-testid', 'motif-band')
    .attr('role', 'group').attr('aria-label', 'Motifs: arrow keys move between them, Enter goes to one');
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
  /** The spans drawn, lane by lane in time order; `active` is the one that takes the focus. */
  let drawn: { m: Motif; lane: number; el: SVGRectElement }[] = [];
  let active: Motif | null = null;

  function focusSpan(k: number): void {
    const d = drawn[k];
    if (!d) return;
    for (const o of drawn) o.el.setAttribute('tabindex', o === d ? '0' : '-1');
    active = d.m;
    d.el.focus();
  }

  function onKey(ev: KeyboardEvent, k: number): void {
    const d = drawn[k]!;
    const inLane = drawn.map((o, i) => [o, i] as const).filter(([o]) => o.lane === d.lane);
    const at = inLane.findIndex(([, i]) => i === k);
    const nearestIn = (lane: number) => {
      let best = -1;
      let dist = Infinity;
      drawn.forEach((o, i) => {
        if (o.lane !== lane) return;
        const e = Math.abs(o.m.from - d.m.from);
        if (e < dist) { dist = e; best = i; }
      });
      return best;
    };
    let to = -1;
    if (ev.key === 'Enter' || ev.key === ' ') { opts.onClick?.(d.m); }
    else if (ev.key === 'ArrowRight') to = inLane[Math.min(inLane.length - 1, at + 1)]![1];
    else if (ev.key === 'ArrowLeft') to = inLane[Math.max(0, at - 1)]![1];
    else if (ev.key === 'Home') to = inLane[0]![1];
    else if (ev.key === 'End') to = inLane[inLane.length - 1]![1];
    else if (ev.key === 'ArrowDown') to = nearestIn(d.lane + 1);
    else if (ev.key === 'ArrowUp') to = nearestIn(d.lane - 1);
    else return;
    // The page's own keys (frame steps, play) stay out of it.
    ev.preventDefault();
    ev.stopPropagation();
    if (to >= 0) focusSpan(to);
  }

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
    const hadFocus = svgSel.node()!.contains(document.activeElement);
    lanesG.selectAll('*').remove();
    drawn = [];
    const lanes = LANE_ORDER.filter((l) => motifs.some((m) => m.label === l));
    height = Math.max(LANE, lanes.length * (LANE + LANE_GAP));
    const full = Math.max(host.clientWidth, axis ? axis.left + axis.width : width);
    svgSel.attr('width', full).attr('height', height).attr('viewBox', `0 0 ${full} ${height}`);
    const [x0, x1] = plotRange();
    const half = pixelsPerFrame() / 2;
    lanes.forEach((label, lane) => {
      const y = lane * (LANE + LANE_GAP);
      // Lane names sit right of the plot, where the triangle keeps its legend.
      lanesG.append('text').attr('x', x1 + 22).attr('y', y + LANE / 2).attr('text-anchor', 'start').text(motifWords(label));
      for (const m of motifs) {
        if (m.label !== label) continue;
        const a = Math.max(x0, xOf(m.from - base) - half);
        const b = Math.min(x1, xOf(m.to - base) + half);
        if (b <= a) continue;
        const words = `${motifWords(label)}, frames ${m.from} to ${m.to}${m.period_s ? `, period ${m.period_s.toFixed(2)} s` : ''}, score ${m.score.toFixed(2)}`;
        const k = drawn.length;
        const rect = lanesG.append('rect').attr('class', 'span').attr('x', a).attr('y', y).attr('width', Math.max(1, b - a)).attr('height', LANE)
          .attr('rx', 2).attr('fill', MOTIF_COLOURS[label])
          // Weak readings lighter: the span's opacity follows its score.
          .attr('fill-opacity', scoreOpacity(m.score))
          .attr('data-label', label)
          .attr('data-score', m.score)
          .on('pointerenter', () => opts.onHover?.(m))
          .on('pointerleave', () => opts.onHover?.(null))
          .on('click', () => opts.onClick?.(m))
          .attr('role', 'button')
          .attr('tabindex', -1)
          .attr('aria-label', words)
          .on('focus', () => { active = m; opts.onHover?.(m); })
          .on('blur', () => opts.onHover?.(null))
          .on('keydown', (ev: KeyboardEvent) => onKey(ev, k));
        rect.append('title').text(`${label}: frames ${m.from}–${m.to}${m.period_s ? `, period ${m.period_s.toFixed(2)} s` : ''}, score ${m.score.toFixed(2)}`);
        drawn.push({ m, lane, el: rect.node()! });
      }
    });
    // One tab stop: the motif last focused, else the first; kept through a redraw (zoom, pan).
    const keep = Math.max(0, drawn.findIndex((d) => d.m === active));
    if (drawn[keep]) drawn[keep]!.el.setAttribute('tabindex', '0');
    if (hadFocus && drawn[keep]) drawn[keep]!.el.focus();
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
