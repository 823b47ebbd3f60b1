/**
 * The status line under the title (what is shown, how far reading or the plot has got), its
 * notes and progress bar, and the list of failures with a dismiss button each. Reads the store.
 */
import { currentClip, type AppState, type AppStore, type Failure, type PlotState } from '../app/store';

export interface StatusElements {
  status: HTMLElement;
  notes: HTMLElement;
  progress: HTMLProgressElement;
  errors: HTMLUListElement;
}

function plotText(p: PlotState): string {
  if (p.phase === 'computing') return p.fraction === null ? 'computing Z/Z*' : `computing Z/Z* ${Math.round(p.fraction * 100)}%`;
  if (p.phase === 'ready') return 'Z/Z* ready';
  if (p.phase === 'failed') return 'Z/Z* failed';
  return 'Z/Z* waiting';
}

/** The status line's text for a state. */
export function statusText(s: AppState): string {
  const c = currentClip(s);
  if (s.reading) return `Reading ${s.reading.file}… ${Math.round(s.reading.fraction * 100)}%`;
  if (c) return `${c.name} — ${c.nFrames} frames at ${c.fps} fps — ${plotText(s.plot)}`;
  return 'Nothing loaded yet';
}

export function mountStatusLine(el: StatusElements, store: AppStore, dismiss: (id: number) => void): void {
  const shown = new Map<number, HTMLLIElement>();

  const renderErrors = (errors: readonly Failure[]) => {
    const keep = new Set(errors.map((e) => e.id));
    for (const [id, li] of shown) if (!keep.has(id)) { li.remove(); shown.delete(id); }
    for (const e of errors) {
      if (shown.has(e.id)) continue;
      const li = document.createElement('li');
      li.innerHTML = '<span class="msg"></span><button type="button" class="dismiss" aria-label="Dismiss">×</button>';
      li.querySelector('.msg')!.textContent = `${e.file}${e.line > 0 ? `:${e.line}` : ''}: ${e.problem}`;
      li.querySelector('button')!.addEventListener('click', () => dismiss(e.id));
      el.errors.appendChild(li);
      shown.set(e.id, li);
    }
    el.errors.hidden = shown.size === 0;
  };

  const render = (s: AppState, prev: AppState | null) => {
    const text = statusText(s);
    if (el.status.textContent !== text) el.status.textContent = text;
    el.progress.hidden = !s.reading;
    if (s.reading) el.progress.value = s.reading.fraction;
    const noteText = [...(currentClip(s)?.notes ?? []), ...s.notes].join(' · ');
    el.notes.textContent = noteText;
    el.notes.hidden = noteText === '';
    if (!prev || s.errors !== prev.errors) renderErrors(s.errors);
  };

  render(store.state, null);
  store.subscribe(render);
}
