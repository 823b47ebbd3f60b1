/**
 * What the camera view draws on its canvases: the mask overlay on the picture, a centred mask,
 * a body-image thumbnail, and the live Z/Z* triangle of the rolling window (its pixels from
 * src/camera/raster.ts). Views only: every value comes from the recording or the worker.
 */
import type { MaskReply } from '../camera/messages';
import { rasterWindow, type WindowView } from '../camera/raster';
import type { ColourLut } from '../similarity/colour';
import type { MaskSession } from '../camera/session';

/** The worker's mask tint, scaled to the canvas, and a cross at the centroid. */
export function drawMaskOverlay(canvas: HTMLCanvasElement, m: MaskReply): void {
  if (canvas.width !== m.overlayWidth || canvas.height !== m.overlayHeight) {
    canvas.width = m.overlayWidth;
    canvas.height = m.overlayHeight;
  }
  const ctx = canvas.getContext('2d')!;
  ctx.putImageData(new ImageData(new Uint8ClampedArray(m.overlay), m.overlayWidth, m.overlayHeight), 0, 0);
  if (m.area > 0) {
    const s = m.overlayWidth / m.width;
    const x = m.cx * s, y = m.cy * s;
    ctx.strokeStyle = '#ff0';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x - 8, y); ctx.lineTo(x + 8, y);
    ctx.moveTo(x, y - 8); ctx.lineTo(x, y + 8);
    ctx.stroke();
  }
}

/** Frame f's centred mask ρ_f, white on dark grey, one pixel per cell. */
export function drawMaskGrid(canvas: HTMLCanvasElement, session: MaskSession, f: number): void {
  const g = session.grid(f);
  const G = session.gridSize;
  canvas.width = G; canvas.height = G;
  const img = new ImageData(G, G);
  const px = new Uint32Array(img.data.buffer);
  for (let k = 0; k < G * G; k++) px[k] = g[k] ? 0xffffffff : 0xff202020;
  canvas.getContext('2d')!.putImageData(img, 0, 0);
}

/** Frame f's body image (its mask where the thumbnail was not kept). */
export function drawBodyImage(canvas: HTMLCanvasElement, session: MaskSession, f: number): void {
  const t = session.thumbnail(f);
  if (!t) { drawMaskGrid(canvas, session, f); return; }
  canvas.width = t.size; canvas.height = t.size;
  canvas.getContext('2d')!.putImageData(new ImageData(new Uint8ClampedArray(t.data), t.size, t.size), 0, 0);
}

/** The live plot's canvas: 2W × W pixels for a window of W frames. */
export class LiveTriangle {
  private raster = new Uint32Array(0);
  private image: ImageData | null = null;
  private readonly ctx: CanvasRenderingContext2D;

  constructor(readonly canvas: HTMLCanvasElement) {
    this.ctx = canvas.getContext('2d')!;
  }

  /** Sizes the canvas for a window of W frames. */
  resize(W: number): void {
    this.canvas.width = 2 * W;
    this.canvas.height = W;
    this.raster = new Uint32Array(2 * W * W);
    this.image = new ImageData(new Uint8ClampedArray(this.raster.buffer), 2 * W, W);
  }

  /** Draws a recording's window (body images or gesture states) through the display table `lut`; returns what it shows. */
  draw(session: { windowView(): WindowView; fps(): number }, lut: ColourLut): { first: number; end: number; window: number } {
    const view = session.windowView();
    if (!this.image || this.raster.length !== 2 * view.window * view.window) this.resize(view.window);
    rasterWindow(view, lut, this.raster);
    this.ctx.putImageData(this.image!, 0, 0);
    const c = this.canvas.dataset;
    c.end = String(view.end);
    c.window = String(view.window);
    c.fps = session.fps().toFixed(2);
    return { first: Math.max(0, view.end - view.window + 1), end: view.end, window: view.window };
  }
}
