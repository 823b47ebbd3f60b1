/**
 * Transport and timeline: play/pause, step, first/last, playback rate, and a scrubber synced
 * with the plot's time cursor. Writes only through the callbacks it is given.
 */
export interface TimelineHandlers {
  seek(frame: number): void;
  togglePlay(): void;
  step(delta: number): void;
  setSpeed(rate: number): void;
}

export interface Timeline {
  setClip(nFrames: number, fps: number): void;
  setCursor(frame: number): void;
  setPlaying(playing: boolean): void;
  setSpeed(rate: number): void;
}

export const SPEEDS = [0.1, 0.25, 0.5, 1, 1.5, 2, 4];

// Drawn, not glyphs: not every system font has the media symbols.
const svg = (d: string) => `<svg viewBox="0 0 16 16" width="14" height="14" aria-hidden="true" fill="currentColor">${d}</svg>`;
const ICON = {
  first: svg('<rect x="2" y="3" width="2" height="10"/><path d="M14 3v10L5 8z"/>'),
  back: svg('<path d="M11 3v10L4 8z"/><rect x="12" y="3" width="2" height="10"/>'),
  play: svg('<path d="M4 2.5v11L13.5 8z"/>'),
  pause: svg('<rect x="3.5" y="2.5" width="3" height="11"/><rect x="9.5" y="2.5" width="3" height="11"/>'),
  fwd: svg('<rect x="2" y="3" width="2" height="10"/><path d="M5 3v10l7-5z"/>'),
  last: svg('<path d="M2 3v10l9-5z"/><rect x="12" y="3" width="2" height="10"/>'),
};

export function mountTimeline(container: HTMLElement, on: TimelineHandlers): Timeline {
  const root = document.createElement('div');
  root.className = 'timeline';
  root.innerHTML = `
    <div class="transport" role="group" aria-label="Playback">
      <button type="button" data-act="first" aria-label="First frame" title="First frame (Home)">${ICON.first}</button>
      <button type="button" data-act="back" aria-label="Previous frame" title="Previous frame (←)">${ICON.back}</button>
      <button type="button" data-act="play" data-testid="play" aria-label="Play" title="Play / pause (space)">${ICON.play}</button>
      <button type="button" data-act="fwd" aria-label="Next frame" title="Next frame (→)">${ICON.fwd}</button>
      <button type="button" data-act="last" aria-label="Last frame" title="Last frame (End)">${ICON.last}</button>
      <label class="rate">speed
        <select data-testid="speed" aria-label="Playback speed">
          ${SPEEDS.map((s) => `<option value="${s}"${s === 1 ? ' selected' : ''}>${s}×</option>`).join('')}
        </select>
      </label>
    </div>
    <input type="range" class="scrubber" min="0" max="0" step="1" value="0" data-testid="scrubber" aria-label="Time (frame)">
    <output class="time" data-testid="time" aria-live="off">–</output>`;
  container.appendChild(root);
  const scrub = root.querySelector<HTMLInputElement>('.scrubber')!;
  const time = root.querySelector<HTMLOutputElement>('.time')!;
  const play = root.querySelector<HTMLButtonElement>('[data-act="play"]')!;
  const speed = root.querySelector<HTMLSelectElement>('select')!;
  let n = 0;
  let fps = 120;

  root.addEventListener('click', (ev) => {
    const act = (ev.target as HTMLElement).closest<HTMLButtonElement>('button[data-act]')?.dataset.act;
    if (act === 'play') on.togglePlay();
    else if (act === 'back') on.step(-1);
    else if (act === 'fwd') on.step(1);
    else if (act === 'first') on.seek(0);
    else if (act === 'last') on.seek(Math.max(0, n - 1));
  });
  scrub.addEventListener('input', () => on.seek(Number(scrub.value)));
  speed.addEventListener('change', () => on.setSpeed(Number(speed.value)));

  function show(frame: number): void {
    scrub.value = String(frame);
    time.textContent = n > 0
      ? `${(frame / fps).toFixed(2)} s · frame ${frame} / ${n - 1}`
      : '–';
  }

  return {
    setClip(frames, rate) {
      n = frames;
      fps = rate;
      scrub.max = String(Math.max(0, frames - 1));
      scrub.disabled = frames === 0;
      show(0);
    },
    setCursor: show,
    setPlaying(p) {
      play.innerHTML = p ? ICON.pause : ICON.play;
      play.setAttribute('aria-label', p ? 'Pause' : 'Play');
      play.setAttribute('aria-pressed', String(p));
    },
    setSpeed(rate) { speed.value = String(rate); },
  };
}
