/**
 * Playback at the clip's fps times the chosen rate, driven by animation frames: the cursor
 * advances by elapsed time (not by one frame per refresh), so a 120 fps clip plays in real
 * time on a 60 Hz screen and a slow frame does not slow the motion down. Loops at the end,
 * unless a span is being played (`playSpan`, e.g. a graph path's traversal): then it stops at
 * the span's last frame.
 */
import { currentClip, type AppStore } from './store';

export function startPlayback(store: AppStore): void {
  let raf = 0;
  let last = 0;
  let t = 0;

  const tick = (now: number) => {
    raf = 0;
    const s = store.state;
    const clip = currentClip(s);
    if (!s.playing || !clip) return;
    // Resynchronise when someone else moved the cursor.
    if (Math.floor(t) !== s.cursor) t = s.cursor;
    // A frame timestamp can precede the moment playback started: never step backwards.
    const dt = Math.max(0, Math.min(0.25, (now - last) / 1000));
    last = now;
    t += dt * clip.fps * s.speed;
    if (t >= clip.nFrames) t %= clip.nFrames;
    store.set({ cursor: Math.floor(t) });
    raf = requestAnimationFrame(tick);
  };

  store.subscribe((s, prev) => {
    if (s.playing && !prev.playing && raf === 0) {
      t = s.cursor;
      last = performance.now();
      raf = requestAnimationFrame(tick);
    }
  });

  // A played span ends at its last frame; pausing or moving the cursor away forgets it.
  store.subscribe((s) => {
    const span = s.playSpan;
    if (!span) return;
    // (The first playback tick can step back a frame or two: its clock starts a little late.)
    if (!s.playing || s.cursor < span.from - 0.05 * (currentClip(s)?.fps ?? 120)) store.set({ playSpan: null });
    else if (s.cursor >= span.to - 1) store.set({ playSpan: null, playing: false, cursor: span.to - 1 });
  });
}
