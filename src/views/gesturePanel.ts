/**
 * The camera panel's Gestures mode (chapter 5, docs/gestures.md §15): the view of the live
 * gesture reader (src/app/gestures.ts). It draws what the reader reports — the picture with the
 * face box, each forearm's ellipse, α⃗ and η⃗; what the frame shows (no face, two faces…); the
 * symbol being held; the letter strip of the text spelled; the live Z/Z* triangle of the
 * gesture states and their motion graph — and forwards the user's input. It computes nothing.
 *
 * The root (data-testid="gesture-panel") carries what the reader measures as data attributes,
 * for tests and devtools: data-state, data-ready (templates rendered), data-frames (frames
 * read), data-states (frames with a state Ψ), data-status (the last frame's: ok, no-face,
 * no-skin, no-arms), data-faces, data-face (x,y,w,h of the face used), data-symbol (held now),
 * data-text, data-fps, data-dropped, data-ms-face/-skin/-blobs/-particles/-recogniser/-convert
 * /-worker/-page, data-source (w×h), data-video-done.
 *
 * Nothing leaves the machine: the frames go to the page's own worker.
 */
import { LiveGestures, type GestureLiveState } from '../app/gestures';
import type { GestureFrameReply } from '../gestures/messages';
import { GESTURE_GRAPH_LEVELS } from '../gestures/recording';
import type { SemaphoreEvent } from '../gestures/recogniser';
import type { SemaphoreSymbol } from '../gestures/semaphore';
import { windowCellAt } from '../camera/raster';
import { maskThresholds } from '../camera/graph';
import { contrastLut } from '../similarity/colour';
import { LiveTriangle } from './cameraDraw';
import { mountCameraGraph, type AnalyseGraph } from './cameraGraph';
import { drawGestureOverlay } from './gestureDraw';

export interface GesturePanelDeps {
  /** The gesture session's motion graph, run by the page's graph job (in the graph worker). */
  analyseGraph: AnalyseGraph;
}

export interface GesturePanel {
  readonly element: HTMLElement;
  readonly reader: LiveGestures;
  /** Reads a video file frame by frame. */
  openVideo(file: File): Promise<void>;
  /** Stops the source (the text and the states stay). */
  stop(): void;
  destroy(): void;
}

let styled = false;
function injectStyle(): void {
  if (styled) return;
  styled = true;
  const s = document.createElement('style');
  s.id = 'gesture-panel-style';
  s.textContent = `
.gest { display: flex; flex-direction: column; gap: .5rem; }
.gest-status { margin: 0; min-height: 1.2em; font-weight: 600; }
.gest-status.is-waiting { color: #e9a23b; }
.gest-strip { display: flex; flex-wrap: wrap; gap: .5rem; align-items: center; }
.gest-letters { font: 600 1.6rem/1.2 ui-monospace, monospace; letter-spacing: .15em; min-width: 8ch; min-height: 1.3em; padding: .2rem .5rem;
  border: 1px solid #666; border-radius: 4px; user-select: text; -webkit-user-select: text; cursor: text; margin: 0; }
.gest-letters:focus-visible { outline: 2px solid #0bf; outline-offset: 2px; }
.gest-symbols { display: flex; flex-wrap: wrap; gap: .25rem; list-style: none; margin: 0; padding: 0; font-size: .9em; }
.gest-symbols li { padding: 0 .35rem; border: 1px solid #555; border-radius: 3px; }
.gest-symbols li.is-mirrored { border-style: dashed; color: #e9a23b; }
.gest-reading { margin: 0; font-variant-numeric: tabular-nums; }
.gest .cam-live canvas { max-width: 480px; }
`;
  document.head.appendChild(s);
}

/** How a symbol reads in the strip of symbols. */
function symbolText(s: SemaphoreSymbol): string {
  return s === 'numerals' ? '#' : s === 'cancel' ? '⌫' : s === 'rest' ? '·' : s;
}

function symbolName(s: SemaphoreSymbol): string {
  return s === 'numerals' ? 'numerals' : s === 'cancel' ? 'cancel' : s === 'rest' ? 'rest' : `letter ${s}`;
}

export function mountGesturePanel(container: HTMLElement, deps: GesturePanelDeps): GesturePanel {
  injectStyle();
  const root = document.createElement('div');
  root.className = 'gest';
  root.dataset.testid = 'gesture-panel';
  root.innerHTML = `
    <p class="muted" style="margin:0">Flag semaphore with your forearms (chapter 5): face the camera, forearms bare, and hold each letter a moment.
      The face is found first; skin is learnt from it; the two forearms become particles whose moments give the pose state.</p>
    <div class="cam-row cam-sources">
      <button type="button" data-testid="gesture-start">Enable webcam</button>
      <button type="button" data-testid="gesture-stop" hidden>Stop</button>
      <label class="cam-file"><span>Open video…</span>
        <input type="file" accept="video/mp4,video/webm,video/ogg,video/quicktime,.mp4,.webm,.ogv,.mov" data-testid="gesture-video-file"></label>
    </div>
    <p class="cam-message" role="status" aria-live="polite" data-testid="gesture-message">
      Turn on the webcam (or open a video) to read gestures.
    </p>
    <p class="gest-status" data-testid="gesture-status"></p>
    <div class="cam-views">
      <div class="cam-stage">
        <video muted playsinline data-testid="gesture-video"></video>
        <canvas data-testid="gesture-picture" hidden></canvas>
        <canvas data-testid="gesture-overlay" aria-hidden="true"></canvas>
      </div>
      <div class="cam-live">
        <p class="gest-reading" data-testid="gesture-reading" aria-live="off">No reading yet.</p>
        <div class="gest-strip" role="group" aria-label="Letter strip">
          <span id="gesture-letters-label">Text spelled:</span>
          <p class="gest-letters" data-testid="gesture-letters" role="textbox" aria-readonly="true" aria-labelledby="gesture-letters-label" tabindex="0"></p>
          <button type="button" data-testid="gesture-copy" disabled>Copy</button>
          <button type="button" data-testid="gesture-clear">Clear</button>
        </div>
        <ol class="gest-symbols" data-testid="gesture-symbols" aria-label="Symbols read, in order (mirrored ones dashed: nearest by Z*, not spelled)"></ol>
        <div class="cam-row cam-controls">
          <label title="Gesture states in the live plot">window
            <input type="range" min="30" max="900" step="10" value="150" data-testid="gesture-window">
            <output data-testid="gesture-window-value">150</output></label>
        </div>
        <canvas data-testid="gesture-live-plot" aria-label="Live Z/Z* plot of the gesture states in the rolling window" role="img"></canvas>
        <div class="cam-axis"><span data-testid="gesture-axis-start"></span><span>time →</span><span data-testid="gesture-axis-end"></span></div>
        <p class="cam-hover" data-testid="gesture-hover">Point at the plot: Z and Z* of the two gesture states.</p>
      </div>
    </div>
    <div class="cam-row">
      <button type="button" data-testid="gesture-graph" disabled title="Motifs and the motion graph of the gesture states (chapter 3 read on gestures)">Motion graph</button>
      <span class="cam-stats" data-testid="gesture-stats"></span>
    </div>
    <div class="cam-graph" data-testid="gesture-graph-result" aria-live="polite"></div>`;
  container.appendChild(root);

  const $ = <T extends Element>(id: string) => root.querySelector<T>(`[data-testid="${id}"]`)!;
  const startBtn = $<HTMLButtonElement>('gesture-start');
  const stopBtn = $<HTMLButtonElement>('gesture-stop');
  const fileInput = $<HTMLInputElement>('gesture-video-file');
  const message = $<HTMLParagraphElement>('gesture-message');
  const status = $<HTMLParagraphElement>('gesture-status');
  const video = $<HTMLVideoElement>('gesture-video');
  const picture = $<HTMLCanvasElement>('gesture-picture');
  const overlay = $<HTMLCanvasElement>('gesture-overlay');
  const reading = $<HTMLParagraphElement>('gesture-reading');
  const letters = $<HTMLParagraphElement>('gesture-letters');
  const symbols = $<HTMLOListElement>('gesture-symbols');
  const copyBtn = $<HTMLButtonElement>('gesture-copy');
  const clearBtn = $<HTMLButtonElement>('gesture-clear');
  const windowInput = $<HTMLInputElement>('gesture-window');
  const windowOut = $<HTMLOutputElement>('gesture-window-value');
  const live = $<HTMLCanvasElement>('gesture-live-plot');
  const axisStart = $<HTMLSpanElement>('gesture-axis-start');
  const axisEnd = $<HTMLSpanElement>('gesture-axis-end');
  const hover = $<HTMLParagraphElement>('gesture-hover');
  const graphBtn = $<HTMLButtonElement>('gesture-graph');
  const stats = $<HTMLSpanElement>('gesture-stats');

  const reader = new LiveGestures({ video });
  const rec = reader.recording;
  const liveTriangle = new LiveTriangle(live);
  liveTriangle.resize(rec.window);
  const lut = contrastLut(null);
  const pictureCtx = picture.getContext('2d')!;
  let text = '';
  let lastStatus = '';

  function showButtons(): void {
    startBtn.hidden = reader.state === 'live';
    stopBtn.hidden = !reader.running;
  }

  reader.on('state', (s: GestureLiveState) => { root.dataset.state = s; showButtons(); });
  reader.on('message', ({ text: t, error }) => {
    message.textContent = t;
    message.classList.toggle('is-error', error);
  });
  reader.on('ready', (r) => {
    root.dataset.ready = 'true';
    root.dataset.source = `${r.width}x${r.height}`;
    root.dataset.msStart = r.ms.toFixed(0);
  });
  reader.on('picture', ({ frame, width, height }) => {
    picture.hidden = false;
    if (picture.width !== width || picture.height !== height) { picture.width = width; picture.height = height; }
    pictureCtx.drawImage(frame, 0, 0, width, height);
  });
  reader.on('dropped', (n) => { root.dataset.dropped = String(n); });
  reader.on('reading', ({ reply }) => showReading(reply));
  reader.on('text', ({ text: t, events }) => showText(t, events));
  reader.on('reset', () => { drawLive(); });
  reader.on('fileDone', () => { root.dataset.videoDone = 'true'; showStats(); });

  function showReading(r: GestureFrameReply): void {
    const f = r.frame;
    drawGestureOverlay(overlay, f.width, f.height, r.overlay);
    // The frame's own sentence: what was found, or why the particles wait.
    const said = f.status === 'ok' ? `${f.message}` : `${f.message}.`;
    if (said !== lastStatus) {
      lastStatus = said;
      status.textContent = said;
      status.classList.toggle('is-waiting', f.status !== 'ok');
    }
    const h = r.reading.holding;
    const rd = r.reading.reading;
    if (h && rd) {
      const what = h.mirrored ? `${symbolName(h.symbol)} seen mirrored (nearest by Z*)` : symbolName(h.symbol);
      reading.textContent = `Holding ${what} · ${h.mirrored ? 'Z*' : 'Z'} ${rd.z.toFixed(3)} · ${Math.round(100 * h.progress)} % of the hold`;
    } else {
      reading.textContent = f.status === 'ok' ? 'No sign: the pose is near no template.' : 'No reading: the particles wait.';
    }
    const ms = r.ms;
    const st = reader.stats;
    Object.assign(root.dataset, {
      frames: String(st.frames + 1),
      states: String(rec.length),
      status: f.status,
      faces: String(f.faces.length),
      face: f.face ? `${f.face.x},${f.face.y},${f.face.width},${f.face.height}` : '',
      symbol: h ? `${h.symbol}${h.mirrored ? '*' : ''}` : '',
      msFace: ms.face.toFixed(2), msSkin: ms.skin.toFixed(2), msBlobs: ms.blobs.toFixed(2),
      msParticles: ms.particles.toFixed(2), msRecogniser: ms.recogniser.toFixed(2), msConvert: ms.convert.toFixed(2),
      msWorker: st.ms.total.toFixed(2), msPage: st.msPage.toFixed(2), fps: st.fps.toFixed(1),
      dropped: String(reader.dropped),
    });
    if (rec.length > 0) {
      drawLive();
      if (rec.length >= 4) graphBtn.disabled = false;
    }
    if ((st.frames + 1) % 10 === 1) showStats();
  }

  function showText(t: string, events: readonly SemaphoreEvent[]): void {
    text = t;
    letters.textContent = t;
    root.dataset.text = t;
    copyBtn.disabled = t.length === 0;
    symbols.replaceChildren(...events.map((e) => {
      const li = document.createElement('li');
      li.textContent = symbolText(e.symbol);
      li.title = e.mirrored ? `${symbolName(e.symbol)}, seen mirrored (nearest by Z*, ${e.z.toFixed(3)}): not spelled` : `${symbolName(e.symbol)} (Z ${e.z.toFixed(3)})`;
      li.setAttribute('aria-label', e.mirrored ? `${symbolName(e.symbol)}, mirrored` : symbolName(e.symbol));
      if (e.mirrored) li.classList.add('is-mirrored');
      li.dataset.symbol = e.symbol;
      li.dataset.mirrored = String(e.mirrored);
      return li;
    }));
  }

  function showStats(): void {
    const st = reader.stats;
    const ms = st.ms;
    const kept = reader.realTime ? `${reader.dropped} dropped while the reader was behind` : 'every frame read';
    stats.textContent = `${st.frames} frames · ${kept} · ${st.fps.toFixed(1)} fps · worker ${ms.total.toFixed(1)} ms ` +
      `(face ${ms.face.toFixed(1)}, skin ${ms.skin.toFixed(1)}, blobs ${ms.blobs.toFixed(1)}, particles ${ms.particles.toFixed(2)}, recogniser ${ms.recogniser.toFixed(2)})` +
      ` · page ${st.msPage.toFixed(1)} ms`;
  }

  function drawLive(): void {
    const shown = liveTriangle.draw(rec, lut);
    if (shown.end >= 0) {
      axisStart.textContent = `${rec.time(shown.first).toFixed(1)} s`;
      axisEnd.textContent = `${rec.time(shown.end).toFixed(1)} s (state ${shown.end})`;
    } else {
      axisStart.textContent = '';
      axisEnd.textContent = '';
    }
  }

  live.addEventListener('pointermove', (ev) => {
    const r = live.getBoundingClientRect();
    const px = Math.floor(((ev.clientX - r.left) / r.width) * live.width);
    const py = Math.floor(((ev.clientY - r.top) / r.height) * live.height);
    const pair = windowCellAt(rec.windowView(), px, py);
    if (!pair) return;
    const p = rec.pair(pair.i, pair.j);
    hover.textContent = `states ${pair.i} (${rec.time(pair.i).toFixed(2)} s) and ${pair.j} (${rec.time(pair.j).toFixed(2)} s): Z ${p.z.toFixed(3)} · Z* ${p.zStar.toFixed(3)}`;
  });
  windowInput.addEventListener('input', () => {
    windowOut.textContent = windowInput.value;
    rec.setWindow(Number(windowInput.value));
    liveTriangle.resize(rec.window);
    drawLive();
  });

  copyBtn.addEventListener('click', () => {
    const done = () => { message.textContent = `Copied “${text}”.`; message.classList.remove('is-error'); };
    // The clipboard API needs a secure context and permission; selecting the strip's text is the fallback.
    const selectStrip = () => {
      const range = document.createRange();
      range.selectNodeContents(letters);
      const sel = window.getSelection();
      sel?.removeAllRanges();
      sel?.addRange(range);
      if (document.execCommand('copy')) done();
      else message.textContent = 'The text is selected: press Ctrl+C (⌘C) to copy it.';
    };
    if (navigator.clipboard?.writeText) navigator.clipboard.writeText(text).then(done, selectStrip);
    else selectStrip();
  });
  clearBtn.addEventListener('click', () => reader.clear());
  startBtn.addEventListener('click', () => { void reader.startWebcam(); });
  stopBtn.addEventListener('click', () => reader.stopReading());
  fileInput.addEventListener('change', () => {
    const f = fileInput.files?.[0];
    if (f) { picture.hidden = true; root.dataset.videoDone = 'false'; void reader.openVideo(f); }
    fileInput.value = '';
  });
  reader.on('state', (s) => { if (s === 'live') picture.hidden = true; });

  // ---- the gesture session's motion graph (the page's graph job and graph view)
  const graph = mountCameraGraph($('gesture-graph-result'), {
    analyse: deps.analyseGraph,
    stem: () => (reader.fileName ? reader.fileName.replace(/\.[^.]+$/, '') : 'camera') + '_gestures',
    thresholds: maskThresholds(GESTURE_GRAPH_LEVELS),
  });
  graphBtn.addEventListener('click', () => {
    graphBtn.disabled = true;
    void graph.read(rec).finally(() => { graphBtn.disabled = false; });
  });

  showButtons();
  root.dataset.state = reader.state;
  root.dataset.frames = '0';
  root.dataset.text = '';

  return {
    element: root,
    reader,
    openVideo: (file) => reader.openVideo(file),
    stop: () => reader.stop(),
    destroy() {
      reader.destroy();
      graph.destroy();
      root.remove();
    },
  };
}
