/**
 * The page's one store: what is loaded, which clip is shown, where the time cursor is.
 * Views read it and draw; controls write it. Other panels (motion graph, camera) subscribe the
 * same way:
 *
 *   import { store, currentClip } from '../app/store';
 *   const off = store.subscribe((s, prev) => {
 *     if (s.currentId !== prev.currentId) redraw(currentClip(s));
 *     if (s.cursor !== prev.cursor) moveMarker(s.cursor);
 *   });
 *   store.set({ cursor: 120 });          // jump the figure, plot and timeline to frame 120
 *   store.set({ selection: { from: 200, to: 335 } });  // highlight a span (e.g. a graph path)
 *
 * `set` notifies synchronously, with the previous state, so a listener compares the fields it
 * cares about. The state object is replaced on every `set` (never mutate it).
 */
import type { LoadedClip } from './clipData';

export interface AppState {
  /** Every clip loaded so far, in the order they came. */
  clips: readonly LoadedClip[];
  /** The clip shown in the plot and the figure. */
  currentId: string | null;
  /** Time cursor: a frame of the current clip. */
  cursor: number;
  /** The plot cell under the pointer (frames i ≤ j), or null. The figure poses i, ghost j. */
  hover: { i: number; j: number } | null;
  /** A highlighted span of frames [from, to), e.g. a path of the motion graph; or null. */
  selection: { from: number; to: number } | null;
  /**
   * Spans of frames [from, to) lit up together while something is hovered: every visit of a
   * motion-graph state, every traversal of a path (`backward` when run in reverse), a motif.
   */
  highlights: Highlights | null;
  /** Frames [from, to) the plot currently shows along its time axis (written by the plot). */
  view: { from: number; to: number } | null;
  playing: boolean;
  /** Playback rate, 1 = the clip's fps. */
  speed: number;
}

export interface Highlights {
  /** What the spans are: a state's visits, a path's traversals, or plain spans (a motif). */
  kind: 'state' | 'path' | 'span';
  spans: readonly { from: number; to: number; backward?: boolean }[];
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

export const store = new Store<AppState>({
  clips: [], currentId: null, cursor: 0, hover: null, selection: null, highlights: null, view: null, playing: false, speed: 1,
});

export function currentClip(s: AppState = store.state): LoadedClip | null {
  return s.clips.find((c) => c.id === s.currentId) ?? null;
}
