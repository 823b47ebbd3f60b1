/**
 * A recording session of body masks and its Z/Z* plot (docs/camera.md §4), pure (no DOM):
 * the camera pipeline feeds it one mask per frame; it keeps every mask (in the kernel's
 * memory), the per-frame measurements and thumbnails, and the rolling window of Z/Z* the live
 * plot draws.
 *
 * Incremental by construction: appending frame f computes one row, Z_fj and Z*_fj for the
 * j in the window before it, with one kernel call. Scrubbing back or changing the window
 * length recomputes the window's square once.
 */
import type { TileRequest } from '../similarity/tile';
import type { MasksKernel } from './masksKernel';
import { unpackGrid } from './overlap';
import { windowPairOf } from './raster';

export interface FrameInfo {
  /** Seconds since the session started. */
  time: number;
  /** Mask pixels at full resolution. */
  area: number;
  /** Centroid in source pixels. */
  cx: number;
  cy: number;
  threshold: number;
}

export const MAX_WINDOW = 900;

export class MaskSession {
  readonly kernel: MasksKernel;
  readonly maxFrames: number;
  private info: FrameInfo[] = [];
  private thumbs: (Uint8ClampedArray | null)[] = [];
  private thumbSide = 0;
  /** Kept thumbnails are capped by memory: older ones are dropped first. */
  private readonly maxThumbs: number;
  private win: number;
  /** The square window ring: row (j mod W) holds Z_ij for the W frames i ≤ j before it. */
  private ringZ: Float32Array;
  private ringZs: Float32Array;
  /** Last frame of the window the ring holds (−1: empty). */
  private ringEnd = -1;
  private rowZ: Float32Array;
  private rowZs: Float32Array;

  constructor(kernel: MasksKernel, opts: { grid?: number; window?: number; maxFrames?: number; maxThumbs?: number } = {}) {
    this.kernel = kernel;
    kernel.configure(opts.grid ?? 96);
    this.maxFrames = opts.maxFrames ?? 18_000;
    this.maxThumbs = opts.maxThumbs ?? 3_600;
    this.win = clampWindow(opts.window ?? 150);
    this.ringZ = new Float32Array(this.win * this.win);
    this.ringZs = new Float32Array(this.win * this.win);
    this.rowZ = new Float32Array(MAX_WINDOW);
    this.rowZs = new Float32Array(MAX_WINDOW);
  }

  get length(): number { return this.info.length; }
  get gridSize(): number { return this.kernel.gridSize; }
  get window(): number { return this.win; }
  get end(): number { return this.ringEnd; }
  get full(): boolean { return this.info.length >= this.maxFrames; }

  /** Forgets all frames (a new source, or a new background). */
  reset(): void {
    this.kernel.truncate(0);
    this.info = [];
    this.thumbs = [];
    this.ringEnd = -1;
    this.ringZ.fill(0);
    this.ringZs.fill(0);
  }

  frame(f: number): FrameInfo {
    const v = this.info[f];
    if (!v) throw new RangeError(`session: no frame ${f} (have ${this.info.length})`);
    return v;
  }

  /** The centred mask ρ_f as G × G bytes. */
  grid(f: number): Uint8Array {
    return unpackGrid(this.kernel.packed(f), this.kernel.gridSize);
  }

  thumbnail(f: number): { data: Uint8ClampedArray; size: number } | null {
    const t = this.thumbs[f];
    return t ? { data: t, size: this.thumbSide } : null;
  }

  /**
   * Appends one frame's centred grid and returns its index; computes its row against the
   * rolling window (unless the ring is showing an earlier, scrubbed-to frame).
   */
  append(grid: Uint8Array, info: FrameInfo, thumb?: { data: Uint8ClampedArray; size: number }): number {
    if (this.full) throw new RangeError(`session: the recording is full (${this.maxFrames} frames); save it and start a new one`);
    const f = this.info.length;
    this.kernel.setFrameGrid(f, grid);
    this.info.push(info);
    if (thumb) {
      this.thumbSide = thumb.size;
      this.thumbs.push(thumb.data);
      const drop = f - this.maxThumbs;
      if (drop >= 0) this.thumbs[drop] = null;
    } else {
      this.thumbs.push(null);
    }
    if (this.ringEnd === f - 1) this.pushRow(f);
    return f;
  }

  private pushRow(f: number): void {
    const W = this.win;
    const j0 = Math.max(0, f - W + 1);
    const n = f + 1 - j0;
    this.kernel.row(f, j0, f + 1, this.rowZ, this.rowZs);
    const r = (f % W) * W;
    for (let k = 0; k < n; k++) {
      const c = (j0 + k) % W;
      this.ringZ[r + c] = this.rowZ[k]!;
      this.ringZs[r + c] = this.rowZs[k]!;
    }
    this.ringEnd = f;
  }

  /** The window shows frames up to `end` (scrubbing); recomputes the square when it moved. */
  showUpTo(end: number): void {
    const e = Math.max(-1, Math.min(this.info.length - 1, Math.floor(end)));
    if (e === this.ringEnd) return;
    if (e === this.ringEnd + 1 && e >= 0) { this.pushRow(e); return; }
    this.fillRing(e);
  }

  setWindow(frames: number): void {
    const W = clampWindow(frames);
    if (W === this.win) return;
    this.win = W;
    this.ringZ = new Float32Array(W * W);
    this.ringZs = new Float32Array(W * W);
    this.fillRing(this.ringEnd);
  }

  private fillRing(end: number): void {
    this.ringEnd = end;
    if (end < 0) return;
    const W = this.win;
    const i0 = Math.max(0, end - W + 1);
    const n = end + 1 - i0;
    const z = new Float32Array(n * n);
    const zs = new Float32Array(n * n);
    this.kernel.tile({ i0, i1: end + 1, j0: i0, j1: end + 1 }, z, zs);
    for (let a = 0; a < n; a++) {
      const r = ((i0 + a) % W) * W;
      for (let b = 0; b <= a; b++) {
        const c = (i0 + b) % W;
        this.ringZ[r + c] = z[a * n + b]!;
        this.ringZs[r + c] = zs[a * n + b]!;
      }
    }
  }

  /** Z and Z* of frames i ≤ j inside the shown window; null outside it. */
  windowPair(i: number, j: number): { z: number; zStar: number } | null {
    return windowPairOf(this.windowView(), i, j);
  }

  /** The ring and its geometry, for the raster. */
  windowView(): { ringZ: Float32Array; ringZs: Float32Array; window: number; end: number } {
    return { ringZ: this.ringZ, ringZs: this.ringZs, window: this.win, end: this.ringEnd };
  }

  /** Any tile of the whole recording (the full plot, exports), from the kernel. */
  tile(req: TileRequest, outZ: Float32Array, outZs: Float32Array): void {
    this.kernel.tile(req, outZ, outZs);
  }

  /** Frames per second of the recording so far (from the frame times). */
  fps(): number {
    const n = this.info.length;
    if (n < 2) return 30;
    const dt = this.info[n - 1]!.time - this.info[0]!.time;
    return dt > 0 ? (n - 1) / dt : 30;
  }
}

function clampWindow(n: number): number {
  return Math.max(10, Math.min(MAX_WINDOW, Math.round(n)));
}
