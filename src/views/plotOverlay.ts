/**
 * The plot's SVG overlays: where a plot point lands in them. The overlays span the plot and
 * its margins (the axes), so the speed track, the motif band and the span overlay line up with
 * the triangle's time axis through the same margins.
 */
import { spanCorners, toScreen, visibleSegment, type PlotPoint, type Viewport } from '../similarity/triangleGeometry';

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

/**
 * SVG path data of a polyline through plot points, cut to what is on screen: its length (and a
 * dashed line's dash count) stays bounded by the plot's size at any zoom and clip length.
 */
export function visiblePolyline(vp: Viewport, points: readonly PlotPoint[]): string {
  let d = '';
  for (let k = 1; k < points.length; k++) {
    const seg = visibleSegment(vp, points[k - 1]!, points[k]!);
    if (seg) d += `M${overlayPoint(vp, seg[0].x, seg[0].h)}L${overlayPoint(vp, seg[1].x, seg[1].h)}`;
  }
  return d;
}
