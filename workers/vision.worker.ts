/// <reference lib="webworker" />
/**
 * Vision worker: body masks from camera or video frames (MATH.md §6). Hosts opencv.js, which
 * is 10.9 MB: this worker is only started when the user turns the camera on or opens a video,
 * and it imports opencv.js dynamically, so it answers (and takes background frames) while the
 * library loads. The opencv steps (difference, luminance, threshold,
 * grow/shrink, components) run here; centring, downsampling and thumbnails are the pure
 * modules of src/camera. With engine 'ts' (or if opencv fails to start) the plain-TypeScript
 * pipeline, which gives the same masks, is used instead.
 */
import { CvMasker, opencvReady, type Cv } from '../src/camera/cvMask';
import { bodyThumbnail, centredGrid, gridSpecFor, maskMoments } from '../src/camera/grid';
import { backgroundNoise, bodyMask, DEFAULT_MASK_PARAMS, medianBackground } from '../src/camera/image';
import type { MaskReply, VisionEngine, VisionReply, VisionRequest, VisionSettings } from '../src/camera/messages';

const scope = self as unknown as DedicatedWorkerGlobalScope;

let engine: VisionEngine = 'ts';
let cv: Cv | null = null;
let ready: Promise<void> | null = null;
let masker: CvMasker | null = null;
let background: Uint8ClampedArray | null = null;
let bgWidth = 0;
let bgHeight = 0;
let settings: VisionSettings = { params: { ...DEFAULT_MASK_PARAMS }, grid: 96, overlayWidth: 320, thumb: 48 };

function post(msg: VisionReply, transfer: Transferable[] = []): void {
  scope.postMessage(msg, transfer);
}

function start(want: VisionEngine): Promise<void> {
  const t0 = performance.now();
  if (want === 'ts') {
    engine = 'ts';
    post({ type: 'ready', engine, loadMs: performance.now() - t0 });
    return Promise.resolve();
  }
  // Never `await` the module itself: its then() returns itself and never settles (STACK.md).
  return import('../src/camera/opencvModule').then((m) => opencvReady(m.opencvModule() as Cv)).then(
    (wrapped) => {
      cv = wrapped.cv;
      engine = 'opencv';
      post({ type: 'ready', engine, loadMs: performance.now() - t0 });
    },
    (err: unknown) => {
      engine = 'ts';
      post({ type: 'ready', engine, loadMs: performance.now() - t0, fallbackReason: String(err) });
    },
  );
}

function maskerFor(width: number, height: number): CvMasker | null {
  if (engine !== 'opencv' || !cv) return null;
  if (!masker || masker.width !== width || masker.height !== height) {
    masker?.delete();
    masker = new CvMasker(cv, width, height);
    if (background && bgWidth === width && bgHeight === height) masker.setBackground(background);
  }
  return masker;
}

let pending: Uint8ClampedArray[] = [];
let backgroundChain: Promise<void> = Promise.resolve();

async function addBackground(m: Extract<VisionRequest, { type: 'background' }>): Promise<void> {
  const { width, height } = m;
  if (m.first) pending = [];
  for (const f of m.frames) {
    if (f instanceof ArrayBuffer) pending.push(new Uint8ClampedArray(f));
    else {
      try { pending.push(await framePixels(f, width, height)); } finally { f.close(); }
    }
  }
  if (!m.last) return;
  const pixels = pending;
  pending = [];
  if (!pixels.length) throw new Error('vision worker: no frames for the background');
  background = medianBackground(pixels, width, height);
  bgWidth = width;
  bgHeight = height;
  const { noise, floor } = backgroundNoise(pixels, background, width, height);
  maskerFor(width, height)?.setBackground(background);
  post({ type: 'background', width, height, frames: pixels.length, noise, floor });
}

const TINT = [0, 220, 255, 130];

function overlayOf(mask: Uint8Array, w: number, h: number, ow: number): { buf: Uint8ClampedArray; ow: number; oh: number } {
  const f = Math.max(1, Math.ceil(w / ow));
  const W2 = Math.floor(w / f), H2 = Math.floor(h / f);
  const out = new Uint8ClampedArray(W2 * H2 * 4);
  for (let y = 0; y < H2; y++) {
    const r = y * f * w;
    for (let x = 0; x < W2; x++) {
      if (mask[r + x * f]) {
        const q = (y * W2 + x) * 4;
        out[q] = TINT[0]!; out[q + 1] = TINT[1]!; out[q + 2] = TINT[2]!; out[q + 3] = TINT[3]!;
      }
    }
  }
  return { buf: out, ow: W2, oh: H2 };
}

let convertCanvas: OffscreenCanvas | null = null;
let convertCtx: OffscreenCanvasRenderingContext2D | null = null;

let copyToRgba = true;

/**
 * RGBA pixels of a VideoFrame at w × h: VideoFrame.copyTo converts straight into our buffer
 * when the sizes agree and the browser supports RGBA output; otherwise a 2D canvas scales and
 * converts.
 */
async function framePixels(frame: VideoFrame, w: number, h: number): Promise<Uint8ClampedArray> {
  if (copyToRgba && frame.displayWidth === w && frame.displayHeight === h && frame.visibleRect?.width === w && frame.visibleRect?.height === h) {
    try {
      const out = new Uint8ClampedArray(w * h * 4);
      await frame.copyTo(out, { format: 'RGBA', colorSpace: 'srgb' } as VideoFrameCopyToOptions);
      return out;
    } catch {
      copyToRgba = false;
    }
  }
  if (!convertCanvas || convertCanvas.width !== w || convertCanvas.height !== h) {
    convertCanvas = new OffscreenCanvas(w, h);
    convertCtx = convertCanvas.getContext('2d', { willReadFrequently: true });
  }
  if (!convertCtx) throw new Error('vision worker: no 2D canvas for frame conversion');
  convertCtx.drawImage(frame, 0, 0, w, h);
  return convertCtx.getImageData(0, 0, w, h).data;
}

async function processFrame(m: Extract<VisionRequest, { type: 'frame' }>): Promise<void> {
  const t0 = performance.now();
  const { width: w, height: h } = m;
  let rgba: Uint8ClampedArray;
  try {
    if (!background || bgWidth !== w || bgHeight !== h) {
      post({ type: 'error', seq: m.seq, message: `no background for ${w}×${h} frames yet: capture the background first` });
      return;
    }
    if (m.frame) rgba = await framePixels(m.frame, w, h);
    else if (m.data) rgba = new Uint8ClampedArray(m.data);
    else throw new Error('vision worker: a frame message without pixels');
  } finally {
    m.frame?.close();
  }
  const tc = performance.now();
  const cvm = maskerFor(w, h);
  let mask: Uint8Array;
  let threshold: number;
  if (cvm) {
    const r = cvm.process(rgba, settings.params);
    mask = r.mask;
    threshold = r.threshold;
  } else {
    const r = bodyMask(rgba, background, w, h, settings.params);
    mask = r.mask;
    threshold = r.threshold;
  }
  const t1 = performance.now();
  const moments = maskMoments(mask, w, h);
  const spec = gridSpecFor(w, h, settings.grid);
  const g = centredGrid(mask, w, h, spec, undefined, moments);
  const thumb = bodyThumbnail(rgba, mask, w, g, settings.thumb);
  const ov = overlayOf(mask, w, h, settings.overlayWidth);
  const t2 = performance.now();
  const reply: MaskReply = {
    type: 'mask', seq: m.seq, time: m.time, width: w, height: h, threshold,
    area: moments.area,
    cx: moments.area ? moments.sumX / moments.area + 0.5 : NaN,
    cy: moments.area ? moments.sumY / moments.area + 0.5 : NaN,
    grid: g.grid.buffer as ArrayBuffer, gridSize: spec.size, count: g.count,
    overlay: ov.buf.buffer as ArrayBuffer, overlayWidth: ov.ow, overlayHeight: ov.oh,
    thumb: thumb.buffer as ArrayBuffer, thumbSize: settings.thumb,
    ms: { convert: tc - t0, mask: t1 - tc, grid: t2 - t1, total: performance.now() - t0 },
  };
  post(reply, [reply.grid, reply.overlay, reply.thumb]);
}

scope.onmessage = (ev: MessageEvent<VisionRequest>) => {
  const m = ev.data;
  try {
    switch (m.type) {
      case 'init':
        ready = start(m.engine);
        break;
      case 'settings':
        settings = m.settings;
        break;
      case 'background':
        // Converted at once (the camera stalls while its frames are held), one after another.
        backgroundChain = backgroundChain.then(() => addBackground(m)).catch((e: unknown) => post({ type: 'error', message: String(e) }));
        break;
      case 'frame':
        void Promise.all([ready, backgroundChain]).then(() => {
          return processFrame(m).catch((e: unknown) => post({ type: 'error', seq: m.seq, message: String(e) }));
        });
        break;
      default:
        post({ type: 'error', message: `vision worker: unknown message ${(m as { type: string }).type}` });
    }
  } catch (e) {
    post({ type: 'error', message: String(e) });
  }
};
