/**
 * Frames taken from a playing <video> (the webcam's stream), at the size they are processed at
 * (src/camera/pump.ts). Page only. A VideoFrame is preferred: the worker converts it to pixels
 * itself, so the page's thread only wraps it; where the browser cannot wrap the element, a 2D
 * canvas copies its pixels.
 */
import type { BackgroundFrame } from './background';
import type { FrameToMask } from './messages';
import { processSize } from './pump';

export class VideoGrabber {
  private canUseVideoFrame = typeof VideoFrame === 'function';
  private canvas: HTMLCanvasElement | null = null;
  private ctx: CanvasRenderingContext2D | null = null;

  constructor(readonly video: HTMLVideoElement) {}

  /** The element shows a picture (its size is known). */
  get ready(): boolean {
    return this.video.videoWidth > 0;
  }

  size(): { w: number; h: number } {
    return processSize(this.video.videoWidth, this.video.videoHeight);
  }

  /** The picture shown now as a frame to mask, or null before there is one. */
  frame(time: number): FrameToMask | null {
    if (!this.ready) return null;
    const { w, h } = this.size();
    const frame = this.videoFrame();
    if (frame) return { time, width: w, height: h, frame };
    const g = this.rgba()!;
    return { time, width: g.w, height: g.h, data: g.data };
  }

  /**
   * The picture shown now as RGBA bytes, converted here and now: the worker may be busy
   * loading opencv.js, and a camera stalls while its VideoFrames are held. VideoFrame.copyTo is
   * the conversion the worker uses for the frames it masks, so I and I0 agree.
   */
  async backgroundFrame(): Promise<BackgroundFrame | null> {
    if (!this.ready) return null;
    const { w, h } = this.size();
    const f = this.videoFrame();
    if (f) {
      try {
        if (f.displayWidth === w && f.displayHeight === h) {
          const out = new Uint8Array(w * h * 4);
          await f.copyTo(out, { format: 'RGBA', colorSpace: 'srgb' } as VideoFrameCopyToOptions);
          return { data: out.buffer, width: w, height: h };
        }
      } catch {
        /* no RGBA output here: the canvas below converts */
      } finally {
        f.close();
      }
    }
    const g = this.rgba();
    return g ? { data: g.data, width: g.w, height: g.h } : null;
  }

  /** Resolves at the element's next frame (or in about a frame's time where it cannot say), or when `signal` aborts. */
  nextFrame(signal: AbortSignal): Promise<void> {
    return new Promise((resolve) => {
      const done = () => { signal.removeEventListener('abort', done); resolve(); };
      signal.addEventListener('abort', done, { once: true });
      if ('requestVideoFrameCallback' in this.video) this.video.requestVideoFrameCallback(done);
      else setTimeout(done, 33);
    });
  }

  private videoFrame(): VideoFrame | null {
    if (!this.canUseVideoFrame) return null;
    try {
      return new VideoFrame(this.video);
    } catch {
      this.canUseVideoFrame = false;
      return null;
    }
  }

  private rgba(): { data: ArrayBuffer; w: number; h: number } | null {
    if (!this.ready) return null;
    const { w, h } = this.size();
    if (!this.canvas) {
      this.canvas = document.createElement('canvas');
      this.ctx = this.canvas.getContext('2d', { willReadFrequently: true })!;
    }
    if (this.canvas.width !== w || this.canvas.height !== h) { this.canvas.width = w; this.canvas.height = h; }
    this.ctx!.drawImage(this.video, 0, 0, w, h);
    return { data: this.ctx!.getImageData(0, 0, w, h).data.buffer as ArrayBuffer, w, h };
  }
}

/**
 * One pending callback at the next frame a <video> shows (requestVideoFrameCallback, with its
 * metadata), or at the next animation frame where the browser has no such call.
 */
export class FrameCallbacks {
  private id = 0;
  private viaVideo = true;

  constructor(private readonly video: HTMLVideoElement) {}

  /** Asks for `fn` at the next frame, unless a callback is already pending. */
  request(fn: (now: number, meta?: VideoFrameCallbackMetadata) => void): void {
    if (this.id) return;
    this.viaVideo = 'requestVideoFrameCallback' in this.video;
    if (this.viaVideo) this.id = this.video.requestVideoFrameCallback((now, meta) => { this.id = 0; fn(now, meta); });
    else this.id = requestAnimationFrame((now) => { this.id = 0; fn(now); });
  }

  cancel(): void {
    if (!this.id) return;
    if (!this.viaVideo) cancelAnimationFrame(this.id);
    else if ('cancelVideoFrameCallback' in this.video) this.video.cancelVideoFrameCallback(this.id);
    this.id = 0;
  }
}
