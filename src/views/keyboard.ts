/**
 * The page's keys: space play/pause, ← → a frame, Home/End, + − zoom the plot, 0 resets its zoom. Keys typed into
 * a field, or meant for a focused control, are left to it.
 */
import type { Actions } from '../app/actions';

export interface KeyTargets {
  /** Whether a clip is shown (no key does anything without one). */
  hasClip(): boolean;
  actions: Pick<Actions, 'togglePlay' | 'step' | 'seek' | 'seekEnd'>;
  zoomBy(factor: number): void;
  resetZoom(): void;
}

export function bindKeyboard(target: Document, to: KeyTargets): void {
  target.addEventListener('keydown', (ev) => {
    if (ev.defaultPrevented || ev.ctrlKey || ev.metaKey || ev.altKey) return;
    const t = ev.target as HTMLElement;
    const tag = t.tagName;
    const type = (t as HTMLInputElement).type;
    if (tag === 'TEXTAREA' || tag === 'SELECT' || t.isContentEditable) return;
    if (tag === 'INPUT' && !['range', 'checkbox', 'radio', 'button'].includes(type)) return;
    // Sliders and radio groups move with the arrow keys themselves.
    const native = tag === 'INPUT' && (type === 'range' || type === 'radio');
    if (!to.hasClip()) return;
    const a = to.actions;
    let handled = true;
    if (ev.key === ' ') {
      if (tag === 'BUTTON' || (tag === 'INPUT' && type !== 'range')) return;
      a.togglePlay();
    } else if (native && ['ArrowLeft', 'ArrowRight', 'Home', 'End'].includes(ev.key)) {
      return;
    } else if (ev.key === 'ArrowLeft' && !ev.shiftKey) a.step(-1);
    else if (ev.key === 'ArrowRight' && !ev.shiftKey) a.step(1);
    else if (ev.key === 'Home') a.seek(0);
    else if (ev.key === 'End') a.seekEnd();
    else if (ev.key === '+' || ev.key === '=') to.zoomBy(1.5);
    else if (ev.key === '-' || ev.key === '_') to.zoomBy(1 / 1.5);
    else if (ev.key === '0') to.resetZoom();
    else handled = false;
    if (handled) ev.preventDefault();
  });
}
