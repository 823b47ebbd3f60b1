/**
 * What the gesture view draws over the picture (docs/gestures.md §15): the worker's overlay
 * shapes (src/gestures/overlay.ts) — face boxes, each blob's ellipse, α⃗ and η⃗ — on a canvas
 * the size of the processed frame, so the shapes' pixels are the canvas's. Views only.
 */
import { OVERLAY_COLOURS, type OverlayShape } from '../gestures/overlay';

const rgb = (c: readonly number[]) => `rgb(${c[0]}, ${c[1]}, ${c[2]})`;

export function drawGestureOverlay(canvas: HTMLCanvasElement, width: number, height: number, shapes: readonly OverlayShape[]): void {
  if (canvas.width !== width || canvas.height !== height) { canvas.width = width; canvas.height = height; }
  const ctx = canvas.getContext('2d')!;
  ctx.clearRect(0, 0, width, height);
  const line = Math.max(2, Math.round(width / 240));
  ctx.lineWidth = line;
  ctx.lineJoin = 'round';
  for (const s of shapes) {
    if (s.points.length < 2) continue;
    const colour = rgb(OVERLAY_COLOURS[s.kind]);
    ctx.strokeStyle = colour;
    ctx.fillStyle = colour;
    ctx.beginPath();
    s.points.forEach(([x, y], k) => (k ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    if (s.closed) ctx.closePath();
    ctx.stroke();
    if (s.arrow) {
      const [x1, y1] = s.points[s.points.length - 1]!;
      const [x0, y0] = s.points[s.points.length - 2]!;
      const a = Math.atan2(y1 - y0, x1 - x0);
      const head = 5 * line;
      ctx.beginPath();
      ctx.moveTo(x1, y1);
      ctx.lineTo(x1 - head * Math.cos(a - 0.45), y1 - head * Math.sin(a - 0.45));
      ctx.lineTo(x1 - head * Math.cos(a + 0.45), y1 - head * Math.sin(a + 0.45));
      ctx.closePath();
      ctx.fill();
    }
  }
}
