/**
 * Frames on the triangle: the visits of a motion-graph state or the traversals of a path as
 * sub-triangles of the plot, and where they meet each other.
 */
import { select } from 'd3';
import { cellCentre, toScreen, type Viewport } from '../similarity/triangleGeometry';
import { overlayPoint, PLOT_MARGIN, spanPath } from './plotOverlay';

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

  function draw(): void {
    inner.selectAll('*').remove();
    axisMarks.selectAll('*').remove();
    svgSel.attr('data-spans', spans.map((s) => `${s.from}-${s.to}`).join(' '));
    if (!vp || n === 0) return;
    const v = vp;
    svgSel.attr('width', M.left + vp.width + M.right).attr('height', M.top + vp.height + M.bottom);
    clipRect.attr('x', M.left).attr('y', M.top).attr('width', vp.width).attr('height', vp.height);
    const clamp = (s: { from: number; to: number }) => ({ a: Math.max(0, s.from), b: Math.min(n, s.to) - 1 });
    for (const s of spans) {
      const { a, b } = clamp(s);
      if (b < a) continue;
      inner.append('path').attr('class', 'mg-span-tri').attr('d', spanPath(vp, a, b));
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
          const c = cellCentre(vp, i, j);
          inner.append('circle').attr('class', 'mg-span-pair').attr('cx', c.px + M.left).attr('cy', c.py + M.top).attr('r', 4);
        } else {
          // Same direction: the ridge runs parallel to the axis, (a_p, a_q) → (b_p, b_q);
          // one of them reversed: it crosses it, (a_p, b_q) → (b_p, a_q).
          const rev = !!spans[p]!.backward !== !!spans[q]!.backward;
          const [i0, j0, i1, j1] = rev ? [P.a, Q.b, P.b, Q.a] : [P.a, Q.a, P.b, Q.b];
          const pt = (i: number, j: number) => overlayPoint(v, (i + j) / 2, Math.abs(j - i) / 2);
          inner.append('path').attr('class', 'mg-span-ridge').attr('d', `M${pt(i0, j0)}L${pt(i1, j1)}`);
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
