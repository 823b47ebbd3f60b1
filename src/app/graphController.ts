/**
 * The motion graph of the current clip, as state: runs the graph job once the clip's plot is
 * ready, keeps its progress and result in the store (`graph`), and turns what the user points
 * at in the graph (a state, a path, a motif) into highlights, selections and playback of the
 * frames it stands for. Graph frames are 1-based file frames; the store's are page frames
 * (page frame = file frame − result.base, see frameBase).
 *
 *   const graph = new GraphController(store, actions);
 *   triangle.on('ready', () => graph.plotReady());
 *   graphView.onPlay = (item) => graph.play(item);   // plays its visits, one a click
 */
import {
  DEFAULT_THRESHOLDS, motifsToCsv, toDot, toGraphML, toNodeLink, type GraphThresholds, type MotionGraph,
} from '../graph/index';
import type { PageClip } from './clipData';
import { GraphJob, type GraphJobUpdate, type GraphResult } from './graphJob';
import { clampFrame, currentClip, graphWaiting, type AppStore, type GraphState, type Highlights } from './store';

/** A state or path of the graph as the graph view reports it: 1-based file frames, inclusive. */
export interface GraphItem {
  kind: 'node' | 'edge';
  id: string;
  /** Turning or dwell frames of a state's visits (empty for a path). */
  frames: readonly number[];
  /** Spans: a state's dwells, a path's traversals. */
  spans: readonly { from: number; to: number; backward?: boolean }[];
}

/** A motif as the motif band reports it: 1-based file frames, inclusive. */
export interface MotifSpan {
  from: number;
  to: number;
}

export type GraphExportKind = 'graph-json' | 'graph-dot' | 'graph-graphml' | 'graph-svg' | 'motifs-csv' | 'motifs-json';

/** A file to save. */
export interface ExportFile {
  text: string;
  type: string;
  name: string;
}

/** A visit shorter than this (seconds) is a pose: shown, not played. */
const PASSING_VISIT_S = 0.15;

export class GraphController {
  readonly job: GraphJob;
  /** When the current clip's plot became ready, until its graph is shown (for the measurement). */
  private plotReadyAt: number | null = null;

  constructor(private readonly store: AppStore, job?: (onUpdate: (u: GraphJobUpdate) => void) => GraphJob, private readonly now: () => number = () => performance.now()) {
    this.job = job ? job((u) => this.update(u)) : new GraphJob((u) => this.update(u), DEFAULT_THRESHOLDS);
    store.subscribe((s, prev) => {
      const clip = currentClip(s);
      if (clip !== currentClip(prev)) this.clipChanged(clip);
    });
  }

  /** The current clip's plot is complete: read its graph (it never delays the first picture). */
  plotReady(): void {
    const c = currentClip(this.store.state);
    if (!c || this.job.clip === c) return;
    this.plotReadyAt = this.now();
    this.job.run(c);
  }

  /** New thresholds from the panel: the analysis re-runs on the matrices already read. */
  setThresholds(t: GraphThresholds): void {
    this.job.setThresholds(t);
  }

  /** Lights a hovered state's visits or path's traversals (null: nothing hovered). */
  hover(item: GraphItem | null): void {
    this.store.set({ highlights: item ? this.highlightsOf(item) : null });
  }

  /** Lights a hovered motif's span. */
  hoverMotif(m: MotifSpan | null): void {
    const r = this.store.state.graph.result;
    this.store.set({ highlights: m && r ? { kind: 'span', spans: [{ from: m.from - r.base, to: m.to - r.base + 1 }] } : null });
  }

  /** Goes to a motif: the cursor at its start, its span selected. */
  clickMotif(m: MotifSpan): void {
    const s = this.store.state;
    const r = s.graph.result;
    if (!r) return;
    const from = clampFrame(s, m.from - r.base);
    this.store.set({ cursor: from, playing: false, selection: { from, to: clampFrame(s, m.to - r.base) + 1 } });
  }

  /**
   * Plays a state's visits or a path's traversals one after another, a click each; playback
   * stops at the end of the span (src/app/playback.ts). A passing visit is a pose: it is shown.
   */
  play(item: GraphItem): void {
    const s = this.store.state;
    const c = currentClip(s);
    const g = s.graph;
    const r = g.result;
    if (!r || !c || item.spans.length === 0) return;
    const k = (g.plays[item.id] ?? 0) % item.spans.length;
    const graph = { ...g, plays: { ...g.plays, [item.id]: k + 1 } };
    const span = item.spans[k]!;
    const from = clampFrame(s, span.from - r.base);
    const to = clampFrame(s, span.to - r.base) + 1;
    if (item.kind === 'node' && to - from < PASSING_VISIT_S * c.fps) {
      const at = clampFrame(s, (item.frames[k] ?? span.from) - r.base);
      this.store.set({ graph, playSpan: null, cursor: at, playing: false, selection: { from, to } });
      return;
    }
    this.store.set({ graph, playSpan: { from, to }, cursor: from, selection: { from, to }, playing: true });
  }

  /** The file for an export button; `shown` is the graph as drawn (racemised or not), `svg` the drawing. */
  exportFile(kind: GraphExportKind, shown: MotionGraph | null, svg: () => string): ExportFile | null {
    const r = this.store.state.graph.result;
    if (!r) return null;
    return graphExportFile(kind, r, shown ?? r.analysis.graph, svg);
  }

  private highlightsOf(item: GraphItem): Highlights | null {
    const r = this.store.state.graph.result;
    if (!r || item.spans.length === 0) return null;
    const b = r.base;
    return { kind: item.kind === 'node' ? 'state' : 'path', spans: item.spans.map((s) => ({ from: s.from - b, to: s.to - b + 1, backward: s.backward })) };
  }

  private clipChanged(clip: PageClip | null): void {
    this.job.cancel();
    this.plotReadyAt = null;
    const hit = clip ? this.job.cached(clip) : null;
    const g = this.store.state.graph;
    if (hit) this.store.set({ graph: this.shown(hit) });
    // (showClipPatch has reset it already, unless the clip went another way.)
    else if (g.result || g.phase !== (clip ? 'waiting' : 'none')) this.store.set({ graph: graphWaiting(clip !== null) });
  }

  private update(u: GraphJobUpdate): void {
    const clip = u.kind === 'done' ? u.result.clip : u.clip;
    if (clip !== currentClip(this.store.state)) return;
    const g = this.store.state.graph;
    if (u.kind === 'reading') this.store.set({ graph: { ...g, phase: 'reading', fraction: u.fraction } });
    else if (u.kind === 'analysing') this.store.set({ graph: { ...g, phase: 'analysing' } });
    else if (u.kind === 'error') this.store.set({ graph: { ...g, phase: 'error', message: u.message } });
    else this.store.set({ graph: this.shown(u.result) });
  }

  private shown(r: GraphResult): GraphState {
    let timing: GraphState['timing'] = null;
    if (!r.cached && this.plotReadyAt !== null) {
      timing = { plotReadyAt: this.plotReadyAt, readMs: r.readMs, analyseMs: r.analyseMs };
      this.plotReadyAt = null;
    }
    return { phase: 'done', fraction: 1, message: '', result: r, plays: {}, timing };
  }
}

/** A clip's name as a file-name stem: no extension, nothing but word characters, dots and dashes. */
function fileStem(name: string): string {
  return name.replace(/\.[a-z0-9]+$/i, '').replace(/[^\w.-]+/g, '_');
}

/** The export files of a result (frames as in the CLI: file frames, 1-based, inclusive). */
export function graphExportFile(kind: GraphExportKind, r: GraphResult, graph: MotionGraph, svg: () => string): ExportFile {
  const stem = fileStem(r.clip.name);
  const motifs = r.analysis.motifs;
  switch (kind) {
    case 'graph-json': return { text: JSON.stringify(toNodeLink(graph, motifs), null, 2) + '\n', type: 'application/json', name: `${stem}_motion-graph.json` };
    case 'graph-dot': return { text: toDot(graph, stem, motifs), type: 'text/vnd.graphviz', name: `${stem}_motion-graph.dot` };
    case 'graph-graphml': return { text: toGraphML(graph, motifs), type: 'application/graphml+xml', name: `${stem}_motion-graph.graphml` };
    case 'graph-svg': return { text: svg(), type: 'image/svg+xml', name: `${stem}_motion-graph.svg` };
    case 'motifs-csv': return { text: motifsToCsv(motifs), type: 'text/csv', name: `${stem}_motifs.csv` };
    case 'motifs-json': {
      const doc = { clip: r.clip.name, frames: 'file frames, 1-based, inclusive', motifs, classification: r.analysis.classification, thresholds: r.thresholds };
      return { text: JSON.stringify(doc, null, 2) + '\n', type: 'application/json', name: `${stem}_motifs.json` };
    }
  }
}
