/**
 * The page's one store: what is loaded, which clip is shown, where the time cursor is, how the
 * plot and the motion graph of the current clip are getting on, what is being read and what
 * went wrong. App modules (src/app) write it through their actions; views read it and draw
 * (docs/architecture.md §1):
 *
 *   const store = createAppStore();
 *   const off = store.subscribe((s, prev) => {
 *     if (currentClip(s) !== currentClip(prev)) redraw(currentClip(s));
 *     if (s.cursor !== prev.cursor) moveMarker(s.cursor);
 *   });
 *   store.set({ cursor: 120 });          // jump the figure, plot and timeline to frame 120
 *   store.set({ selection: { from: 200, to: 335 } });  // highlight a span (e.g. a graph path)
 *
 * `set` notifies synchronously, with the previous state, so a listener compares the fields it
 * cares about. The state object is replaced on every `set` (never mutate it). A listener may
 * itself `set`: the listeners after it then see both changes at once, against the older state.
 */
import type { PageClip } from './clipData';
import type { GraphResult } from './graphJob';

/** A span of page frames [from, to). */
export interface FrameSpan {
  from: number;
  to: number;
}

export interface Highlights {
  /** What the spans are: a state's visits, a path's traversals, or plain spans (a motif). */
  kind: 'state' | 'path' | 'span';
  spans: readonly (FrameSpan & { backward?: boolean })[];
}

/** A failure shown to the user until dismissed: the file (or part of the page), line (0: none) and problem. */
export interface Failure {
  id: number;
  file: string;
  line: number;
  problem: string;
}

/** The Z/Z* plot of the current clip. */
export interface PlotState {
  phase: 'waiting' | 'computing' | 'ready' | 'failed';
  /** Fraction of the overview computed, once the plot reports it. */
  fraction: number | null;
  /** When this plot finished an open: milliseconds from the open to the plot, and of the plot alone. */
  timing: { loadToPlotMs: number; plotMs: number } | null;
}

/** The motion graph of the current clip. */
export interface GraphState {
  /** 'none': no clip; 'waiting': for the plot to be ready. */
  phase: 'none' | 'waiting' | 'reading' | 'analysing' | 'done' | 'error';
  /** Of reading D and D*. */
  fraction: number;
  /** What failed ('error'). */
  message: string;
  /** The last analysis of the current clip (kept while it is analysed again, or fails to be). */
  result: GraphResult | null;
  /** Clicks on each state or path since the result came: the next click plays visit (count mod visits). */
  plays: Readonly<Record<string, number>>;
  /** For the first result read after the plot was ready: when that was (performance.now()), and the worker's times. */
  timing: { plotReadyAt: number; readMs: number; analyseMs: number } | null;
}

export interface AppState {
  /** Every clip loaded so far, in the order they came. */
  clips: readonly PageClip[];
  /** The clip shown in the plot and the figure. */
  currentId: string | null;
  /** Time cursor: a frame of the current clip. */
  cursor: number;
  /** The plot cell under the pointer (frames i ≤ j), or null. The figure poses i, ghost j. */
  hover: { i: number; j: number } | null;
  /** A highlighted span of frames [from, to), e.g. a path of the motion graph; or null. */
  selection: FrameSpan | null;
  /**
   * Spans of frames [from, to) lit up together while something is hovered: every visit of a
   * motion-graph state, every traversal of a path (`backward` when run in reverse), a motif.
   */
  highlights: Highlights | null;
  playing: boolean;
  /** Playback rate, 1 = the clip's fps. */
  speed: number;
  /** The span being played (a graph state's visit, a path's traversal): playback stops at its end. */
  playSpan: FrameSpan | null;
  /** The file being read and how far, or null. */
  reading: { file: string; fraction: number } | null;
  /** Remarks on the last batch of files opened (pairings made, what is missing). */
  notes: readonly string[];
  /** Failures not dismissed yet, oldest first. */
  errors: readonly Failure[];
  /** When the last open began (performance.now()), until a plot is ready: for PlotState.timing. */
  loadStartedAt: number | null;
  plot: PlotState;
  graph: GraphState;
}

export type Listener<S> = (state: S, previous: S) => void;

export class Store<S extends object> {
  private current: S;
  private readonly listeners = new Set<Listener<S>>();

  constructor(initial: S) {
    this.current = initial;
  }

  get state(): S {
    return this.current;
  }

  /** Merges `patch` into a new state and notifies, unless nothing changed. */
  set(patch: Partial<S>): void {
    const prev = this.current;
    let changed = false;
    for (const k in patch) if (!Object.is(patch[k], prev[k])) { changed = true; break; }
    if (!changed) return;
    this.current = { ...prev, ...patch };
    for (const l of [...this.listeners]) l(this.current, prev);
  }

  /** Calls `listener` after every change; returns the unsubscribe function. */
  subscribe(listener: Listener<S>): () => void {
    this.listeners.add(listener);
    return () => { this.listeners.delete(listener); };
  }
}

export type AppStore = Store<AppState>;

export const PLOT_WAITING: PlotState = Object.freeze({ phase: 'waiting', fraction: null, timing: null });
export const PLOT_COMPUTING: PlotState = Object.freeze({ phase: 'computing', fraction: null, timing: null });

/** The graph state of a clip with no result yet (or, `hasClip` false, of no clip). */
export function graphWaiting(hasClip: boolean): GraphState {
  return { phase: hasClip ? 'waiting' : 'none', fraction: 0, message: '', result: null, plays: {}, timing: null };
}

export function initialAppState(): AppState {
  return {
    clips: [], currentId: null, cursor: 0, hover: null, selection: null, highlights: null, playing: false, speed: 1,
    playSpan: null, reading: null, notes: [], errors: [], loadStartedAt: null, plot: PLOT_WAITING, graph: graphWaiting(false),
  };
}

export function createAppStore(): AppStore {
  return new Store<AppState>(initialAppState());
}

export function currentClip(s: AppState): PageClip | null {
  return s.clips.find((c) => c.id === s.currentId) ?? null;
}

/** `f` rounded and clamped to the frames of the current clip (0 without one). */
export function clampFrame(s: AppState, f: number): number {
  const c = currentClip(s);
  return c ? Math.max(0, Math.min(c.nFrames - 1, Math.round(f))) : 0;
}

/**
 * The patch that shows clip `id` from its first frame. When it is another clip than the one
 * shown, what belonged to that one goes: its highlights, the span being played, its plot's
 * progress and its graph (the graph controller then puts back a result it has for the new one).
 */
export function showClipPatch(s: AppState, id: string | null): Partial<AppState> {
  const patch: Partial<AppState> = { currentId: id, cursor: 0, hover: null, selection: null };
  if (id !== s.currentId) {
    Object.assign(patch, { highlights: null, playSpan: null, plot: id === null ? PLOT_WAITING : PLOT_COMPUTING, graph: graphWaiting(id !== null) });
  }
  return patch;
}
