/** Draws gesture overlay shapes (docs/gestures.md §10) into an RGBA raster for the CLI's PNG. */
import { OVERLAY_COLOURS, type OverlayShape } from '../gestures/overlay';

export function drawOverlay(rgba: Uint8Array, width: number, height: number, shapes: readonly OverlayShape[]): void {
  const r = Math.max(1, Math.round(Math.min(width, height) / 320));
  const dot = (x: number, y: number, c: readonly [number, number, number]) => {
    const x0 = Math.max(0, Math.floor(x - r));
    const x1 = Math.min(width - 1, Math.ceil(x + r));
    const y0 = Math.max(0, Math.floor(y - r));
    const y1 = Math.min(height - 1, Math.ceil(y + r));
    for (let py = y0; py <= y1; py++) {
      for (let qx = x0; qx <= x1; qx++) {
        if ((qx + 0.5 - x) ** 2 + (py + 0.5 - y) ** 2 > r * r + 0.25) continue;
        const p = (py * width + qx) * 4;
        rgba[p] = c[0];
        rgba[p + 1] = c[1];
        rgba[p + 2] = c[2];
        rgba[p + 3] = 255;
      }
    }
  };
  const line = (a: [number, number], b: [number, number], c: readonly [number, number, number]) => {
    const n = Math.max(1, Math.ceil(Math.hypot(b[0] - a[0], b[1] - a[1]) * 2));
    for (let k = 0; k <= n; k++) dot(a[0] + ((b[0] - a[0]) * k) / n, a[1] + ((b[1] - a[1]) * k) / n, c);
  };
  for (const s of shapes) {
    const c = OVERLAY_COLOURS[s.kind];
    const pts = s.points;
    for (let i = 0; i + 1 < pts.length; i++) line(pts[i]!, pts[i + 1]!, c);
    if (s.closed && pts.length > 2) line(pts[pts.length - 1]!, pts[0]!, c);
    if (s.arrow && pts.length >= 2) {
      const [ex, ey] = pts[pts.length - 1]!;
      const [sx, sy] = pts[pts.length - 2]!;
      const len = Math.hypot(ex - sx, ey - sy);
      if (len > 0) {
        const head = Math.min(len * 0.3, 6 * r + 4);
        const a = Math.atan2(ey - sy, ex - sx);
        for (const d of [Math.PI * 0.85, -Math.PI * 0.85]) line([ex, ey], [ex + head * Math.cos(a + d), ey + head * Math.sin(a + d)], c);
      }
    }
  }
}
