/**
 * What the user (and the plot) can do to the page's state, as plain functions over the store:
 * views call these and never write the store themselves (docs/architecture.md §1).
 *
 *   const actions = createActions(store);
 *   actions.seek(120);              // cursor to frame 120 (clamped), playback paused
 *   actions.report(err, 'a.amc');   // an InputError's file:line: problem, or the message
 */
import { InputError } from '../mocap/errors';
import { clampFrame, currentClip, showClipPatch, type AppStore } from './store';

export interface Actions {
  /** Cursor to frame `f` of the current clip (rounded, clamped); pauses. */
  seek(f: number): void;
  /** Cursor `d` frames on; pauses. */
  step(d: number): void;
  /** Cursor to the last frame; pauses. */
  seekEnd(): void;
  togglePlay(): void;
  setSpeed(rate: number): void;
  /** Shows clip `id` from its first frame (a clip of the list, or a demo already loaded). */
  selectClip(id: string): void;
  /** The plot cell under the pointer (i ≤ j), or null. */
  hoverCell(cell: { i: number; j: number } | null): void;
  /** The current clip's plot: overview progress, ready (after `ms`), failed. */
  plotProgress(fraction: number): void;
  plotReady(ms: number): void;
  plotFailed(err: Error): void;
  /** Shows a failure: an InputError as file:line: problem, anything else under `fallbackFile`. */
  report(err: unknown, fallbackFile: string): void;
  dismissError(id: number): void;
  dismissAllErrors(): void;
}

export function createActions(store: AppStore, now: () => number = () => performance.now()): Actions {
  let nextError = 1;
  const seek = (f: number) => store.set({ cursor: clampFrame(store.state, f), playing: false });
  const fail = (file: string, line: number, problem: string) => {
    store.set({ errors: [...store.state.errors, { id: nextError++, file, line, problem }] });
  };

  return {
    seek,
    step: (d) => seek(store.state.cursor + d),
    seekEnd: () => seek((currentClip(store.state)?.nFrames ?? 1) - 1),
    togglePlay: () => store.set({ playing: !store.state.playing }),
    setSpeed: (rate) => store.set({ speed: rate }),
    selectClip: (id) => store.set(showClipPatch(store.state, id)),
    hoverCell(cell) {
      const cur = store.state.hover;
      if (cell === null ? cur === null : cur !== null && cur.i === cell.i && cur.j === cell.j) return;
      store.set({ hover: cell ? { i: cell.i, j: cell.j } : null });
    },
    plotProgress: (fraction) => store.set({ plot: { phase: 'computing', fraction, timing: null } }),
    plotReady(ms) {
      const t0 = store.state.loadStartedAt;
      store.set({
        plot: { phase: 'ready', fraction: 1, timing: t0 === null ? null : { loadToPlotMs: now() - t0, plotMs: ms } },
        loadStartedAt: null,
      });
    },
    plotFailed(err) {
      store.set({ plot: { phase: 'failed', fraction: null, timing: null } });
      fail(currentClip(store.state)?.name ?? 'plot', 0, `computing Z/Z*: ${err.message}`);
    },
    report(err, fallbackFile) {
      if (err instanceof InputError) fail(err.file, err.line, err.problem);
      else fail(fallbackFile, 0, err instanceof Error ? err.message : String(err));
    },
    dismissError: (id) => store.set({ errors: store.state.errors.filter((e) => e.id !== id) }),
    dismissAllErrors: () => store.set({ errors: [] }),
  };
}
