/**
 * What the camera pipeline measures about itself (docs/camera.md §5): frames per second over
 * the last 2 s, smoothed milliseconds per frame in the worker and on the page, and frames
 * dropped. Printed and shown, never asserted. Pure: times are passed in.
 */

/** The window frames per second are counted over, ms. */
const FPS_WINDOW_MS = 2000;

/** An exponential moving average that starts at its first value. */
function ema(prev: number, v: number): number {
  return prev ? prev * 0.9 + v * 0.1 : v;
}

export interface PipelineReadings {
  /** Masks answered per second over the last 2 s. */
  fps: number;
  /** Smoothed ms per frame: in the worker, on the page after the answer, on the page to grab the frame. */
  msWorker: number;
  msMain: number;
  msGrab: number;
  /** The last frame's worker stages, ms. */
  ms: { convert: number; mask: number; grid: number };
}

export class PipelineStats implements PipelineReadings {
  fps = 0;
  msWorker = 0;
  msMain = 0;
  msGrab = 0;
  ms = { convert: 0, mask: 0, grid: 0 };
  private readonly answered: number[] = [];

  /** A live frame took `ms` on the page to grab. */
  grabbed(ms: number): void {
    this.msGrab = ema(this.msGrab, ms);
  }

  /** A mask was answered: its worker times, the page's time on it, and when (ms) it was done. */
  masked(worker: { convert: number; mask: number; grid: number; total: number }, pageMs: number, now: number): void {
    this.msWorker = ema(this.msWorker, worker.total);
    this.msMain = ema(this.msMain, pageMs);
    this.ms = { convert: worker.convert, mask: worker.mask, grid: worker.grid };
    const a = this.answered;
    a.push(now);
    while (a.length && now - a[0]! > FPS_WINDOW_MS) a.shift();
    this.fps = a.length > 1 ? (a.length - 1) / ((a[a.length - 1]! - a[0]!) / 1000) : 0;
  }
}
