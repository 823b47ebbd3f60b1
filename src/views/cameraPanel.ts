/**
 * The camera panel (chapter 4, docs/camera.md): the view of the camera pipeline
 * (src/camera/pipeline.ts). It draws what the pipeline reports — the picture and its mask, the
 * live triangle of the rolling window, the two body images under the pointer, the recording
 * frame by frame, the whole recording in the page's triangle view and its motion graph — and
 * forwards the user's input to it. It computes nothing itself.
 *
 *   mountCameraPanel(document.querySelector('#camera-panel')!, { mountTriangle, analyseGraph });
 *
 * Nothing leaves the machine: frames, masks and exports stay in the page.
 *
 * The panel root carries what the pipeline measures as data attributes (read by tests, handy in
 * devtools): data-state, data-engine, data-background, data-frames, data-area, data-cx,
 * data-cy, data-threshold, data-zstar-ii, data-fps, data-ms-worker, data-ms-main, data-dropped,
 * and for the scrubbed frame data-scrub-frame/-time/-area/-cx/-cy/-z-star-ii.
 */
import { DEFAULT_MASK_PARAMS } from '../camera/image';
import type { VisionEngine } from '../camera/messages';
import { CameraPipeline, GRID, THUMB, type CameraState } from '../camera/pipeline';
import { autoContrastZHalf, windowCellAt } from '../camera/raster';
import { contrastLut } from '../similarity/colour';
import { recordingNpy, recordingSource } from '../camera/recording';
import type { MaskSession } from '../camera/session';
import { mountCameraGraph, type AnalyseGraph } from './cameraGraph';
import { mountGesturePanel, type GesturePanel } from './gesturePanel';
import { drawBodyImage, drawMaskGrid, drawMaskOverlay, LiveTriangle } from './cameraDraw';
import { downloadBlob } from './download';
import { mountSpanOverlay, type SpanOverlay } from './graphView';
import { mountSpriteStage } from './spriteStage';
import { mountTriangle as defaultMountTriangle, type TriangleView } from './triangle';

export type { AnalyseGraph } from './cameraGraph';

export interface CameraPanelDeps {
  /** The recording's motion graph, run by the page's graph job (in the graph worker). */
  analyseGraph: AnalyseGraph;
  /** The page's triangle view (defaults to src/views/triangle.ts's). */
  mountTriangle?: typeof defaultMountTriangle;
  /** 'ts' runs the plain-TypeScript mask pipeline instead of opencv.js (same masks). */
  engine?: VisionEngine;
}

export interface CameraPanel {
  readonly element: HTMLElement;
  /** The recording (masks, measurements, Z/Z*), for other panels. */
  readonly session: MaskSession | null;
  /** The pipeline behind the panel (its events: frames, masks, state), for other panels. */
  readonly pipeline: CameraPipeline;
  /** Analyses a video file (for a page-wide drop handler that receives one). */
  openVideo(file: File): Promise<void>;
  stop(): void;
  destroy(): void;
}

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
.cam-graph-status { margin: 0; }
.cam-graph-view { max-width: 600px; }
.cam.is-gestures > :not(.cam-keep) { display: none; }
`;
  document.head.appendChild(s);
}

export function mountCameraPanel(container: HTMLElement, deps: CameraPanelDeps): CameraPanel {
  injectStyle();
  const mountTriangle = deps.mountTriangle ?? defaultMountTriangle;
  const root = document.createElement('div');
  root.className = 'cam';
  root.dataset.testid = 'camera-panel';
  root.innerHTML = `
    <h2 class="panel-title cam-keep" data-testid="camera-title">Camera: body images</h2>
    <div class="cam-row cam-mode cam-keep" role="radiogroup" aria-label="What the camera reads">
      <label><input type="radio" name="camera-mode" value="body" checked data-testid="camera-mode-body"> Body images</label>
      <label><input type="radio" name="camera-mode" value="gestures" data-testid="camera-mode-gestures"> Gestures (flag semaphore)</label>
    </div>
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
            <output data-testid="contrast-value">auto</output></label>
          <label title="Z½ follows the window: its median Z shows at half brightness (at most 0.90, so a still figure's noise stays faint)">
            <input type="checkbox" checked data-testid="contrast-auto"> auto</label>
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
  const contrastAuto = $<HTMLInputElement>('contrast-auto');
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

  const cam = new CameraPipeline({ video, engine: deps.engine });

  // ---- the Gestures mode (docs/gestures.md §15): its own view, mounted on first use
  const title = $<HTMLHeadingElement>('camera-title');
  const gestureHost = document.createElement('div');
  gestureHost.className = 'cam-keep';
  gestureHost.hidden = true;
  root.appendChild(gestureHost);
  let gestures: GesturePanel | null = null;
  const gesturesShown = () => root.classList.contains('is-gestures');
  function showMode(mode: 'body' | 'gestures'): void {
    const g = mode === 'gestures';
    root.classList.toggle('is-gestures', g);
    root.dataset.mode = mode;
    title.textContent = g ? 'Camera: gestures' : 'Camera: body images';
    gestureHost.hidden = !g;
    // One source at a time: the other mode's camera or file stops (what it recorded stays).
    if (g) { if (cam.running) cam.stopRecording(); gestures ??= mountGesturePanel(gestureHost, { analyseGraph: deps.analyseGraph }); }
    else gestures?.stop();
  }
  for (const r of root.querySelectorAll<HTMLInputElement>('input[name="camera-mode"]')) {
    r.addEventListener('change', () => { if (r.checked) showMode(r.value === 'gestures' ? 'gestures' : 'body'); });
  }
  root.dataset.mode = 'body';
  const openVideoFile = (f: File) => (gesturesShown() && gestures ? gestures.openVideo(f) : cam.openVideo(f));
  const liveTriangle = new LiveTriangle(live);
  const pictureCtx = picture.getContext('2d')!;
  // ---- what the view itself keeps: where the user scrubbed to, and how the plot is shown
  let paused = false;
  let scrubbed: number | null = null;
  let lut = contrastLut(null);
  let fullView: TriangleView | null = null;
  let spans: SpanOverlay | null = null;
  let capturing = false;
  /** Frames in the whole-recording plot (those recorded when it was last shown). */
  let fullFrames = 0;

  const session = () => cam.session;

  function controls() {
    return { threshold: thresholdAuto.checked ? null : Number(thresholdInput.value), grow: Number(growInput.value), keepLargest: keepLargest.checked };
  }
  cam.setMaskControls(controls());
  cam.setWindow(Number(windowInput.value));

  function showButtons(): void {
    const s = cam.state;
    const running = cam.running;
    startBtn.hidden = s === 'live';
    stopBtn.hidden = !running;
    // A file's background is the median of frames spread over it; only the camera captures one.
    bgBtn.disabled = s !== 'live' || capturing;
    pauseBtn.disabled = !running && !(session()?.length);
  }

  // ---- what the pipeline reports
  cam.on('state', (s: CameraState) => { root.dataset.state = s; showButtons(); });
  cam.on('message', ({ text, error }) => {
    message.textContent = text;
    message.classList.toggle('is-error', error);
  });
  cam.on('engine', (e) => { root.dataset.engine = e; });
  cam.on('session', (s) => liveTriangle.resize(s.window));
  cam.on('source', (src) => {
    if (src.kind === 'webcam') picture.hidden = true;
    else root.dataset.videoDone = 'false';
  });
  cam.on('countdown', (left) => { countdownEl.textContent = left > 0 ? String(left) : ''; });
  cam.on('capture', ({ active, ms }) => {
    capturing = active;
    if (ms !== undefined) root.dataset.backgroundMs = ms.toFixed(0);
    showButtons();
  });
  cam.on('background', (b) => {
    if (!b) { root.dataset.background = 'none'; return; }
    root.dataset.background = 'set';
    root.dataset.noise = String(b.noise);
    root.dataset.backgroundCount = String(b.count);
  });
  cam.on('dropped', (n) => { root.dataset.dropped = String(n); });
  cam.on('video', ({ method, frames }) => {
    root.dataset.videoMethod = method;
    root.dataset.videoFrames = String(frames);
  });
  cam.on('picture', ({ frame, width, height }) => {
    picture.hidden = false;
    if (picture.width !== width || picture.height !== height) { picture.width = width; picture.height = height; }
    pictureCtx.drawImage(frame, 0, 0, width, height);
  });
  cam.on('reset', () => { scrubbed = null; });
  cam.on('frame', ({ mask }) => {
    drawMaskOverlay(overlay, mask);
    if (scrubbed === null && !paused) drawLive();
    updateScrubRange();
  });
  cam.on('measured', ({ mask: m, index, zStarII }) => {
    const st = cam.stats;
    Object.assign(root.dataset, {
      frames: String(index + 1),
      area: String(m.area),
      cx: Number.isFinite(m.cx) ? m.cx.toFixed(2) : '',
      cy: Number.isFinite(m.cy) ? m.cy.toFixed(2) : '',
      threshold: String(m.threshold),
      zstarIi: Number.isFinite(zStarII) ? zStarII.toFixed(4) : '',
      fps: st.fps.toFixed(1),
      msWorker: st.msWorker.toFixed(2),
      msConvert: m.ms.convert.toFixed(2),
      msMask: m.ms.mask.toFixed(2),
      msGrid: m.ms.grid.toFixed(2),
      msMain: st.msMain.toFixed(2),
      msGrab: st.msGrab.toFixed(2),
      dropped: String(cam.dropped),
      source: `${m.width}x${m.height}`,
    });
    if ((index + 1) % 10 === 1) showStats(st.fps);
    if (index === 0) enableRecordingControls();
  });
  cam.on('stopped', () => { if (session()?.length) showFullPlot(); });
  cam.on('fileDone', () => {
    showStats(0);
    showFullPlot();
    root.dataset.videoDone = 'true';
  });

  showButtons();
  root.dataset.state = cam.state;
  root.dataset.background = 'none';
  root.dataset.frames = '0';

  function showStats(fps: number): void {
    const s = session();
    const r = cam.lastMask;
    if (!s || !r) return;
    const st = cam.stats;
    // The camera runs in real time and drops what the pipeline cannot take; a file never does.
    const kept = cam.realTime ? `${cam.dropped} dropped while the pipeline was behind` : 'every frame analysed';
    stats.textContent = `${s.length} frames · ${kept} · ${fps.toFixed(1)} fps · worker ${st.msWorker.toFixed(1)} ms (${cam.engine}) · page ${(st.msMain + st.msGrab).toFixed(1)} ms · ${r.width}×${r.height}`;
  }

  // ---- the live plot and the body images under the pointer
  function drawLive(): void {
    const s = session();
    if (!s) return;
    if (contrastAuto.checked) showContrast(autoContrastZHalf(s.windowView()), true);
    const shown = liveTriangle.draw(s, lut);
    if (shown.end >= 0) {
      axisStart.textContent = `${s.frame(shown.first).time.toFixed(1)} s`;
      axisEnd.textContent = `${s.frame(shown.end).time.toFixed(1)} s (frame ${shown.end})`;
    }
  }

  function showPair(i: number, j: number, z?: number, zStar?: number): void {
    const s = session();
    if (!s || i < 0 || j >= s.length) return;
    drawBodyImage(hoverI, s, i);
    drawBodyImage(hoverJ, s, j);
    const p = z === undefined || !Number.isFinite(z) || zStar === undefined || !Number.isFinite(zStar)
      ? s.windowPair(i, j) ?? pairOf(s, i, j) : { z, zStar };
    const ti = s.frame(i).time, tj = s.frame(j).time;
    hoverText.innerHTML = `frames ${i} (${ti.toFixed(2)} s) and ${j} (${tj.toFixed(2)} s)<br>` +
      `<b style="color:#f55">Z</b> ${p.z.toFixed(3)} · <b style="color:#5ff">Z*</b> ${p.zStar.toFixed(3)}`;
  }

  function pairOf(s: MaskSession, i: number, j: number): { z: number; zStar: number } {
    const z = new Float32Array(1), zs = new Float32Array(1);
    s.tile({ i0: i, i1: i + 1, j0: j, j1: j + 1 }, z, zs);
    return { z: z[0]!, zStar: zs[0]! };
  }

  live.addEventListener('pointermove', (ev) => {
    const s = session();
    if (!s) return;
    const r = live.getBoundingClientRect();
    const px = Math.floor(((ev.clientX - r.left) / r.width) * live.width);
    const py = Math.floor(((ev.clientY - r.top) / r.height) * live.height);
    const pair = windowCellAt(s.windowView(), px, py);
    if (pair) showPair(pair.i, pair.j);
  });

  // ---- scrubbing through the recording
  function updateScrubRange(): void {
    const s = session();
    if (!s) return;
    scrub.max = String(Math.max(0, s.length - 1));
    if (scrubbed === null) scrub.value = scrub.max;
  }

  function pause(): void {
    paused = true;
    pauseBtn.textContent = 'Live';
  }

  function showScrubbed(f: number): void {
    const s = session();
    if (!s || !s.length) return;
    const k = Math.max(0, Math.min(s.length - 1, f));
    scrubbed = k;
    s.showUpTo(k);
    drawLive();
    drawMaskGrid(scrubMask, s, k);
    const info = s.frame(k);
    const self = s.windowPair(k, k);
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
    const s = session();
    if (s) { s.showUpTo(s.length - 1); drawLive(); updateScrubRange(); }
  }

  scrub.addEventListener('input', () => {
    if (!paused) pause();
    showScrubbed(Number(scrub.value));
  });
  pauseBtn.addEventListener('click', () => {
    if (paused) { goLive(); return; }
    pause();
    const s = session();
    if (s && s.length) showScrubbed(s.length - 1);
  });

  function enableRecordingControls(): void {
    for (const b of [pngBtn, npyBtn, fullBtn, graphBtn, pauseBtn]) b.disabled = false;
    scrub.disabled = false;
  }

  // ---- the user's input, forwarded
  thresholdAuto.addEventListener('change', () => {
    thresholdInput.disabled = thresholdAuto.checked;
    const m = cam.lastMask;
    if (!thresholdAuto.checked && m) thresholdInput.value = String(m.threshold);
    thresholdOut.textContent = thresholdAuto.checked ? 'auto' : thresholdInput.value;
    cam.setMaskControls(controls());
  });
  thresholdInput.addEventListener('input', () => { thresholdOut.textContent = thresholdInput.value; cam.setMaskControls(controls()); });
  growInput.addEventListener('input', () => { growOut.textContent = growInput.value; cam.setMaskControls(controls()); });
  keepLargest.addEventListener('change', () => cam.setMaskControls(controls()));
  windowInput.addEventListener('input', () => {
    windowOut.textContent = windowInput.value;
    cam.setWindow(Number(windowInput.value));
    const s = session();
    if (!s) return;
    liveTriangle.resize(s.window);
    drawLive();
  });
  /** Sets the live plot's display table for Z½ (null: off) and shows it on the control. */
  function showContrast(zHalf: number | null, auto: boolean): void {
    lut = contrastLut(zHalf);
    contrastInput.value = String(zHalf === null ? 0 : Math.round(zHalf * 100));
    const shown = zHalf === null ? 'off' : `Z½ ${zHalf.toFixed(2)}`;
    contrastOut.textContent = auto ? `auto (${shown})` : shown;
  }
  contrastInput.addEventListener('input', () => {
    const v = Number(contrastInput.value);
    contrastAuto.checked = false;
    showContrast(v === 0 ? null : v / 100, false);
    drawLive();
  });
  contrastAuto.addEventListener('change', () => {
    if (!contrastAuto.checked) showContrast(Number(contrastInput.value) === 0 ? null : Number(contrastInput.value) / 100, false);
    drawLive();
  });
  bgBtn.addEventListener('click', () => { void cam.captureBackground(Number(countdownInput.value)); });
  startBtn.addEventListener('click', () => { void cam.startWebcam(); });
  stopBtn.addEventListener('click', () => cam.stopRecording());
  fileInput.addEventListener('change', () => {
    const f = fileInput.files?.[0];
    if (f) void cam.openVideo(f);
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
    void openVideoFile(f);
  });

  // ---- the whole recording in the page's triangle view
  function showFullPlot(): void {
    const s = session();
    if (!s || !s.length) return;
    if (!fullView) {
      const v = mountTriangle(fullHost, {
        title: 'Whole recording', legend: false, maxHeight: 320,
        hoverHint: 'Point at the plot: the two body images are shown under the live plot.',
      });
      v.on('hover', (h) => { if (h) showPair(h.i, h.j, h.z, h.zStar); });
      v.on('pick', ({ j }) => { scrub.value = String(j); pause(); showScrubbed(j); });
      // The frames of a hovered motion-graph state or path, lit on this plot.
      const plot = v.element.querySelector<HTMLElement>('.tri-plot');
      if (plot) {
        const overlaySpans = mountSpanOverlay(plot);
        v.on('view', ({ viewport }) => overlaySpans.setViewport(viewport, fullFrames));
        spans = overlaySpans;
      }
      fullView = v;
    }
    fullFrames = s.length;
    fullView.setSource(recordingSource(s, cam.fileName || 'camera'));
    root.dataset.fullPlot = String(s.length);
  }
  fullBtn.addEventListener('click', showFullPlot);

  // ---- exports (all in the page; nothing is uploaded)
  pngBtn.addEventListener('click', () => {
    live.toBlob((blob) => { if (blob) downloadBlob(blob, `${cam.stem}_live_ZZstar.png`); }, 'image/png');
  });
  npyBtn.addEventListener('click', () => {
    const s = session();
    if (!s || !s.length) return;
    for (const f of recordingNpy(s, cam.stem)) downloadBlob(new Blob([f.bytes as BlobPart], { type: f.type }), f.name);
  });

  // ---- the recording's motion graph (the page's graph job and graph view), and the sprite it drives
  const sprite = mountSpriteStage(graphOut.insertAdjacentElement('afterend', document.createElement('section')) as HTMLElement);
  cam.on('reset', () => sprite.clear());
  cam.on('source', () => sprite.clear());
  const graph = mountCameraGraph(graphOut, {
    analyse: deps.analyseGraph,
    stem: () => cam.stem,
    onAnalysis: (a, s) => { if (cam.lastMask) sprite.setRecording(s, a.graph, cam.lastMask); },
    onHover: (h) => {
      spans?.setSpans(h?.spans ?? null, h ? (h.kind === 'state' ? 'cells' : 'ridges') : null);
    },
    onPick: (h, k) => {
      const span = h.spans[k]!;
      const at = h.kind === 'state' ? h.frames[k] ?? span.from : span.from;
      fullView?.setSelection({ from: span.from, to: span.to });
      scrub.value = String(at);
      pause();
      showScrubbed(at);
    },
  });
  graphBtn.addEventListener('click', () => {
    graphBtn.disabled = true;
    void graph.read(session()).finally(() => { graphBtn.disabled = false; });
  });

  return {
    element: root,
    get session() { return cam.session; },
    pipeline: cam,
    openVideo: openVideoFile,
    stop: () => { cam.stop(); gestures?.stop(); },
    destroy() {
      cam.destroy();
      gestures?.destroy();
      graph.destroy();
      sprite.destroy();
      spans?.destroy();
      fullView?.destroy();
      root.remove();
    },
  };
}
