/**
 * How the motion-graph views look: the styles of the graph panel, the motif band and the span
 * overlay (one style element for the page), and how strongly a reading is drawn.
 */

const STYLE_ID = 'motion-graph-style';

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
.mg-band rect.span:focus { outline: none; }
.mg-band rect.span:focus-visible { stroke: #ffe08a; stroke-width: 2; }
.mg-band .mg-band-hl { fill: rgba(122, 162, 247, 0.28); stroke: #7aa2f7; stroke-width: 1; }
.mg-band .mg-band-cursor { stroke: #ffe08a; stroke-width: 1.5; }
.mg-spans .mg-span-tri { fill: rgba(122, 162, 247, 0.16); stroke: #7aa2f7; stroke-width: 1.3; }
.mg-spans .mg-span-axis { fill: #7aa2f7; }
.mg-spans .mg-span-pair { fill: none; stroke: #ffffff; stroke-width: 1.5; }
.mg-spans .mg-span-ridge { fill: none; stroke: #ffffff; stroke-width: 2; stroke-opacity: 0.9; stroke-linecap: round; }
`;

/** Adds the styles to the page once. */
export function ensureGraphStyle(): void {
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
