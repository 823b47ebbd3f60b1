/**
 * P, the Markov controller's transition matrix (docs/synthesis.md §4.1), as a small heat map:
 * row i is the path just played, column j the path that may follow it, darker to brighter as
 * P_ij grows (0 where j cannot follow i); the current path's row is outlined. The canvas carries
 * `data-n` and `data-row`.
 */
import { interpolateInferno, scaleSequential } from 'd3';

/** The picture's side, canvas pixels (each path at least one pixel). */
const SIDE = 160;

export interface TransitionMap {
  readonly element: HTMLCanvasElement;
  /** Draws P (n × n, row-major) with row `row` marked (−1: none), or clears it. */
  draw(t: { n: number; P: Float64Array; row: number } | null): void;
}

export function mountTransitionMap(host: HTMLElement): TransitionMap {
  const canvas = document.createElement('canvas');
  canvas.className = 'transition-map';
  canvas.dataset.testid = 'synth-p';
  canvas.setAttribute('role', 'img');
  canvas.setAttribute('aria-label', 'Transition probabilities P: rows the path played, columns the path that follows');
  canvas.hidden = true;
  host.appendChild(canvas);
  const ctx = canvas.getContext('2d')!;
  const colour = scaleSequential(interpolateInferno).domain([0, 1]);

  return {
    element: canvas,
    draw(t) {
      if (!t || t.n === 0) { canvas.hidden = true; delete canvas.dataset.n; delete canvas.dataset.row; return; }
      const { n, P, row } = t;
      const cell = Math.max(1, Math.floor(SIDE / n));
      canvas.width = canvas.height = cell * n;
      // Brightness by P relative to the largest entry, so a row of many small choices still shows.
      let max = 0;
      for (let k = 0; k < P.length; k++) max = Math.max(max, P[k]!);
      for (let i = 0; i < n; i++) {
        for (let j = 0; j < n; j++) {
          const p = P[i * n + j]!;
          ctx.fillStyle = p > 0 ? colour(0.15 + 0.85 * (p / (max || 1))) : '#0d0f14';
          ctx.fillRect(j * cell, i * cell, cell, cell);
        }
      }
      if (row >= 0 && row < n) {
        ctx.strokeStyle = '#7aa2f7';
        ctx.lineWidth = Math.max(1, Math.min(2, cell / 2));
        ctx.strokeRect(0.5, row * cell - 0.5, n * cell - 1, cell + 1);
      }
      canvas.dataset.n = String(n);
      canvas.dataset.row = String(row);
      canvas.title = row >= 0 ? `P: ${n} paths; the row of the path played last is outlined` : `P: ${n} paths`;
      canvas.hidden = false;
    },
  };
}
