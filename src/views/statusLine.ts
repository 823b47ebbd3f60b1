/**
 * The status line under the title (what is shown, how far reading or the plot has got), its
 * notes and progress bar, and the failures: one list, newest first, collapsed to the newest
 * until opened, with a dismiss button each and one for all. Reads the store.
 */
import type { Actions } from '../app/actions';
import { currentClip, type AppState, type AppStore, type Failure, type PlotState } from '../app/store';

export interface StatusElements {
  status: HTMLElement;
  notes: HTMLElement;
  progress: HTMLProgressElement;
  /** What holds the failures; hidden when there are none. */
  errorBox: HTMLElement;
  errors: HTMLUListElement;
  /** A live region that says the newest failure (the list itself is no live region). */
  announce: HTMLElement;
  /** Opens and closes the list beyond the newest. */
  toggle: HTMLButtonElement;
  dismissAll: HTMLButtonElement;
}

const failureText = (e: Failure) => `${e.file}${e.line > 0 ? `:${e.line}` : ''}: ${e.problem}`;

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

export function mountStatusLine(el: StatusElements, store: AppStore, actions: Pick<Actions, 'dismissError' | 'dismissAllErrors'>): void {
  const shown = new Map<number, HTMLLIElement>();
  let newest = 0;
  let open = false;

  const renderErrors = (errors: readonly Failure[]) => {
    const keep = new Set(errors.map((e) => e.id));
    for (const [id, li] of shown) if (!keep.has(id)) { li.remove(); shown.delete(id); }
    for (const e of errors) {
      if (shown.has(e.id)) continue;
      const li = document.createElement('li');
      li.innerHTML = '<span class="msg"></span><button type="button" class="dismiss">×</button>';
      const text = failureText(e);
      li.querySelector('.msg')!.textContent = text;
      const button = li.querySelector('button')!;
      button.setAttribute('aria-label', `Dismiss: ${text}`);
      button.addEventListener('click', () => {
        // Keyboard users keep their place: focus moves to what remains of the list.
        const next = li.nextElementSibling?.querySelector('button') ?? li.previousElementSibling?.querySelector('button') ?? null;
        actions.dismissError(e.id);
        (next ?? (shown.size > 0 ? el.toggle : null))?.focus();
      });
      el.errors.prepend(li); // newest first
      shown.set(e.id, li);
      if (e.id > newest) { newest = e.id; el.announce.textContent = text; }
    }
    const n = shown.size;
    if (n <= 1) open = false;
    el.errorBox.hidden = n === 0;
    el.errors.dataset.collapsed = String(!open);
    el.toggle.hidden = n <= 1;
    el.dismissAll.hidden = n <= 1;
    el.toggle.setAttribute('aria-expanded', String(open));
    el.toggle.textContent = open ? 'Show only the newest' : `Show all ${n} problems`;
    if (n === 0) el.announce.textContent = '';
  };

  el.toggle.addEventListener('click', () => {
    open = !open;
    renderErrors(store.state.errors);
  });
  el.dismissAll.addEventListener('click', () => actions.dismissAllErrors());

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
