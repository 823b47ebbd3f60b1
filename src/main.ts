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
const camera = mountCameraPanel($('#camera-panel'), { mountTriangle });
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
