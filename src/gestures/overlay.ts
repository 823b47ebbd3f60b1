/**
 * What the overlays draw over a frame (docs/gestures.md §10): the face boxes (the one used
 * apart), each blob's ellipse (semi-axes 2√λ±, angle θ), α⃗ from the arms' centre to each
 * blob and η⃗ from the face to the arms' centre. Shapes are polylines in pixel coordinates
 * (rows down), for a canvas on the page or a raster in the CLI.
 */
import type { GestureFrame } from './pipeline';
import { blobEllipse } from './particles';
import type { Rgb } from './paint';

export type OverlayKind = 'face' | 'other-face' | 'ellipse' | 'alpha' | 'eta';

export interface OverlayShape {
  kind: OverlayKind;
  /** Polyline vertices in pixels (rows down). */
  points: [number, number][];
  closed: boolean;
  /** An arrow head at the last point. */
  arrow: boolean;
}

export const OVERLAY_COLOURS: Record<OverlayKind, Rgb> = {
  face: [40, 220, 90],
  'other-face': [160, 160, 160],
  ellipse: [255, 210, 40],
  alpha: [240, 70, 200],
  eta: [60, 200, 255],
};

const ELLIPSE_POINTS = 48;

function rect(b: { x: number; y: number; width: number; height: number }): [number, number][] {
  return [[b.x, b.y], [b.x + b.width, b.y], [b.x + b.width, b.y + b.height], [b.x, b.y + b.height]];
}

export function gestureOverlay(frame: GestureFrame): OverlayShape[] {
  const H = frame.height;
  const px = (x: number, y: number): [number, number] => [x, H - y];
  const out: OverlayShape[] = [];
  for (const f of frame.faces) {
    out.push({ kind: f === frame.face ? 'face' : 'other-face', points: rect(f), closed: true, arrow: false });
  }
  for (const b of frame.blobs) {
    const e = blobEllipse(b.moments);
    const c = Math.cos(e.theta);
    const s = Math.sin(e.theta);
    const pts: [number, number][] = [];
    for (let k = 0; k < ELLIPSE_POINTS; k++) {
      const t = (2 * Math.PI * k) / ELLIPSE_POINTS;
      const u = e.major * Math.cos(t);
      const v = e.minor * Math.sin(t);
      pts.push(px(e.cx + u * c - v * s, e.cy + u * s + v * c));
    }
    out.push({ kind: 'ellipse', points: pts, closed: true, arrow: false });
  }
  if (frame.blobs.length === 2 && frame.features && frame.faceCentre) {
    const [b1, b2] = frame.blobs as [typeof frame.blobs[0], typeof frame.blobs[0]];
    const mx = (b1.moments.cx + b2.moments.cx) / 2;
    const my = (b1.moments.cy + b2.moments.cy) / 2;
    out.push({ kind: 'alpha', points: [px(mx, my), px(b1.moments.cx, b1.moments.cy)], closed: false, arrow: true });
    out.push({ kind: 'alpha', points: [px(mx, my), px(b2.moments.cx, b2.moments.cy)], closed: false, arrow: true });
    out.push({ kind: 'eta', points: [px(frame.faceCentre[0], frame.faceCentre[1]), px(mx, my)], closed: false, arrow: true });
  }
  return out;
}
