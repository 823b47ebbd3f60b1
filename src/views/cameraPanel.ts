/**
 * The camera panel (chapter 4): webcam or video file → body masks (vision worker, opencv.js)
 * → one new row of Z/Z* per frame (WebAssembly kernel) → the live triangle of the rolling
 * window, drawn here, and the whole recording in the page's triangle view.
 *
 *   mountCameraPanel(document.querySelector('#camera-panel')!, { mountTriangle });
 *
 * Nothing leaves the machine: frames, masks and exports stay in the page.
 *
 * The panel root carries what it measures as data attributes (read by tests, handy in
 * devtools): data-state, data-engine, data-background, data-frames, data-area, data-cx,
 * data-cy, data-threshold, data-zstar-ii, data-fps, data-ms-worker, data-ms-main, and for
 * the scrubbed frame data-scrub-frame/-time/-area/-cx/-cy/-z-star-ii.
 */
import masksWasmUrl from '../../workers/wasm/build/masks.wasm?url';
import { DEFAULT_MASK_PARAMS, type MaskParams } from '../camera/image';
import { loadMasksKernel } from '../camera/masksKernel';
import type { MaskReply, VisionEngine, VisionReply, VisionRequest, VisionSettings } from '../camera/messages';
import { bodyImageGraph } from '../camera/graph';
import { rasterWindow, windowCellAt } from '../camera/raster';
import { contrastLut } from '../similarity/colour';
import { toDot } from '../graph';
import { MaskSession } from '../camera/session';
import { openVideoFrames, type VideoFrames } from '../camera/videoFile';
import { spreadIndices } from '../camera/videoTrack';
import { encodeNpy } from '../similarity/npy';
import { downloadBlob } from './download';
import { mountTriangle as defaultMountTriangle, type TriangleView } from './triangle';

export interface CameraPanelDeps {
  /** The page's triangle view (defaults to src/views/triangle.ts's). */
  mountTriangle?: typeof defaultMountTriangle;
  /** 'ts' runs the plain-TypeScript mask pipeline instead of opencv.js (same masks). */
  engine?: VisionEngine;
}

export interface CameraPanel {
  readonly element: HTMLElement;
  /** The recording (masks, measurements, Z/Z*), for other panels. */
  readonly session: MaskSession | null;
  /** Analyses a video file (for a page-wide drop handler that receives one). */
  openVideo(file: File): Promise<void>;
  stop(): void;
  destroy(): void;
}

/** Longest side a frame is processed at: keeps 30 fps whatever the camera or file gives. */
const MAX_PROCESS_WIDTH = 640;
/** Frames handed to the worker but not answered yet. */
const MAX_IN_FLIGHT = 2;
/** Frames whose median is the background. */
const BACKGROUND_FRAMES = 15;
const GRID = 96;
const THUMB = 48;

type State = 'idle' | 'starting' | 'live' | 'video' | 'denied' | 'no-camera' | 'error';

let styled = false;
function injectStyle(): void {
  if (styled) return;
  styled = true;
  const s = document.createElement('style');
  s.id = 'camera-panel-style';
  s.textContent = `
.cam { display: flex; flex-direction: column; gap: .5rem; }
.cam-row { display: flex; flex-wrap: wrap; gap: .5rem 1rem; align-items: center; }
.cam-drop { border: 1px dashed #888; border-radius: 6px; padding: .25rem .6rem; color: #888; font-size: .9em; }
.cam.dragover .cam-drop { border-color: #0bf; color: #0bf; }
.cam-message { margin: 0; min-height: 1.2em; }
.cam-message.is-error { color: #e55; }
.cam-views { display: flex; flex-wrap: wrap; gap: .75rem; align-items: flex-start; }
.cam-stage { position: relative; width: 320px; max-width: 100%; aspect-ratio: 4 / 3; background: #111; border-radius: 4px; overflow: hidden; }
.cam-stage video, .cam-stage canvas { position: absolute; inset: 0; width: 100%; height: 100%; object-fit: contain; }
.cam-countdown { position: absolute; inset: 0; display: flex; align-items: center; justify-content: center; font-size: 4rem; color: #fff; text-shadow: 0 0 8px #000; pointer-events: none; }
.cam-live { flex: 1 1 320px; min-width: 240px; }
.cam-live canvas { width: 100%; image-rendering: pixelated; display: block; background: transparent; }
.cam-live .cam-axis { display: flex; justify-content: space-between; font-size: .8em; color: #888; }
.cam-hover { display: flex; gap: .5rem; align-items: center; font-size: .9em; min-height: 72px; }
.cam-hover canvas, .cam-scrub canvas { width: 72px; height: 72px; image-rendering: pixelated; background: #222; border-radius: 3px; }
.cam-controls label { display: inline-flex; gap: .3rem; align-items: center; }
.cam-controls input[type=range] { width: 110px; }
.cam-scrub { display: flex; gap: .5rem; align-items: center; }
.cam-scrub input { flex: 1; }
.cam-stats { font-size: .85em; color: #888; font-variant-numeric: tabular-nums; }
`;
  document.head.appendChild(s);
}

function describeMediaError(e: unknown): { state: State; text: string } {
  const name = (e as { name?: string })?.name ?? '';
  if (name === 'NotAllowedError' || name === 'SecurityError' || name === 'PermissionDeniedError') {
    return { state: 'denied', text: 'Camera permission was denied. Allow the camera for this page in the browser\'s site settings and press "Enable webcam" again — or open a video file instead. The rest of the app works as before.' };
  }
  if (name === 'NotFoundError' || name === 'OverconstrainedError' || name === 'DevicesNotFoundError') {
    return { state: 'no-camera', text: 'No camera was found. Connect one and press "Enable webcam" again, or open a video file instead.' };
  }
  if (name === 'NotReadableError' || name === 'TrackStartError' || name === 'AbortError') {
    return { state: 'no-camera', text: 'The camera is in use by another program or could not start. Close the other program and try again, or open a video file.' };
  }
  return { state: 'error', text: `The camera could not start (${name || String(e)}). You can open a video file instead.` };
}

export function mountCameraPanel(container: HTMLElement, deps: CameraPanelDeps = {}): CameraPanel {
  injectStyle();
  const mountTriangle = deps.mountTriangle ?? defaultMountTriangle;
  const root = document.createElement('div');
  root.className = 'cam';
  root.dataset.testid = 'camera-panel';
  root.innerHTML = `
    <h2 class="panel-title">Camera: body images</h2>
    <div class="cam-row cam-sources">
      <button type="button" data-testid="camera-start">Enable webcam</button>
      <button type="button" data-testid="camera-stop" hidden>Stop</button>
      <label class="cam-file"><span>Open video…</span>
        <input type="file" accept="video/mp4,video/webm,video/ogg,video/quicktime,.mp4,.webm,.ogv,.mov" data-testid="video-file"></label>
      <span class="cam-drop">or drop a video (mp4, webm) here</span>
    </div>
    <p class="cam-message" role="status" aria-live="polite" data-testid="camera-message">
      Turn on the webcam (or open a video), step out of view and capture the background; then move.
    </p>
    <div class="cam-row cam-controls" role="group" aria-label="Body mask settings">
      <button type="button" data-testid="capture-background" disabled>Capture background</button>
      <label title="Seconds to step out of view before the background is taken">in
        <input type="number" min="0" max="10" step="1" value="3" style="width:3.5em" data-testid="countdown"> s</label>
      <label title="Luminance of |I − I0| above which a pixel is body">threshold
        <input type="range" min="1" max="160" value="16" data-testid="threshold" disabled>
        <output data-testid="threshold-value">auto</output></label>
      <label><input type="checkbox" data-testid="threshold-auto" checked> auto (Otsu)</label>
      <label title="n grow (3×3 dilation) then n shrink (erosion) steps fill holes">grow/shrink
        <input type="range" min="0" max="8" value="${DEFAULT_MASK_PARAMS.grow}" data-testid="grow">
        <output data-testid="grow-value">${DEFAULT_MASK_PARAMS.grow}</output></label>
      <label><input type="checkbox" data-testid="keep-largest" ${DEFAULT_MASK_PARAMS.keepLargest ? 'checked' : ''}> keep largest part</label>
    </div>
    <div class="cam-views">
      <div class="cam-stage">
        <video muted playsinline data-testid="camera-video"></video>
        <canvas class="cam-picture" data-testid="camera-picture" hidden></canvas>
        <canvas class="cam-overlay" data-testid="camera-overlay"></canvas>
        <div class="cam-countdown" data-testid="camera-countdown"></div>
      </div>
      <div class="cam-live">
        <div class="cam-row cam-controls">
          <label title="Frames in the live plot">window
            <input type="range" min="30" max="900" step="10" value="150" data-testid="window">
            <output data-testid="window-value">150</output></label>
          <label title="Z shown at half brightness; off shows Z as it is">contrast
            <input type="range" min="0" max="95" step="1" value="0" data-testid="contrast">
            <output data-testid="contrast-value">off</output></label>
        </div>
        <canvas data-testid="camera-live-plot" aria-label="Live Z/Z* plot of the rolling window" role="img"></canvas>
        <div class="cam-axis"><span data-testid="axis-start"></span><span>time →</span><span data-testid="axis-end"></span></div>
        <div class="cam-hover" data-testid="camera-hover">
          <canvas width="${THUMB}" height="${THUMB}" data-testid="hover-i"></canvas>
          <canvas width="${THUMB}" height="${THUMB}" data-testid="hover-j"></canvas>
          <span class="cam-hover-text">Point at the plot to see the two body images.</span>
        </div>
      </div>
    </div>
    <div class="cam-scrub">
      <button type="button" data-testid="camera-pause" disabled>Pause</button>
      <input type="range" min="0" max="0" value="0" data-testid="camera-scrub" aria-label="Recorded frame" disabled>
      <canvas width="${GRID}" height="${GRID}" data-testid="scrub-mask" title="The centred body mask of this frame"></canvas>
      <span data-testid="scrub-readout"></span>
    </div>
    <div class="cam-row">
      <button type="button" data-testid="camera-export-png" disabled>Plot PNG</button>
      <button type="button" data-testid="camera-export-npy" disabled>Z, Z* (.npy)</button>
      <button type="button" data-testid="camera-full-plot" disabled>Whole recording plot</button>
      <button type="button" data-testid="camera-graph" disabled title="Motifs and the motion graph of the recording (chapter 3 read on body images)">Motion graph</button>
      <span class="cam-stats" data-testid="camera-stats"></span>
    </div>
    <div class="cam-graph" data-testid="camera-graph-result" aria-live="polite"></div>
    <div class="cam-full" data-testid="camera-full"></div>`;
  container.appendChild(root);

  const $ = <T extends Element>(id: string) => root.querySelector<T>(`[data-testid="${id}"]`)!;
  const startBtn = $<HTMLButtonElement>('camera-start');
  const stopBtn = $<HTMLButtonElement>('camera-stop');
  const fileInput = $<HTMLInputElement>('video-file');
  const message = $<HTMLParagraphElement>('camera-message');
  const bgBtn = $<HTMLButtonElement>('capture-background');
  const countdownInput = $<HTMLInputElement>('countdown');
  const thresholdInput = $<HTMLInputElement>('threshold');
  const thresholdOut = $<HTMLOutputElement>('threshold-value');
  const thresholdAuto = $<HTMLInputElement>('threshold-auto');
  const growInput = $<HTMLInputElement>('grow');
  const growOut = $<HTMLOutputElement>('grow-value');
  const keepLargest = $<HTMLInputElement>('keep-largest');
  const video = $<HTMLVideoElement>('camera-video');
  const picture = $<HTMLCanvasElement>('camera-picture');
  const overlay = $<HTMLCanvasElement>('camera-overlay');
  const countdownEl = $<HTMLDivElement>('camera-countdown');
  const windowInput = $<HTMLInputElement>('window');
  const windowOut = $<HTMLOutputElement>('window-value');
  const contrastInput = $<HTMLInputElement>('contrast');
  const contrastOut = $<HTMLOutputElement>('contrast-value');
  const live = $<HTMLCanvasElement>('camera-live-plot');
  const axisStart = $<HTMLSpanElement>('axis-start');
  const axisEnd = $<HTMLSpanElement>('axis-end');
  const hoverI = $<HTMLCanvasElement>('hover-i');
  const hoverJ = $<HTMLCanvasElement>('hover-j');
  const hoverText = root.querySelector<HTMLSpanElement>('.cam-hover-text')!;
  const pauseBtn = $<HTMLButtonElement>('camera-pause');
  const scrub = $<HTMLInputElement>('camera-scrub');
  const scrubMask = $<HTMLCanvasElement>('scrub-mask');
  const scrubReadout = $<HTMLSpanElement>('scrub-readout');
  const pngBtn = $<HTMLButtonElement>('camera-export-png');
  const npyBtn = $<HTMLButtonElement>('camera-export-npy');
  const fullBtn = $<HTMLButtonElement>('camera-full-plot');
  const stats = $<HTMLSpanElement>('camera-stats');
  const fullHost = $<HTMLDivElement>('camera-full');
  const graphBtn = $<HTMLButtonElement>('camera-graph');
  const graphOut = $<HTMLDivElement>('camera-graph-result');

  // ---- state
  let state: State = 'idle';
  let stream: MediaStream | null = null;
  let fileName = '';
  let worker: Worker | null = null;
  let workerReady: Promise<VisionEngine> | null = null;
  let engine: VisionEngine | null = null;
  let session: MaskSession | null = null;
  let sessionReady: Promise<MaskSession> | null = null;
  let hasBackground = false;
  let capturing = false;
  let paused = false;
  let scrubbed: number | null = null;
  let seq = 0;
  let inFlight = 0;
  let t0 = 0;
  let frameCallback = 0;
  let countdownTimer = 0;
  let destroyed = false;
  let fullView: TriangleView | null = null;
  let lut = contrastLut(null);
  let raster = new Uint32Array(0);
  let rasterImage: ImageData | null = null;
  let lastReply: MaskReply | null = null;
  let lastZsII = NaN;
  /** Capture time of the session's first frame: frame times count from it. */
  let t0Session = 0;
  /** The video file being analysed, frame by frame; each new file or Stop bumps the run. */
  let videoSource: VideoFrames | null = null;
  let videoRun = 0;
  /** Waiting for the worker to answer (a file's frames wait, none is dropped). */
  let answered: Array<() => void> = [];
  /** The camera's presentedFrames at the last frame callback, to count frames never seen. */
  let lastPresented = -1;
  const grabCanvas = document.createElement('canvas');
  const grabCtx = grabCanvas.getContext('2d', { willReadFrequently: true })!;
  const overlayCtx = overlay.getContext('2d')!;
  const liveCtx = live.getContext('2d')!;
  // Throughput: completion times of the last frames, and per-stage means.
  const done: number[] = [];
  let msWorker = 0;
  let msMain = 0;
  let msGrab = 0;
  let dropped = 0;

  /** Lowest automatic threshold, from the background's noise. */
  let floor = DEFAULT_MASK_PARAMS.floor;
  const params = (): MaskParams => ({
    threshold: thresholdAuto.checked ? null : Number(thresholdInput.value),
    floor,
    grow: Number(growInput.value),
    keepLargest: keepLargest.checked,
  });

  function say(text: string, error = false): void {
    message.textContent = text;
    message.classList.toggle('is-error', error);
  }

  function setState(s: State): void {
    state = s;
    root.dataset.state = s;
    const running = s === 'live' || s === 'video';
    startBtn.hidden = s === 'live';
    stopBtn.hidden = !running;
    // A file's background is the median of frames spread over it; only the camera captures one.
    bgBtn.disabled = s !== 'live';
    pauseBtn.disabled = !running && !(session && session.length);
  }
  setState('idle');
  root.dataset.background = 'none';
  root.dataset.frames = '0';

  // ---- worker and kernel (both started on first use only)
  function ensureWorker(): Promise<VisionEngine> {
    if (workerReady) return workerReady;
    worker = new Worker(new URL('../../workers/vision.worker.ts', import.meta.url), { type: 'module' });
    workerReady = new Promise<VisionEngine>((resolve, reject) => {
      const w = worker!;
      w.addEventListener('error', (ev) => {
        reject(new Error(`vision worker failed to start: ${ev.message || 'unknown error'}`));
      }, { once: true });
      w.addEventListener('message', (ev: MessageEvent<VisionReply>) => {
        const m = ev.data;
        if (m.type === 'ready') {
          engine = m.engine;
          root.dataset.engine = m.engine;
          if (m.fallbackReason) say(`opencv.js did not start (${m.fallbackReason}); using the built-in mask pipeline.`);
          resolve(m.engine);
        }
      });
    });
    worker.addEventListener('message', onWorkerMessage);
    const req: VisionRequest = { type: 'init', engine: deps.engine ?? 'opencv' };
    worker.postMessage(req);
    sendSettings();
    return workerReady;
  }

  function ensureSession(): Promise<MaskSession> {
    sessionReady ??= loadMasksKernel(masksWasmUrl).then((k) => {
      k.warmUp();
      session = new MaskSession(k, { grid: GRID, window: Number(windowInput.value) });
      resizeRaster();
      return session;
    });
    return sessionReady;
  }

  function sendSettings(): void {
    if (!worker) return;
    const settings: VisionSettings = { params: params(), grid: GRID, overlayWidth: 320, thumb: THUMB };
    const req: VisionRequest = { type: 'settings', settings };
    worker.postMessage(req);
  }

  function onWorkerMessage(ev: MessageEvent<VisionReply>): void {
    const m = ev.data;
    if (m.type === 'mask') {
      inFlight = Math.max(0, inFlight - 1);
      onMask(m);
      wakeWaiting();
    } else if (m.type === 'background') {
      hasBackground = true;
      floor = m.floor;
      root.dataset.background = 'set';
      root.dataset.noise = String(m.noise);
      root.dataset.backgroundCount = String(Number(root.dataset.backgroundCount ?? 0) + 1);
      sendSettings();
      session?.reset();
      scrubbed = null;
      say(`Background captured (median of ${m.frames} frames; noise ${m.noise}, automatic threshold at least ${m.floor}). Step in and move.`);
    } else if (m.type === 'error') {
      if (m.seq !== undefined) inFlight = Math.max(0, inFlight - 1);
      say(m.message, true);
      wakeWaiting();
    }
  }

  function wakeWaiting(): void {
    const w = answered;
    answered = [];
    for (const f of w) f();
  }

  /** Resolves once fewer than `limit` frames are with the worker (or the run was stopped). */
  async function workerBelow(limit: number, run: number): Promise<void> {
    while (inFlight >= limit && run === videoRun) await new Promise<void>((r) => answered.push(r));
  }

  // ---- frames
  function processSize(vw = video.videoWidth, vh = video.videoHeight): { w: number; h: number } {
    const s = Math.min(1, MAX_PROCESS_WIDTH / Math.max(vw, 1));
    // Even sizes keep 4:2:0 sources and the grid arithmetic simple.
    return { w: Math.max(2, Math.round((vw * s) / 2) * 2), h: Math.max(2, Math.round((vh * s) / 2) * 2) };
  }

  function grab(): { data: ArrayBuffer; w: number; h: number } | null {
    if (!video.videoWidth) return null;
    const { w, h } = processSize();
    if (grabCanvas.width !== w || grabCanvas.height !== h) { grabCanvas.width = w; grabCanvas.height = h; }
    grabCtx.drawImage(video, 0, 0, w, h);
    const img = grabCtx.getImageData(0, 0, w, h);
    return { data: img.data.buffer as ArrayBuffer, w, h };
  }

  let videoFrames = typeof VideoFrame === 'function';
  function videoFrameOf(): VideoFrame | null {
    if (!videoFrames) return null;
    try {
      return new VideoFrame(video);
    } catch {
      videoFrames = false;
      return null;
    }
  }

  /**
   * One camera frame (live only: a file's frames come from analyseFile). The camera does not
   * wait: when the worker is behind, the frame is dropped and counted, as are frames the
   * browser presented between two callbacks.
   */
  function onFrame(now: number, meta?: VideoFrameCallbackMetadata): void {
    frameCallback = 0;
    if (destroyed || state !== 'live') return;
    scheduleFrame();
    if (capturing || !hasBackground || !worker || !session) { lastPresented = -1; return; }
    if (session.full) { stopAll('The recording is full; export it, then start again.'); return; }
    if (meta) {
      if (lastPresented >= 0 && meta.presentedFrames > lastPresented + 1) countDropped(meta.presentedFrames - lastPresented - 1);
      lastPresented = meta.presentedFrames;
    }
    if (inFlight >= MAX_IN_FLIGHT) { countDropped(1); return; }
    if (!video.videoWidth) return;
    const tg = performance.now();
    // The frame's own timestamp when the browser gives it (camera or file), else the callback's.
    const time = meta && Number.isFinite(meta.mediaTime) ? meta.mediaTime : (now - t0) / 1000;
    const { w, h } = processSize();
    let req: VisionRequest;
    let transfer: Transferable[];
    const frame = videoFrameOf();
    if (frame) {
      // The worker turns the frame into pixels: the page's thread only wraps it.
      req = { type: 'frame', seq: ++seq, time, width: w, height: h, frame };
      transfer = [frame];
    } else {
      const g = grab()!;
      req = { type: 'frame', seq: ++seq, time, width: g.w, height: g.h, data: g.data };
      transfer = [g.data];
    }
    msGrab = ema(msGrab, performance.now() - tg);
    inFlight++;
    worker.postMessage(req, transfer);
  }

  function countDropped(n: number): void {
    dropped += n;
    root.dataset.dropped = String(dropped);
  }

  function scheduleFrame(): void {
    if (frameCallback || destroyed) return;
    if ('requestVideoFrameCallback' in video) {
      frameCallback = video.requestVideoFrameCallback((now, meta) => onFrame(now, meta));
    } else {
      frameCallback = requestAnimationFrame((now) => onFrame(now)) as number;
    }
  }

  function onMask(m: MaskReply): void {
    // Frames still on their way when the source stopped are not part of the recording.
    if (!session || destroyed || !(state === 'live' || state === 'video')) return;
    const tm = performance.now();
    lastReply = m;
    const grid = new Uint8Array(m.grid);
    // Camera frames count from the first one recorded; a file's frames keep their media time.
    if (session.length === 0) t0Session = state === 'video' ? 0 : m.time;
    const f = session.append(grid, { time: m.time - t0Session, area: m.area, cx: m.cx, cy: m.cy, threshold: m.threshold },
      { data: new Uint8ClampedArray(m.thumb), size: m.thumbSize }, { width: m.width, height: m.height });
    const self = session.windowPair(f, f);
    lastZsII = self ? self.zStar : NaN;
    drawOverlay(m);
    if (scrubbed === null && !paused) drawLive();
    updateScrubRange();
    msWorker = ema(msWorker, m.ms.total);
    msMain = ema(msMain, performance.now() - tm);
    const now = performance.now();
    done.push(now);
    while (done.length && now - done[0]! > 2000) done.shift();
    const fps = done.length > 1 ? (done.length - 1) / ((done[done.length - 1]! - done[0]!) / 1000) : 0;
    Object.assign(root.dataset, {
      frames: String(session.length),
      area: String(m.area),
      cx: Number.isFinite(m.cx) ? m.cx.toFixed(2) : '',
      cy: Number.isFinite(m.cy) ? m.cy.toFixed(2) : '',
      threshold: String(m.threshold),
      zstarIi: Number.isFinite(lastZsII) ? lastZsII.toFixed(4) : '',
      fps: fps.toFixed(1),
      msWorker: msWorker.toFixed(2),
      msConvert: m.ms.convert.toFixed(2),
      msMask: m.ms.mask.toFixed(2),
      msGrid: m.ms.grid.toFixed(2),
      msMain: msMain.toFixed(2),
      msGrab: msGrab.toFixed(2),
      dropped: String(dropped),
      source: `${m.width}x${m.height}`,
    });
    if (session.length % 10 === 1) showStats(fps);
    if (session.length === 1) enableRecordingControls();
  }

  function showStats(fps: number): void {
    if (!session || !lastReply) return;
    const r = lastReply;
    // The camera runs in real time and drops what the pipeline cannot take; a file never does.
    const kept = state === 'live' || (state === 'idle' && !fileName)
      ? `${dropped} dropped while the pipeline was behind`
      : 'every frame analysed';
    stats.textContent = `${session.length} frames · ${kept} · ${fps.toFixed(1)} fps · worker ${msWorker.toFixed(1)} ms (${engine}) · page ${(msMain + msGrab).toFixed(1)} ms · ${r.width}×${r.height}`;
  }

  function ema(prev: number, v: number): number {
    return prev ? prev * 0.9 + v * 0.1 : v;
  }

  // ---- drawing
  function drawOverlay(m: MaskReply): void {
    if (overlay.width !== m.overlayWidth || overlay.height !== m.overlayHeight) {
      overlay.width = m.overlayWidth;
      overlay.height = m.overlayHeight;
    }
    overlayCtx.putImageData(new ImageData(new Uint8ClampedArray(m.overlay), m.overlayWidth, m.overlayHeight), 0, 0);
    if (m.area > 0) {
      const s = m.overlayWidth / m.width;
      const x = m.cx * s, y = m.cy * s;
      overlayCtx.strokeStyle = '#ff0';
      overlayCtx.lineWidth = 2;
      overlayCtx.beginPath();
      overlayCtx.moveTo(x - 8, y); overlayCtx.lineTo(x + 8, y);
      overlayCtx.moveTo(x, y - 8); overlayCtx.lineTo(x, y + 8);
      overlayCtx.stroke();
    }
  }

  function resizeRaster(): void {
    if (!session) return;
    const W = session.window;
    live.width = 2 * W;
    live.height = W;
    raster = new Uint32Array(2 * W * W);
    rasterImage = new ImageData(new Uint8ClampedArray(raster.buffer), 2 * W, W);
  }

  function drawLive(): void {
    if (!session || !rasterImage) return;
    const view = session.windowView();
    rasterWindow(view, lut, raster);
    liveCtx.putImageData(rasterImage, 0, 0);
    const first = Math.max(0, view.end - view.window + 1);
    const fps = session.fps();
    if (view.end >= 0) {
      axisStart.textContent = `${(session.frame(first).time).toFixed(1)} s`;
      axisEnd.textContent = `${(session.frame(view.end).time).toFixed(1)} s (frame ${view.end})`;
    }
    live.dataset.end = String(view.end);
    live.dataset.window = String(view.window);
    live.dataset.fps = fps.toFixed(2);
  }

  function drawGrid(canvas: HTMLCanvasElement, f: number): void {
    if (!session) return;
    const g = session.grid(f);
    const G = session.gridSize;
    canvas.width = G; canvas.height = G;
    const img = new ImageData(G, G);
    const px = new Uint32Array(img.data.buffer);
    for (let k = 0; k < G * G; k++) px[k] = g[k] ? 0xffffffff : 0xff202020;
    canvas.getContext('2d')!.putImageData(img, 0, 0);
  }

  function drawThumb(canvas: HTMLCanvasElement, f: number): void {
    if (!session) return;
    const t = session.thumbnail(f);
    if (!t) { drawGrid(canvas, f); return; }
    canvas.width = t.size; canvas.height = t.size;
    canvas.getContext('2d')!.putImageData(new ImageData(new Uint8ClampedArray(t.data), t.size, t.size), 0, 0);
  }

  function showPair(i: number, j: number, z?: number, zStar?: number): void {
    if (!session || i < 0 || j >= session.length) return;
    drawThumb(hoverI, i);
    drawThumb(hoverJ, j);
    const p = z === undefined || !Number.isFinite(z) || !Number.isFinite(zStar) ? session.windowPair(i, j) ?? pairOf(i, j) : { z, zStar: zStar! };
    const ti = session.frame(i).time, tj = session.frame(j).time;
    hoverText.innerHTML = `frames ${i} (${ti.toFixed(2)} s) and ${j} (${tj.toFixed(2)} s)<br>` +
      `<b style="color:#f55">Z</b> ${p.z.toFixed(3)} · <b style="color:#5ff">Z*</b> ${p.zStar!.toFixed(3)}`;
  }

  function pairOf(i: number, j: number): { z: number; zStar: number } {
    const z = new Float32Array(1), zs = new Float32Array(1);
    session!.tile({ i0: i, i1: i + 1, j0: j, j1: j + 1 }, z, zs);
    return { z: z[0]!, zStar: zs[0]! };
  }

  live.addEventListener('pointermove', (ev) => {
    if (!session) return;
    const r = live.getBoundingClientRect();
    const px = Math.floor(((ev.clientX - r.left) / r.width) * live.width);
    const py = Math.floor(((ev.clientY - r.top) / r.height) * live.height);
    const pair = windowCellAt(session.windowView(), px, py);
    if (pair) showPair(pair.i, pair.j);
  });

  // ---- scrubbing
  function updateScrubRange(): void {
    if (!session) return;
    scrub.max = String(Math.max(0, session.length - 1));
    if (scrubbed === null) scrub.value = scrub.max;
  }

  function showScrubbed(f: number): void {
    if (!session || !session.length) return;
    const k = Math.max(0, Math.min(session.length - 1, f));
    scrubbed = k;
    session.showUpTo(k);
    drawLive();
    drawGrid(scrubMask, k);
    const info = session.frame(k);
    const self = session.windowPair(k, k);
    fullView?.setCursor(k);
    scrubReadout.textContent = `frame ${k} · ${info.time.toFixed(2)} s · area ${info.area} px · Z*ii ${self ? self.zStar.toFixed(3) : '–'}`;
    Object.assign(root.dataset, {
      scrubFrame: String(k),
      scrubTime: info.time.toFixed(4),
      scrubArea: String(info.area),
      scrubCx: Number.isFinite(info.cx) ? info.cx.toFixed(2) : '',
      scrubCy: Number.isFinite(info.cy) ? info.cy.toFixed(2) : '',
      scrubZStarIi: self ? self.zStar.toFixed(4) : '',
    });
  }

  function goLive(): void {
    scrubbed = null;
    paused = false;
    pauseBtn.textContent = 'Pause';
    if (session) { session.showUpTo(session.length - 1); drawLive(); updateScrubRange(); }
  }

  scrub.addEventListener('input', () => {
    if (!paused) { paused = true; pauseBtn.textContent = 'Live'; }
    showScrubbed(Number(scrub.value));
  });
  pauseBtn.addEventListener('click', () => {
    if (paused) goLive();
    else {
      paused = true;
      pauseBtn.textContent = 'Live';
      if (session && session.length) showScrubbed(session.length - 1);
    }
  });

  function enableRecordingControls(): void {
    pngBtn.disabled = false;
    npyBtn.disabled = false;
    fullBtn.disabled = false;
    graphBtn.disabled = false;
    scrub.disabled = false;
    pauseBtn.disabled = false;
  }

  // ---- controls
  thresholdAuto.addEventListener('change', () => {
    thresholdInput.disabled = thresholdAuto.checked;
    if (!thresholdAuto.checked && lastReply) thresholdInput.value = String(lastReply.threshold);
    thresholdOut.textContent = thresholdAuto.checked ? 'auto' : thresholdInput.value;
    sendSettings();
  });
  thresholdInput.addEventListener('input', () => { thresholdOut.textContent = thresholdInput.value; sendSettings(); });
  growInput.addEventListener('input', () => { growOut.textContent = growInput.value; sendSettings(); });
  keepLargest.addEventListener('change', sendSettings);
  windowInput.addEventListener('input', () => {
    windowOut.textContent = windowInput.value;
    if (!session) return;
    session.setWindow(Number(windowInput.value));
    resizeRaster();
    drawLive();
  });
  contrastInput.addEventListener('input', () => {
    const v = Number(contrastInput.value);
    lut = contrastLut(v === 0 ? null : v / 100);
    contrastOut.textContent = v === 0 ? 'off' : `Z½ ${(v / 100).toFixed(2)}`;
    drawLive();
  });

  // ---- background
  function captureBackground(): void {
    if (!(state === 'live' || state === 'video') || capturing) return;
    const secs = Math.max(0, Math.min(10, Number(countdownInput.value) || 0));
    capturing = true;
    bgBtn.disabled = true;
    let left = secs;
    const tick = () => {
      if (destroyed) return;
      if (left > 0) {
        countdownEl.textContent = String(left);
        say(`Step out of view: the background is taken in ${left} s.`);
        left--;
        countdownTimer = window.setTimeout(tick, 1000);
        return;
      }
      countdownEl.textContent = '';
      void collectBackgroundLive();
    };
    tick();
  }

  /**
   * One background frame as RGBA bytes, converted here and now: the worker may be busy
   * loading opencv.js, and a camera stalls while its VideoFrames are held. VideoFrame.copyTo
   * is the conversion the worker uses for the frames it masks, so I and I0 agree.
   */
  async function backgroundPixels(): Promise<ArrayBuffer | null> {
    if (!video.videoWidth) return null;
    const { w, h } = processSize();
    const f = videoFrameOf();
    if (f) {
      try {
        if (f.displayWidth === w && f.displayHeight === h) {
          const out = new Uint8Array(w * h * 4);
          await f.copyTo(out, { format: 'RGBA', colorSpace: 'srgb' } as VideoFrameCopyToOptions);
          return out.buffer;
        }
      } catch {
        /* no RGBA output here: the canvas below converts */
      } finally {
        f.close();
      }
    }
    return grab()?.data ?? null;
  }

  /** Hands one background frame to the worker. */
  async function sendBackgroundFrame(first: boolean, last: boolean): Promise<boolean> {
    const f = await backgroundPixels();
    if (!f && !last && !first) return false;
    const { w, h } = processSize();
    const req: VisionRequest = { type: 'background', width: w, height: h, frames: f ? [f] : [], first, last };
    worker!.postMessage(req, f ? [f] : []);
    return true;
  }

  async function collectBackgroundLive(): Promise<void> {
    say('Taking the background…');
    // Only the worker's existence is needed: it takes the frames while opencv.js still loads.
    void ensureWorker().catch(() => undefined);
    let taken = 0;
    const tStart = performance.now();
    await new Promise<void>((resolve) => {
      const step = async () => {
        if (destroyed || !(state === 'live' || state === 'video')) { resolve(); return; }
        const last = taken === BACKGROUND_FRAMES - 1;
        if (await sendBackgroundFrame(taken === 0, last)) taken++;
        if (taken >= BACKGROUND_FRAMES) { resolve(); return; }
        if ('requestVideoFrameCallback' in video) video.requestVideoFrameCallback(() => void step());
        else setTimeout(() => void step(), 33);
      };
      void step();
    });
    capturing = false;
    root.dataset.backgroundMs = (performance.now() - tStart).toFixed(0);
    bgBtn.disabled = !(state === 'live' || state === 'video');
  }

  bgBtn.addEventListener('click', captureBackground);

  // ---- sources
  async function startWebcam(): Promise<void> {
    if (state === 'live' || state === 'starting') return;
    stopAll();
    setState('starting');
    say('Asking for the camera…');
    if (!navigator.mediaDevices?.getUserMedia) {
      setState('no-camera');
      say('This browser gives no camera access here (the camera needs https or localhost). You can open a video file instead.', true);
      return;
    }
    // Start the worker and the kernel while the permission prompt is up.
    const ready = Promise.all([ensureWorker(), ensureSession()]);
    try {
      stream = await navigator.mediaDevices.getUserMedia({ video: { width: { ideal: 640 }, height: { ideal: 480 }, frameRate: { ideal: 30 } }, audio: false });
    } catch (e) {
      const d = describeMediaError(e);
      setState(d.state);
      say(d.text, true);
      return;
    }
    if (destroyed) { stream.getTracks().forEach((t) => t.stop()); return; }
    fileName = '';
    countDropped(-dropped);
    picture.hidden = true;
    video.srcObject = stream;
    try { await video.play(); } catch { /* autoplay of a muted stream is allowed; metadata follows */ }
    t0 = performance.now();
    hasBackground = false;
    root.dataset.background = 'none';
    setState('live');
    say('Step out of view and press "Capture background".');
    if (!(await pipelineReady(ready))) return;
    session!.reset();
    scheduleFrame();
  }

  /** Waits for the worker and session; on failure says why and leaves the panel in its error state. */
  async function pipelineReady(ready: Promise<unknown>): Promise<boolean> {
    try {
      await ready;
      return true;
    } catch (e) {
      setState('error');
      say(`The mask pipeline could not start: ${String(e)}`, true);
      return false;
    }
  }

  async function openVideo(file: File): Promise<void> {
    stopAll();
    if (file.type && !file.type.startsWith('video/')) {
      setState('error');
      say(`${file.name}: not a video file (${file.type}). Open an mp4 or webm.`, true);
      return;
    }
    const run = videoRun;
    setState('starting');
    hasBackground = false;
    countDropped(-dropped);
    root.dataset.background = 'none';
    root.dataset.videoDone = 'false';
    fileName = file.name;
    say(`Opening ${file.name}…`);
    const ready = Promise.all([ensureWorker(), ensureSession()]);
    let source: VideoFrames;
    try {
      source = await openVideoFrames(file, video);
    } catch (e) {
      if (run !== videoRun) return;
      setState('error');
      say(`${file.name}: this browser cannot decode the video (${(e as Error).message}). Try a webm (VP8/VP9) or an H.264 mp4.`, true);
      return;
    }
    if (run !== videoRun) { source.close(); return; }
    videoSource = source;
    root.dataset.videoMethod = source.method;
    root.dataset.videoFrames = String(source.frameCount);
    if (!(await pipelineReady(ready)) || run !== videoRun) return;
    setState('video');
    try {
      await analyseFile(source, file.name, run);
    } catch (e) {
      if (run !== videoRun) return;
      setState('error');
      say(`${file.name}: ${(e as Error).message}`, true);
    }
  }

  /**
   * The background (per-pixel median of frames spread over the clip: a moving person is an
   * outlier at every pixel), then every frame in order, each sent once the worker has room.
   */
  async function analyseFile(source: VideoFrames, name: string, run: number): Promise<void> {
    const w0 = worker!;
    const s = session!;
    s.reset();
    const how = source.method === 'decoder' ? '' : ` (seeking: ${source.fallbackReason})`;
    say(`${name}: computing the background from ${BACKGROUND_FRAMES} frames…${how}`);
    const gotBackground = new Promise<void>((resolve) => {
      const onBg = (ev: MessageEvent<VisionReply>) => { if (ev.data.type === 'background') { w0.removeEventListener('message', onBg); resolve(); } };
      w0.addEventListener('message', onBg);
    });
    let size: { w: number; h: number } | null = null;
    let taken = 0;
    for await (const { frame } of source.frames(new Set(spreadIndices(source.frameCount, BACKGROUND_FRAMES)))) {
      if (run !== videoRun) { frame.close(); return; }
      size ??= processSize(frame.displayWidth, frame.displayHeight);
      const req: VisionRequest = { type: 'background', width: size.w, height: size.h, frames: [frame], first: taken === 0, last: false };
      w0.postMessage(req, [frame]);
      taken++;
    }
    if (!size || taken === 0) throw new Error('no frame could be decoded');
    w0.postMessage({ type: 'background', width: size.w, height: size.h, frames: [], first: false, last: true } satisfies VisionRequest);
    await gotBackground;
    if (run !== videoRun) return;
    s.reset();
    scrubbed = null;
    const total = source.frameCount;
    say(`${name}: analysing every frame (${total})…`);
    picture.hidden = false;
    const pictureCtx = picture.getContext('2d')!;
    for await (const { frame, index, time } of source.frames()) {
      await workerBelow(MAX_IN_FLIGHT, run);
      if (run !== videoRun) { frame.close(); return; }
      if (s.full) { frame.close(); stopAll(`${name}: the recording is full after ${s.length} frames; export it, then open the rest.`); return; }
      if (picture.width !== size.w || picture.height !== size.h) { picture.width = size.w; picture.height = size.h; }
      pictureCtx.drawImage(frame, 0, 0, size.w, size.h);
      const req: VisionRequest = { type: 'frame', seq: ++seq, time, width: size.w, height: size.h, frame };
      inFlight++;
      w0.postMessage(req, [frame]);
      if (index % 15 === 14) say(`${name}: analysing every frame… ${index + 1} of ${total}`);
    }
    await workerBelow(1, run);
    if (run !== videoRun) return;
    say(`${name}: all ${s.length} frames analysed. Hover the plot to compare body images; scrub to review masks.`);
    setState('idle');
    root.dataset.videoDone = 'true';
    showStats(0);
    showFullPlot();
  }

  startBtn.addEventListener('click', () => { void startWebcam(); });
  stopBtn.addEventListener('click', () => {
    const live = state === 'live';
    const n = session?.length ?? 0;
    stopAll(live
      ? `Stopped after ${n} frames (${dropped} dropped while the pipeline was behind). The recording stays: scrub, export, or start again.`
      : 'Stopped. The frames analysed so far stay: scrub, export, or open the file again.');
  });
  fileInput.addEventListener('change', () => {
    const f = fileInput.files?.[0];
    if (f) void openVideo(f);
    fileInput.value = '';
  });
  root.addEventListener('dragover', (ev) => {
    if (ev.dataTransfer?.types.includes('Files')) { ev.preventDefault(); ev.stopPropagation(); root.classList.add('dragover'); }
  });
  root.addEventListener('dragleave', () => root.classList.remove('dragover'));
  root.addEventListener('drop', (ev) => {
    root.classList.remove('dragover');
    const f = ev.dataTransfer?.files?.[0];
    if (!f) return;
    // The page's own drop handler (motion files) must not also take a video.
    ev.preventDefault();
    ev.stopPropagation();
    void openVideo(f);
  });

  function stopAll(text?: string): void {
    videoRun++;
    videoSource?.close();
    videoSource = null;
    if (countdownTimer) { clearTimeout(countdownTimer); countdownTimer = 0; }
    countdownEl.textContent = '';
    capturing = false;
    if (stream) { stream.getTracks().forEach((t) => t.stop()); stream = null; }
    if (frameCallback && 'cancelVideoFrameCallback' in video) video.cancelVideoFrameCallback(frameCallback);
    frameCallback = 0;
    inFlight = 0;
    wakeWaiting();
    lastPresented = -1;
    video.pause();
    video.srcObject = null;
    if (state === 'live' || state === 'video' || state === 'starting') setState('idle');
    if (text) say(text);
    if (session && session.length) showFullPlot();
  }

  // ---- the whole recording in the page's triangle view
  function showFullPlot(): void {
    if (!session || !session.length) return;
    const s = session;
    const n = s.length;
    if (!fullView) {
      fullView = mountTriangle(fullHost, { title: 'Whole recording', legend: false, maxHeight: 320 });
      fullView.on('hover', (h) => { if (h) showPair(h.i, h.j, h.z, h.zStar); });
      fullView.on('pick', ({ j }) => { scrub.value = String(j); paused = true; pauseBtn.textContent = 'Live'; showScrubbed(j); });
    }
    fullView.setSource({
      n, fps: s.fps(), kind: 'similarity', label: fileName || 'camera',
      tile: (req, signal) => new Promise((resolve, reject) => {
        if (signal.aborted) { reject(new DOMException('aborted', 'AbortError')); return; }
        const rows = Math.ceil((req.i1 - req.i0) / (req.step ?? 1));
        const cols = Math.ceil((req.j1 - req.j0) / (req.step ?? 1));
        const a = new Float32Array(rows * cols), b = new Float32Array(rows * cols);
        // Clamp to the frames recorded when the source was set (later frames are not in it).
        s.tile({ ...req, i1: Math.min(req.i1, n), j1: Math.min(req.j1, n) }, a, b);
        resolve({ a, b, rows, cols });
      }),
    });
    root.dataset.fullPlot = String(n);
  }
  fullBtn.addEventListener('click', showFullPlot);

  // ---- exports (all in the page; nothing is uploaded)
  pngBtn.addEventListener('click', () => {
    live.toBlob((blob) => { if (blob) downloadBlob(blob, `${stem()}_live_ZZstar.png`); }, 'image/png');
  });
  npyBtn.addEventListener('click', () => {
    if (!session || !session.length) return;
    const n = session.length;
    // Beyond 4096 frames the matrices are sampled (4096² floats is already 64 MB each).
    const step = Math.ceil(n / 4096);
    const rows = Math.ceil(n / step);
    const z = new Float32Array(rows * rows), zs = new Float32Array(rows * rows);
    session.tile({ i0: 0, i1: n, j0: 0, j1: n, step }, z, zs);
    const tag = step > 1 ? `_step${step}` : '';
    downloadBlob(new Blob([encodeNpy(z, [rows, rows]) as BlobPart], { type: 'application/octet-stream' }), `${stem()}_Z${tag}.npy`);
    downloadBlob(new Blob([encodeNpy(zs, [rows, rows]) as BlobPart], { type: 'application/octet-stream' }), `${stem()}_Zstar${tag}.npy`);
  });
  // ---- motion graph of the recording (src/graph, reading D = 1 − Z)
  /** Frames the graph is read on at most; longer recordings are sampled. */
  const GRAPH_FRAMES = 900;
  graphBtn.addEventListener('click', () => {
    if (!session || session.length < 4) { graphOut.textContent = 'Record a few seconds first.'; return; }
    const s = session;
    graphOut.textContent = 'Reading the plot…';
    graphBtn.disabled = true;
    // Let the message paint before the (main-thread) analysis.
    setTimeout(() => {
      try {
        const n0 = s.length;
        const step = Math.ceil(n0 / GRAPH_FRAMES);
        const n = Math.ceil(n0 / step);
        const z = new Float32Array(n * n), zs = new Float32Array(n * n);
        s.tile({ i0: 0, i1: n0, j0: 0, j1: n0, step }, z, zs);
        const r = bodyImageGraph(z, zs, n, s.fps() / step, undefined, step);
        const c = r.classification;
        const esc = (t: string) => t.replace(/[&<>]/g, (ch) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;' }[ch]!));
        graphOut.innerHTML =
          `<div><b>Reading:</b> ${c.labels.map(esc).join(', ') || 'nothing periodic'}` +
          `${c.period_s ? ` · period ${c.period_s.toFixed(2)} s` : ''} · symmetric poses ${(100 * c.symmetricFraction).toFixed(0)} %</div>` +
          `<div><b>States:</b> ${r.graph.nodes.map((x) => `${esc(x.name)} <span class="muted">(frames ${x.frames.map((f) => f - 1).join(', ')})</span>`).join(' · ') || '–'}</div>` +
          `<div><b>Paths:</b> ${r.graph.edges.map((e) => esc(e.name)).join(' · ') || '–'}</div>` +
          `<div><button type="button" data-testid="camera-graph-dot">Graph (.dot)</button></div>`;
        graphOut.dataset.nodes = String(r.graph.nodes.length);
        graphOut.dataset.edges = String(r.graph.edges.length);
        graphOut.dataset.labels = c.labels.join(' ');
        graphOut.querySelector('button')!.addEventListener('click', () => {
          downloadBlob(new Blob([toDot(r.graph, `${stem()}_motion_graph`)], { type: 'text/vnd.graphviz' }), `${stem()}_motion_graph.dot`);
        });
      } catch (e) {
        graphOut.textContent = `The motion graph could not be read: ${String(e)}`;
      } finally {
        graphBtn.disabled = false;
      }
    }, 30);
  });

  function stem(): string {
    return (fileName || 'camera').replace(/\.[a-z0-9]+$/i, '').replace(/[^\w.-]+/g, '_');
  }

  return {
    element: root,
    get session() { return session; },
    openVideo,
    stop: () => stopAll(),
    destroy() {
      destroyed = true;
      stopAll();
      worker?.terminate();
      worker = null;
      fullView?.destroy();
      root.remove();
    },
  };
}
