/**
 * The store drives the views of the current clip — the plot, the speed track, the stick figure,
 * the timeline, the gallery and the clip list — and their input goes back as actions. One
 * subscriber follows the current clip for all of them.
 */
import type { Actions } from '../app/actions';
import type { PageClip } from '../app/clipData';
import { clipSource } from '../app/similarity';
import { currentClip, type AppStore } from '../app/store';
import type { StickFigure } from './figure';
import type { ClipList, Gallery } from './library';
import type { SpeedTrack } from './speedTrack';
import type { Timeline } from './timeline';
import type { TriangleView } from './triangle';

export interface ClipViews {
  triangle: TriangleView;
  speed: SpeedTrack;
  figure: StickFigure;
  timeline: Timeline;
  gallery: Gallery;
  clipList: ClipList;
}

export function bindClipViews(store: AppStore, v: ClipViews, actions: Actions, doc: Document): void {
  const { triangle, speed, figure, timeline, gallery, clipList } = v;
  let shown: PageClip | null = null;
  store.subscribe((s, prev) => {
    const clip = currentClip(s);
    const clipChanged = clip !== shown;
    if (clipChanged) {
      shown = clip;
      triangle.setSource(clip ? clipSource(clip) : null);
      speed.setData(clip ? clip.speed : null);
      figure.setClip(clip);
      timeline.setClip(clip?.nFrames ?? 0, clip?.fps ?? 120);
      gallery.setActive(clip?.origin === 'synth' ? clip.synth!.name : null);
      gallery.setDownloads(clip?.synth ?? null);
      doc.title = clip ? `${clip.name} — Performance Physics` : 'Performance Physics';
    }
    if (s.clips !== prev.clips || s.currentId !== prev.currentId) clipList.update(s.clips, s.currentId);
    if (clipChanged || s.cursor !== prev.cursor) {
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
  });
  clipList.update(store.state.clips, store.state.currentId);

  triangle.on('hover', (h) => actions.hoverCell(h));
  triangle.on('pick', ({ i }) => actions.seek(i));
  triangle.on('view', ({ viewport }) => speed.setView(viewport));
  triangle.on('progress', (f) => actions.plotProgress(f));
  triangle.on('ready', ({ ms }) => actions.plotReady(ms));
  triangle.on('error', (err) => actions.plotFailed(err));
  speed.onPick((f) => actions.seek(f));
}

/** The figure's option boxes (`data-figure-option`) and the limb colour legend. */
export function bindFigureOptions(root: ParentNode, figure: StickFigure, legend: HTMLElement, colours: { left: string; right: string; axial: string }): void {
  legend.innerHTML = `<span><i style="background:${colours.left}"></i>left</span>` +
    `<span><i style="background:${colours.right}"></i>right</span>` +
    `<span><i style="background:${colours.axial}"></i>axial</span>`;
  for (const box of root.querySelectorAll<HTMLInputElement>('[data-figure-option]')) {
    const apply = () => figure.setOptions({ [box.dataset.figureOption!]: box.checked });
    box.addEventListener('change', apply);
    apply();
  }
}
