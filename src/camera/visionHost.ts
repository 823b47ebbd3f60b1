/**
 * What the vision worker does (docs/camera.md §1, §2, §5): body masks from camera or video
 * frames, their centred grids, overlays and thumbnails. workers/vision.worker.ts only binds
 * this to the worker's messages; tests run it in Node with the plain-TypeScript engine.
 *
 * opencv.js (10.9 MB) is imported dynamically when engine 'opencv' is asked for, so the host
 * answers (and takes background frames) while the library loads. The opencv steps
 * (difference, luminance, threshold, grow/shrink, components) run in src/camera/cvMask.ts;
 * centring, downsampling and thumbnails are the pure modules of src/camera. With engine 'ts'
 * (or if opencv.js fails to start) the plain-TypeScript pipeline, which gives the same masks,
 * is used instead. VideoFrames are converted with VideoFrame.copyTo or an OffscreenCanvas, so
 * only a worker (or page) can hand it those; RGBA buffers work anywhere.
 */
import { CvMasker, opencvReady } from './cvMask';
import { FramePixels } from './framePixels';
import { bodyThumbnail, centredGrid, gridSpecFor, maskMoments } from './grid';
import { backgroundNoise, bodyMask, DEFAULT_MASK_PARAMS, medianBackground } from './image';
import type { OpenCv } from './opencvTypes';
import type { MaskReply, VisionEngine, VisionReply, VisionRequest, VisionSettings } from './messages';

type Post = (reply: VisionReply, transfer?: Transferable[]) => void;
type BackgroundPart = Extract<VisionRequest, { type: 'background' }>;
type FrameRequest = Extract<VisionRequest, { type: 'frame' }>;

/** RGBA of the mask tint in the overlay picture. */
const TINT = [0, 220, 255, 130] as const;

const DEFAULT_VISION_SETTINGS: Readonly<VisionSettings> = Object.freeze({ params: { ...DEFAULT_MASK_PARAMS }, grid: 96, overlayWidth: 320, thumb: 48 });

export class VisionHost {
  private engine: VisionEngine = 'ts';
  private cv: OpenCv | null = null;
  private ready: Promise<void> | null = null;
  private masker: CvMasker | null = null;
  private background: Uint8ClampedArray | null = null;
  private bgWidth = 0;
  private bgHeight = 0;
  private settings: VisionSettings = { ...DEFAULT_VISION_SETTINGS };
  /** Background frames since the last `first`, as RGBA. */
  private pending: Uint8ClampedArray[] = [];
  /** Background parts are converted at once (the camera stalls while its frames are held), one after another. */
  private backgroundChain: Promise<void> = Promise.resolve();
  private readonly pixels = new FramePixels();

  constructor(private readonly post: Post) {}

  receive(m: VisionRequest): void {
    try {
      switch (m.type) {
        case 'init':
          this.ready = this.start(m.id, m.engine);
          break;
        case 'settings':
          this.settings = m.settings;
          break;
        case 'background':
          this.backgroundChain = this.backgroundChain.then(() => this.addBackground(m))
            .catch((e: unknown) => this.post({ type: 'error', id: m.id, message: String(e) }));
          break;
        case 'frame':
          void Promise.all([this.ready, this.backgroundChain]).then(() => {
            return this.processFrame(m).catch((e: unknown) => this.post({ type: 'error', id: m.id, message: String(e) }));
          });
          break;
        default:
          this.post({ type: 'error', message: `vision worker: unknown message ${(m as { type: string }).type}` });
      }
    } catch (e) {
      this.post({ type: 'error', id: (m as { id?: number }).id, message: String(e) });
    }
  }

  private start(id: number, want: VisionEngine): Promise<void> {
    const t0 = performance.now();
    if (want === 'ts') {
      this.engine = 'ts';
      this.post({ type: 'ready', id, engine: 'ts', loadMs: performance.now() - t0 });
      return Promise.resolve();
    }
    // Never `await` the module itself: its then() returns itself and never settles (docs/camera.md §8).
    return import('./opencvModule').then((m) => opencvReady(m.opencvModule())).then(
      (wrapped) => {
        this.cv = wrapped.cv;
        this.engine = 'opencv';
        this.post({ type: 'ready', id, engine: 'opencv', loadMs: performance.now() - t0 });
      },
      (err: unknown) => {
        this.engine = 'ts';
        this.post({ type: 'ready', id, engine: 'ts', loadMs: performance.now() - t0, fallbackReason: String(err) });
      },
    );
  }

  private maskerFor(width: number, height: number): CvMasker | null {
    if (this.engine !== 'opencv' || !this.cv) return null;
    if (!this.masker || this.masker.width !== width || this.masker.height !== height) {
      this.masker?.delete();
      this.masker = new CvMasker(this.cv, width, height);
      if (this.background && this.bgWidth === width && this.bgHeight === height) this.masker.setBackground(this.background);
    }
    return this.masker;
  }

  private async addBackground(m: BackgroundPart): Promise<void> {
    const { width, height } = m;
    if (m.first) this.pending = [];
    for (const f of m.frames) {
      if (f instanceof ArrayBuffer) this.pending.push(new Uint8ClampedArray(f));
      else {
        try { this.pending.push(await this.pixels.read(f, width, height)); } finally { f.close(); }
      }
    }
    if (!m.last) return;
    const pixels = this.pending;
    this.pending = [];
    if (!pixels.length) throw new Error('vision worker: no frames for the background');
    const background = medianBackground(pixels, width, height);
    this.background = background;
    this.bgWidth = width;
    this.bgHeight = height;
    const { noise, floor } = backgroundNoise(pixels, background, width, height);
    this.maskerFor(width, height)?.setBackground(background);
    this.post({ type: 'background', id: m.id ?? 0, width, height, frames: pixels.length, noise, floor });
  }

  private async processFrame(m: FrameRequest): Promise<void> {
    const t0 = performance.now();
    const { width: w, height: h } = m;
    let rgba: Uint8ClampedArray;
    const background = this.background;
    try {
      if (!background || this.bgWidth !== w || this.bgHeight !== h) {
        this.post({ type: 'error', id: m.id, message: `no background for ${w}×${h} frames yet: capture the background first` });
        return;
      }
      if (m.frame) rgba = await this.pixels.read(m.frame, w, h);
      else if (m.data) rgba = new Uint8ClampedArray(m.data);
      else throw new Error('vision worker: a frame message without pixels');
    } finally {
      m.frame?.close();
    }
    const tc = performance.now();
    const cvm = this.maskerFor(w, h);
    const { mask, threshold } = cvm ? cvm.process(rgba, this.settings.params) : bodyMask(rgba, background, w, h, this.settings.params);
    const t1 = performance.now();
    const s = this.settings;
    const moments = maskMoments(mask, w, h);
    const spec = gridSpecFor(w, h, s.grid);
    const g = centredGrid(mask, w, h, spec, undefined, moments);
    const thumb = bodyThumbnail(rgba, mask, w, g, s.thumb);
    const ov = maskOverlay(mask, w, h, s.overlayWidth);
    const t2 = performance.now();
    const reply: MaskReply = {
      type: 'mask', id: m.id, time: m.time, width: w, height: h, threshold,
      area: moments.area,
      cx: moments.area ? moments.sumX / moments.area + 0.5 : NaN,
      cy: moments.area ? moments.sumY / moments.area + 0.5 : NaN,
      grid: g.grid.buffer as ArrayBuffer, gridSize: spec.size, count: g.count,
      overlay: ov.rgba.buffer as ArrayBuffer, overlayWidth: ov.width, overlayHeight: ov.height,
      thumb: thumb.buffer as ArrayBuffer, thumbSize: s.thumb,
      ms: { convert: tc - t0, mask: t1 - tc, grid: t2 - t1, total: performance.now() - t0 },
    };
    this.post(reply, [reply.grid, reply.overlay, reply.thumb]);
  }
}

/** The mask as a tinted RGBA picture at most `maxWidth` wide (every f-th pixel, f whole). */
export function maskOverlay(mask: Uint8Array, w: number, h: number, maxWidth: number): { rgba: Uint8ClampedArray; width: number; height: number } {
  const f = Math.max(1, Math.ceil(w / maxWidth));
  const W2 = Math.floor(w / f), H2 = Math.floor(h / f);
  const out = new Uint8ClampedArray(W2 * H2 * 4);
  for (let y = 0; y < H2; y++) {
    const r = y * f * w;
    for (let x = 0; x < W2; x++) {
      if (mask[r + x * f]) {
        const q = (y * W2 + x) * 4;
        out[q] = TINT[0]; out[q + 1] = TINT[1]; out[q + 2] = TINT[2]; out[q + 3] = TINT[3];
      }
    }
  }
  return { rgba: out, width: W2, height: H2 };
}
