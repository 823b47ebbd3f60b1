/**
 * Boots the page: mounts the views, wires them to the store, reads dropped or opened files
 * through the parse worker, and starts with a synthetic demo.
 */
import './views/page.css';
import { store, currentClip } from './app/store';
import type { LoadedClip } from './app/clipData';
import { ParseJobs } from './app/jobs';
import { planFiles } from './app/pairing';
import { clipSource, getPool, releaseClip } from './app/similarity';
import { startPlayback } from './app/playback';
import { InputError } from './mocap/errors';
import { SYNTH_MOTIONS } from './mocap/synth';
import { mountTriangle } from './views/triangle';
import { mountSpeedTrack } from './views/speedTrack';
import { mountFigure, SIDE_COLOURS } from './views/figure';
import { mountTimeline } from './views/timeline';
import { mountClipList, mountGallery } from './views/library';
import { mountCameraPanel } from './views/cameraPanel';
import { GraphJob, type GraphJobUpdate, type GraphResult } from './app/graphJob';
import type { Highlights } from './app/store';
import { DEFAULT_THRESHOLDS, motifsToCsv, toDot, toGraphML, toNodeLink, type GraphThresholds } from './graph/index';
import { motifWords, mountGraphView, mountMotifBand, mountSpanOverlay, type GraphFrames } from './views/graphView';
import { PLOT_MARGIN } from './views/triangle';
import { downloadBlob } from './views/download';

const $ = <T extends HTMLElement>(sel: string) => document.querySelector<T>(sel)!;

const statusEl = $<HTMLParagraphElement>('[data-testid="status"]');
const notesEl = $<HTMLParagraphElement>('[data-testid="notes"]');
const progressEl = $<HTMLProgressElement>('[data-testid="progress"]');
const errorsEl = $<HTMLUListElement>('[data-testid="errors"]');
const fileInput = $<HTMLInputElement>('[data-testid="open-files"]');

// ---- views
const plotHost = $('#plot-host');
const triangle = mountTriangle(plotHost);
const speed = mountSpeedTrack(plotHost);
const timeline = mountTimeline(plotHost, {
  seek: (f) => store.set({ cursor: clampFrame(f), playing: false }),
  togglePlay: () => store.set({ playing: !store.state.playing }),
  step: (d) => store.set({ cursor: clampFrame(store.state.cursor + d), playing: false }),
  setSpeed: (rate) => store.set({ speed: rate }),
});
const figure = mountFigure($('#figure-host'));
const clipList = mountClipList($('#clips-host'), {
  select: (id) => store.set({ currentId: id, cursor: 0, hover: null, selection: null }),
  remove: removeClip,
});
// The camera panel (chapter 4) draws its recordings through the same triangle view.
const camera = mountCameraPanel($('#camera-panel'), { mountTriangle, analyseGraph: async (input, t) => (await import('./graph/index')).analyzeMotion(input, t) /* STAND-IN on the main thread: replace with (i, t, s) => graphJob.analyse(i, t, s) at merge */ });
const gallery = mountGallery($('#gallery-host'), SYNTH_MOTIONS, (name) => void openDemo(name));
$('#side-legend').innerHTML = `<span><i style="background:${SIDE_COLOURS.left}"></i>left</span>` +
  `<span><i style="background:${SIDE_COLOURS.right}"></i>right</span>` +
  `<span><i style="background:${SIDE_COLOURS.axial}"></i>axial</span>`;

for (const box of document.querySelectorAll<HTMLInputElement>('[data-figure-option]')) {
  const apply = () => figure.setOptions({ [box.dataset.figureOption!]: box.checked });
  box.addEventListener('change', apply);
  apply();
}

function clampFrame(f: number): number {
  const c = currentClip();
  return c ? Math.max(0, Math.min(c.nFrames - 1, Math.round(f))) : 0;
}

// ---- status line
let reading: { file: string; fraction: number } | null = null;
let plotState = '';
let notes: string[] = [];
let loadStart: number | null = null;

function renderStatus(): void {
  const c = currentClip();
  let text: string;
  if (reading) text = `Reading ${reading.file}… ${Math.round(reading.fraction * 100)}%`;
  else if (c) text = `${c.name} — ${c.nFrames} frames at ${c.fps} fps — ${plotState || 'Z/Z* waiting'}`;
  else text = 'Nothing loaded yet';
  if (statusEl.textContent !== text) statusEl.textContent = text;
  progressEl.hidden = !reading;
  if (reading) progressEl.value = reading.fraction;
  const noteText = [...(c?.notes ?? []), ...notes].join(' · ');
  notesEl.textContent = noteText;
  notesEl.hidden = noteText === '';
}

function showError(file: string, line: number, problem: string): void {
  const li = document.createElement('li');
  li.innerHTML = '<span class="msg"></span><button type="button" class="dismiss" aria-label="Dismiss">×</button>';
  li.querySelector('.msg')!.textContent = `${file}${line > 0 ? `:${line}` : ''}: ${problem}`;
  li.querySelector('button')!.addEventListener('click', () => { li.remove(); errorsEl.hidden = errorsEl.childElementCount === 0; });
  errorsEl.appendChild(li);
  errorsEl.hidden = false;
}

function reportFailure(err: unknown, fallbackFile: string): void {
  if (err instanceof InputError) showError(err.file, err.line, err.problem);
  else showError(fallbackFile, 0, err instanceof Error ? err.message : String(err));
}

// ---- clips
let nextClip = 1;
const knownSkeletons: File[] = [];
let waitingAmcs: File[] = [];
const jobs = new ParseJobs((file, fraction) => { reading = { file, fraction }; renderStatus(); });

function addClip(parsed: Omit<LoadedClip, 'id'>, show: boolean): LoadedClip {
  const clip: LoadedClip = { ...parsed, id: `clip${nextClip++}` };
  const patch: Partial<typeof store.state> = { clips: [...store.state.clips, clip] };
  if (show) Object.assign(patch, { currentId: clip.id, cursor: 0, hover: null, selection: null, playing: false });
  store.set(patch);
  return clip;
}

function removeClip(id: string): void {
  const s = store.state;
  const clip = s.clips.find((c) => c.id === id);
  if (!clip) return;
  releaseClip(clip);
  const clips = s.clips.filter((c) => c.id !== id);
  store.set({ clips, ...(s.currentId === id ? { currentId: clips[clips.length - 1]?.id ?? null, cursor: 0, hover: null, playing: false } : {}) });
}

async function openDemo(name: string): Promise<void> {
  const existing = store.state.clips.find((c) => c.origin === 'synth' && c.synth?.name === name);
  if (existing) { store.set({ currentId: existing.id, cursor: 0, hover: null, selection: null }); return; }
  reading = { file: `synthetic ${name}`, fraction: 0 };
  renderStatus();
  try {
    loadStart = performance.now();
    addClip(await jobs.clip({ type: 'synth', name }), true);
  } catch (err) {
    reportFailure(err, name);
  } finally {
    reading = null;
    renderStatus();
  }
}

async function openFiles(files: File[]): Promise<void> {
  if (files.length === 0) return;
  performance.mark('pp:files-chosen');
  loadStart = performance.now();
  const plan = planFiles(files, knownSkeletons, waitingAmcs);
  knownSkeletons.push(...plan.skeletons);
  waitingAmcs = plan.waiting;
  notes = plan.notes;
  renderStatus();
  // A skeleton opened on its own is checked now, so a bad one is reported at once.
  const used = new Set(plan.jobs.flatMap((j) => (j.kind === 'amc' ? [j.asf] : [])));
  for (const asf of plan.skeletons.filter((f) => !used.has(f))) {
    try {
      const sk = await jobs.skeleton(asf);
      if (waitingAmcs.length === 0 && plan.jobs.length === 0) notes = [...notes, `${sk.file}: skeleton with ${sk.bones} bones; open its .amc files`];
    } catch (err) {
      knownSkeletons.splice(knownSkeletons.indexOf(asf), 1);
      reportFailure(err, asf.name);
    }
  }
  let shown = false;
  for (const job of plan.jobs) {
    const name = job.kind === 'amc' ? job.amc.name : job.file.name;
    reading = { file: name, fraction: 0 };
    renderStatus();
    try {
      const parsed = await jobs.clip(job.kind === 'amc' ? { type: 'amc', asf: job.asf, amc: job.amc } : { type: 'bvh', file: job.file });
      addClip(parsed, !shown);
      shown = true;
    } catch (err) {
      reportFailure(err, name);
      if (job.kind === 'amc' && err instanceof InputError && err.file === job.asf.name) {
        const k = knownSkeletons.indexOf(job.asf);
        if (k >= 0) knownSkeletons.splice(k, 1);
      }
    }
  }
  reading = null;
  renderStatus();
}

fileInput.addEventListener('change', () => {
  const files = [...(fileInput.files ?? [])];
  fileInput.value = '';
  void openFiles(files);
});
$('#open-button').addEventListener('click', () => fileInput.click());

// Drop anywhere on the page.
const overlay = $('#drop-overlay');
let dragDepth = 0;
const hasFiles = (ev: DragEvent) => [...(ev.dataTransfer?.types ?? [])].includes('Files');
window.addEventListener('dragenter', (ev) => { if (!hasFiles(ev)) return; ev.preventDefault(); dragDepth++; overlay.hidden = false; });
window.addEventListener('dragover', (ev) => { if (!hasFiles(ev)) return; ev.preventDefault(); ev.dataTransfer!.dropEffect = 'copy'; });
window.addEventListener('dragleave', () => { dragDepth = Math.max(0, dragDepth - 1); if (dragDepth === 0) overlay.hidden = true; });
const isVideo = (f: File) => f.type.startsWith('video/') || /\.(mp4|webm|mov|mkv|ogv|m4v)$/i.test(f.name);
window.addEventListener('drop', (ev) => {
  dragDepth = 0;
  overlay.hidden = true;
  // The camera panel's own drop zone may have taken it already.
  if (!hasFiles(ev) || ev.defaultPrevented) return;
  ev.preventDefault();
  const files = [...(ev.dataTransfer?.files ?? [])];
  const video = files.find(isVideo);
  if (video) void camera.openVideo(video);
  void openFiles(files.filter((f) => !isVideo(f)));
});

// ---- the store drives every view
let shownClip: LoadedClip | null = null;
store.subscribe((s, prev) => {
  const clip = currentClip(s);
  if (clip !== shownClip) {
    shownClip = clip;
    plotState = clip ? 'computing Z/Z*' : '';
    triangle.setSource(clip ? clipSource(clip) : null);
    speed.setData(clip ? clip.speed : null);
    figure.setClip(clip);
    timeline.setClip(clip?.nFrames ?? 0, clip?.fps ?? 120);
    gallery.setActive(clip?.origin === 'synth' ? clip.synth!.name : null);
    gallery.setDownloads(clip?.synth ?? null);
    triangle.setCursor(s.cursor);
    speed.setCursor(s.cursor);
    document.title = clip ? `${clip.name} — Performance Physics` : 'Performance Physics';
  }
  if (s.clips !== prev.clips || s.currentId !== prev.currentId) clipList.update(s.clips, s.currentId);
  if (s.cursor !== prev.cursor || clip !== currentClip(prev)) {
    triangle.setCursor(s.cursor);
    speed.setCursor(s.cursor);
    timeline.setCursor(s.cursor);
  }
  if (s.hover !== prev.hover) speed.setHover(s.hover);
  if (s.hover !== prev.hover || s.cursor !== prev.cursor) {
    figure.setFrame(s.hover ? s.hover.i : s.cursor);
    figure.setGhost(s.hover ? s.hover.j : null);
  }
  if (s.selection !== prev.selection) triangle.setSelection(s.selection);
  if (s.playing !== prev.playing) timeline.setPlaying(s.playing);
  if (s.speed !== prev.speed) timeline.setSpeed(s.speed);
  renderStatus();
});

triangle.on('hover', (h) => {
  const cur = store.state.hover;
  if (h === null ? cur === null : cur !== null && cur.i === h.i && cur.j === h.j) return;
  store.set({ hover: h ? { i: h.i, j: h.j } : null });
});
triangle.on('pick', ({ i }) => store.set({ cursor: clampFrame(i), playing: false }));
triangle.on('view', ({ from, to, viewport }) => {
  speed.setView(viewport);
  store.set({ view: { from, to } });
});
triangle.on('progress', (f) => { plotState = `computing Z/Z* ${Math.round(f * 100)}%`; renderStatus(); });
triangle.on('ready', ({ ms }) => {
  plotState = 'Z/Z* ready';
  if (loadStart !== null) {
    const total = performance.now() - loadStart;
    document.body.dataset.loadToPlotMs = total.toFixed(0);
    document.body.dataset.plotMs = ms.toFixed(0);
    loadStart = null;
  }
  renderStatus();
});
triangle.on('error', (err) => {
  const c = currentClip();
  plotState = 'Z/Z* failed';
  showError(c?.name ?? 'plot', 0, `computing Z/Z*: ${err.message}`);
  renderStatus();
});
speed.onPick((f) => store.set({ cursor: clampFrame(f), playing: false }));

// ---- motion graph (issue 4): the graph beside the plot, motifs along its time axis
const graphPanel = $('#graph-panel');
const graphStatusEl = $('[data-testid="graph-status"]');
let graphResult: GraphResult | null = null;
/** When the current clip's plot became ready, until its graph is shown (for the measurement). */
let plotReadyAt: number | null = null;

const graphJob = new GraphJob(onGraphUpdate, DEFAULT_THRESHOLDS);
const graphView = mountGraphView($('#graph-host'), {
  thresholds: { ...DEFAULT_THRESHOLDS },
  svgButton: false,
  onHover: (f) => store.set({ highlights: f ? graphHighlights(f) : null }),
  onPlay: playGraphItem,
  onThresholds: (t: GraphThresholds) => graphJob.setThresholds(t),
});
const bandHost = document.createElement('div');
bandHost.className = 'motif-band-host';
triangle.element.insertAdjacentElement('afterend', bandHost);
const band = mountMotifBand(bandHost, {
  onHover: (m) => store.set({ highlights: m && graphResult ? { kind: 'span', spans: [{ from: m.from - graphResult.base, to: m.to - graphResult.base + 1 }] } : null }),
  onClick: (m) => {
    if (!graphResult) return;
    const from = clampFrame(m.from - graphResult.base);
    store.set({ cursor: from, playing: false, selection: { from, to: clampFrame(m.to - graphResult.base) + 1 } });
  },
});
const spanOverlay = mountSpanOverlay(triangle.element.querySelector<HTMLElement>('.tri-plot')!);

triangle.on('view', ({ viewport }) => {
  spanOverlay.setViewport(viewport, currentClip()?.nFrames ?? 0);
  band.setAxis({ x0: viewport.x0, k: viewport.k, left: PLOT_MARGIN.left, width: viewport.width });
});
// The graph is read once the overview is complete, so it never delays the first picture.
triangle.on('ready', () => {
  const c = currentClip();
  if (!c || graphJob.clip === c) return;
  plotReadyAt = performance.now();
  graphJob.run(c);
});

function setGraphStatus(text: string, state: 'waiting' | 'busy' | 'done' | 'error'): void {
  if (graphStatusEl.textContent !== text) graphStatusEl.textContent = text;
  graphPanel.dataset.state = state;
  graphStatusEl.classList.toggle('is-error', state === 'error');
}

function onGraphUpdate(u: GraphJobUpdate): void {
  const clip = u.kind === 'done' ? u.result.clip : u.clip;
  if (clip !== currentClip()) return;
  if (u.kind === 'reading') setGraphStatus(`Reading motion graph… ${Math.round(u.fraction * 100)} %`, 'busy');
  else if (u.kind === 'analysing') setGraphStatus(graphResult ? 'Analysing again…' : 'Reading motion graph… analysing', 'busy');
  else if (u.kind === 'error') setGraphStatus(`Motion graph failed: ${u.message}`, 'error');
  else showGraph(u.result);
}

function showGraph(r: GraphResult): void {
  graphResult = r;
  graphPlays.clear();
  const a = r.analysis;
  graphView.setAnalysis(a);
  graphView.setCursor(store.state.cursor + r.base);
  band.setMotifs(a.motifs, r.base);
  band.setCursor(store.state.cursor);
  const c = a.classification;
  const what = c.labels.length ? c.labels.map(motifWords).join(' + ') : 'no dominant motif';
  const states = a.graph.nodes.length;
  const paths = a.graph.edges.length;
  setGraphStatus(`${what[0]!.toUpperCase()}${what.slice(1)}${c.period_s ? `, period ${c.period_s.toFixed(2)} s` : ''}` +
    ` · ${states} state${states === 1 ? '' : 's'}, ${paths} path${paths === 1 ? '' : 's'} · ${a.motifs.length} motif${a.motifs.length === 1 ? '' : 's'}` +
    ` · symmetric ${Math.round(100 * c.symmetricFraction)} %`, 'done');
  graphPanel.dataset.classification = c.labels.join(' ');
  graphPanel.dataset.clip = r.clip.name;
  for (const b of graphPanel.querySelectorAll<HTMLButtonElement>('[data-export]')) b.disabled = false;
  if (!r.cached && plotReadyAt !== null) {
    const t0 = plotReadyAt;
    plotReadyAt = null;
    // Measured when the drawing is on screen: the frame after setAnalysis.
    requestAnimationFrame(() => {
      document.body.dataset.plotToGraphMs = (performance.now() - t0).toFixed(0);
      document.body.dataset.graphReadMs = r.readMs.toFixed(0);
      document.body.dataset.graphAnalyseMs = r.analyseMs.toFixed(0);
    });
  }
}

function clearGraph(clip: LoadedClip | null): void {
  graphResult = null;
  graphView.setAnalysis(null);
  graphView.setCursor(null);
  band.setMotifs([]);
  delete graphPanel.dataset.classification;
  delete graphPanel.dataset.clip;
  for (const b of graphPanel.querySelectorAll<HTMLButtonElement>('[data-export]')) b.disabled = true;
  setGraphStatus(clip ? 'Motion graph: waiting for the plot' : 'Motion graph: no clip', 'waiting');
}

/** A hovered state's visits or path's traversals as page frames [from, to). */
function graphHighlights(f: GraphFrames): Highlights | null {
  if (!graphResult || f.spans.length === 0) return null;
  const b = graphResult.base;
  return { kind: f.kind === 'node' ? 'state' : 'path', spans: f.spans.map((s) => ({ from: s.from - b, to: s.to - b + 1, backward: s.backward })) };
}

// Clicking a state or path plays its visits or traversals one after another, a click each.
const graphPlays = new Map<string, number>();
/** The span being played, page frames [from, to): playback stops at its end. */
let playSpan: { from: number; to: number } | null = null;

function playGraphItem(f: GraphFrames): void {
  const c = currentClip();
  if (!graphResult || !c || f.spans.length === 0) return;
  const k = (graphPlays.get(f.id) ?? 0) % f.spans.length;
  graphPlays.set(f.id, k + 1);
  const s = f.spans[k]!;
  const from = clampFrame(s.from - graphResult.base);
  const to = clampFrame(s.to - graphResult.base) + 1;
  if (f.kind === 'node' && to - from < 0.15 * c.fps) {
    // A passing visit is a pose: show it.
    const at = clampFrame((f.frames[k] ?? s.from) - graphResult.base);
    playSpan = null;
    store.set({ cursor: at, playing: false, selection: { from, to } });
    return;
  }
  playSpan = { from, to };
  store.set({ cursor: from, selection: { from, to }, playing: true });
}

let graphClip: LoadedClip | null = null;
store.subscribe((s, prev) => {
  const clip = currentClip(s);
  if (clip !== graphClip) {
    graphClip = clip;
    graphJob.cancel();
    playSpan = null;
    plotReadyAt = null;
    const hit = clip ? graphJob.cached(clip) : null;
    if (hit) showGraph(hit); else clearGraph(clip);
    if (s.highlights) queueMicrotask(() => store.set({ highlights: null }));
  }
  if (s.highlights !== prev.highlights) {
    const h = s.highlights;
    spanOverlay.setSpans(h?.spans ?? null, h?.kind === 'state' ? 'cells' : h?.kind === 'path' ? 'ridges' : null);
    band.setHighlights(h?.spans ?? null);
  }
  if (s.cursor !== prev.cursor || clip !== currentClip(prev)) {
    graphView.setCursor(graphResult ? s.cursor + graphResult.base : null);
    band.setCursor(s.cursor);
  }
  // (The first playback tick can step back a frame or two: its clock starts a little late.)
  if (playSpan && (!s.playing || s.cursor < playSpan.from - 0.05 * (clip?.fps ?? 120))) playSpan = null;
  else if (playSpan && s.cursor >= playSpan.to - 1) {
    const end = playSpan.to - 1;
    playSpan = null;
    store.set({ playing: false, cursor: end });
  }
});

graphPanel.querySelector('.graph-exports')!.addEventListener('click', (ev) => {
  const kind = (ev.target as HTMLElement).closest<HTMLButtonElement>('button[data-export]')?.dataset.export;
  if (!kind || !graphResult) return;
  const r = graphResult;
  const stem = r.clip.name.replace(/\.[a-z0-9]+$/i, '').replace(/[^\w.-]+/g, '_');
  const graph = graphView.shownGraph() ?? r.analysis.graph;
  const save = (text: string, type: string, name: string) => downloadBlob(new Blob([text], { type }), name);
  const motifs = r.analysis.motifs;
  if (kind === 'graph-json') save(JSON.stringify(toNodeLink(graph, motifs), null, 2) + '\n', 'application/json', `${stem}_motion-graph.json`);
  else if (kind === 'graph-dot') save(toDot(graph, stem, motifs), 'text/vnd.graphviz', `${stem}_motion-graph.dot`);
  else if (kind === 'graph-graphml') save(toGraphML(graph, motifs), 'application/graphml+xml', `${stem}_motion-graph.graphml`);
  else if (kind === 'graph-svg') save(graphView.toSVG(), 'image/svg+xml', `${stem}_motion-graph.svg`);
  else if (kind === 'motifs-csv') save(motifsToCsv(r.analysis.motifs), 'text/csv', `${stem}_motifs.csv`);
  else if (kind === 'motifs-json') {
    const doc = { clip: r.clip.name, frames: 'file frames, 1-based, inclusive', motifs: r.analysis.motifs, classification: r.analysis.classification, thresholds: r.thresholds };
    save(JSON.stringify(doc, null, 2) + '\n', 'application/json', `${stem}_motifs.json`);
  }
});

startPlayback(store, currentClip);

// ---- keyboard: space play/pause, ← → step, Home/End, + − zoom
document.addEventListener('keydown', (ev) => {
  if (ev.defaultPrevented || ev.ctrlKey || ev.metaKey || ev.altKey) return;
  const t = ev.target as HTMLElement;
  const tag = t.tagName;
  const type = (t as HTMLInputElement).type;
  if (tag === 'TEXTAREA' || tag === 'SELECT' || t.isContentEditable) return;
  if (tag === 'INPUT' && !['range', 'checkbox', 'radio', 'button'].includes(type)) return;
  const native = tag === 'INPUT' && type === 'range';
  const c = currentClip();
  if (!c) return;
  let handled = true;
  if (ev.key === ' ') {
    if (tag === 'BUTTON' || (tag === 'INPUT' && type !== 'range')) return;
    store.set({ playing: !store.state.playing });
  } else if (native && ['ArrowLeft', 'ArrowRight', 'Home', 'End'].includes(ev.key)) {
    return;
  } else if (ev.key === 'ArrowLeft' && !ev.shiftKey) store.set({ cursor: clampFrame(store.state.cursor - 1), playing: false });
  else if (ev.key === 'ArrowRight' && !ev.shiftKey) store.set({ cursor: clampFrame(store.state.cursor + 1), playing: false });
  else if (ev.key === 'Home') store.set({ cursor: 0, playing: false });
  else if (ev.key === 'End') store.set({ cursor: c.nFrames - 1, playing: false });
  else if (ev.key === '+' || ev.key === '=') triangle.zoomBy(1.5);
  else if (ev.key === '-') triangle.zoomBy(1 / 1.5);
  else handled = false;
  if (handled) ev.preventDefault();
});


// ---- start
renderStatus();
clipList.update([], null);
void getPool();
void openDemo('walking');

if (import.meta.env.PROD && 'serviceWorker' in navigator && location.protocol !== 'file:') {
  window.addEventListener('load', () => {
    navigator.serviceWorker.register('./sw.js').catch((err: unknown) => console.warn('service worker not registered:', err));
  });
}
