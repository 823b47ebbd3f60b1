/**
 * The composition root: creates the store, the app's jobs and controllers and the views, and
 * connects them (docs/architecture.md §1). Nothing is decided here.
 */
import './views/page.css';
import { createActions } from './app/actions';
import { GraphController } from './app/graphController';
import { Loader } from './app/loading';
import { startPlayback } from './app/playback';
import { getPool } from './app/similarity';
import { createAppStore, currentClip } from './app/store';
import { SYNTH_MOTIONS } from './mocap/synth';
import { mountCameraPanel } from './views/cameraPanel';
import { compareClips } from './app/compare';
import { DriveJob } from './app/drive';
import { mountDrivePanel } from './views/drivePanel';
import { mountComparePanel } from './views/comparePanel';
import { bindClipViews, bindFigureOptions } from './views/clipViews';
import { bindFileOpening } from './views/fileDrop';
import { mountFigure, SIDE_COLOURS } from './views/figure';
import { mountGraphSection } from './views/graphSection';
import { bindKeyboard } from './views/keyboard';
import { mountClipList, mountGallery } from './views/library';
import { bindMeasures } from './views/measures';
import { mountSpeedTrack } from './views/speedTrack';
import { mountStatusLine } from './views/statusLine';
import { mountTimeline } from './views/timeline';
import { mountTriangle } from './views/triangle';

const $ = <T extends HTMLElement>(sel: string) => document.querySelector<T>(sel)!;

// ---- state, jobs, controllers
const store = createAppStore();
const actions = createActions(store);
const loader = new Loader(store, actions);
const graph = new GraphController(store);
startPlayback(store);

// ---- views
const plotHost = $('#plot-host');
const triangle = mountTriangle(plotHost);
const speed = mountSpeedTrack(plotHost);
const timeline = mountTimeline(plotHost, actions);
const figure = mountFigure($('#figure-host'));
const clipList = mountClipList($('#clips-host'), {
  select: (id) => actions.selectClip(id),
  remove: (id) => loader.removeClip(id),
});
// The camera panel (chapter 4) draws its recordings through the same triangle view.
const camera = mountCameraPanel($('#camera-panel'), {
  mountTriangle,
  // A recording's motion graph is analysed in the graph worker, beside (not instead of) the clip's.
  analyseGraph: (input, thresholds, signal) => graph.job.analyse(input, thresholds, signal),
});
const gallery = mountGallery($('#gallery-host'), SYNTH_MOTIONS, (name) => void loader.openDemo(name));

// ---- connections
mountStatusLine({
  status: $('[data-testid="status"]'),
  notes: $('[data-testid="notes"]'),
  progress: $<HTMLProgressElement>('[data-testid="progress"]'),
  errorBox: $('[data-testid="error-box"]'),
  errors: $<HTMLUListElement>('[data-testid="errors"]'),
  announce: $('[data-testid="error-announce"]'),
  toggle: $<HTMLButtonElement>('[data-testid="errors-toggle"]'),
  dismissAll: $<HTMLButtonElement>('[data-testid="errors-dismiss-all"]'),
}, store, actions);
bindClipViews(store, { triangle, speed, figure, timeline, gallery, clipList }, actions, document);
bindFigureOptions(document, figure, $('#side-legend'), SIDE_COLOURS);
mountGraphSection({ panel: $('#graph-panel'), host: $('#graph-host'), status: $('[data-testid="graph-status"]') }, store, triangle, graph);
bindMeasures(store, document.body);
mountComparePanel($('#compare-panel'), store, { compare: (a, b, signal) => compareClips(a, b, { signal }) });
// Driving adds what it walked as a clip of its own, through the loader.
const drivePanel = mountDrivePanel($('#drive-panel'), new DriveJob(store, (parsed, show) => loader.addClip(parsed, show), (s) => drivePanel.show(s)), store, figure);
bindFileOpening(window, { button: $('#open-button'), input: $<HTMLInputElement>('[data-testid="open-files"]'), overlay: $('#drop-overlay') }, {
  openFiles: (files) => void loader.openFiles(files),
  openVideo: (file) => void camera.openVideo(file),
});
bindKeyboard(document, { hasClip: () => currentClip(store.state) !== null, actions, zoomBy: (f) => triangle.zoomBy(f), resetZoom: () => triangle.resetZoom() });

// ---- start
void getPool();
void loader.openDemo('walking');

if (import.meta.env.PROD && 'serviceWorker' in navigator && location.protocol !== 'file:') {
  window.addEventListener('load', () => {
    navigator.serviceWorker.register('./sw.js').catch((err: unknown) => console.warn('service worker not registered:', err));
  });
}
