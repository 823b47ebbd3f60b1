/**
 * The plot's SVG overlays: where a plot point lands in them. The overlays span the plot and
 * its margins (the axes), so the speed track, the motif band and the span overlay line up with
 * the triangle's time axis through the same margins.
 */
import { spanCorners, toScreen, type Viewport } from '../similarity/triangleGeometry';

/** Space around the plot for the axes; the views aligned with its time axis use the same left and right. */
export const PLOT_MARGIN = { left: 46, right: 12, top: 24, bottom: 36 };

/** Plot point (x, h) as "px,py" in overlay coordinates, for SVG paths. */
export function overlayPoint(vp: Viewport, x: number, h: number): string {
  const p = toScreen(vp, x, h);
  return `${(p.px + PLOT_MARGIN.left).toFixed(1)},${(p.py + PLOT_MARGIN.top).toFixed(1)}`;
}

/** The closed SVG outline of the sub-triangle of frames a..b (the whole plot for 0..n − 1). */
export function spanPath(vp: Viewport, a: number, b: number): string {
  const [p, q, r] = spanCorners(a, b);
  return `M${overlayPoint(vp, p.x, p.h)}L${overlayPoint(vp, q.x, q.h)}L${overlayPoint(vp, r.x, r.h)}Z`;
}
