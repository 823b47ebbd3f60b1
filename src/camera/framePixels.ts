/**
 * RGBA pixels of a VideoFrame at the size it is processed at (docs/camera.md §5), for the
 * workers that receive camera or file frames: VideoFrame.copyTo converts straight into a buffer
 * when the sizes agree and the browser supports RGBA output; otherwise a 2D OffscreenCanvas
 * scales and converts. Only a worker (or page) can hand it VideoFrames.
 */
export class FramePixels {
  private canvas: OffscreenCanvas | null = null;
  private ctx: OffscreenCanvasRenderingContext2D | null = null;
  private copyToRgba = true;

  async read(frame: VideoFrame, w: number, h: number): Promise<Uint8ClampedArray> {
    if (this.copyToRgba && frame.displayWidth === w && frame.displayHeight === h && frame.visibleRect?.width === w && frame.visibleRect?.height === h) {
      try {
        const out = new Uint8ClampedArray(w * h * 4);
        await frame.copyTo(out, { format: 'RGBA', colorSpace: 'srgb' } as VideoFrameCopyToOptions);
        return out;
      } catch {
        this.copyToRgba = false;
      }
    }
    if (!this.canvas || this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas = new OffscreenCanvas(w, h);
      this.ctx = this.canvas.getContext('2d', { willReadFrequently: true });
    }
    if (!this.ctx) throw new Error('vision worker: no 2D canvas for frame conversion');
    this.ctx.drawImage(frame, 0, 0, w, h);
    return this.ctx.getImageData(0, 0, w, h).data;
  }
}
