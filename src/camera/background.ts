/**
 * Taking the background I0 (docs/camera.md §1, §5): a countdown to step out of view, then
 * frames of the empty scene handed to the vision worker one by one as they are taken, and the
 * worker's per-pixel median of them. Pure (no DOM): the page supplies the frames (the camera's
 * next frames, or frames spread over a file) and the clock.
 */
import type { BackgroundReply } from './messages';

/** Frames whose median is the background. */
export const BACKGROUND_FRAMES = 15;
/** Longest countdown, seconds. */
export const MAX_COUNTDOWN_S = 10;

/** A background frame: RGBA bytes or a VideoFrame, at the size frames are processed at. */
export interface BackgroundFrame {
  data: ArrayBuffer | VideoFrame;
  width: number;
  height: number;
}

/** Where the frames go: the vision worker (src/camera/visionClient.ts). */
export interface BackgroundSink {
  backgroundPart(part: BackgroundFrame, first: boolean): void;
  finishBackground(width: number, height: number): Promise<BackgroundReply>;
}

const sleep = (ms: number, signal: AbortSignal) => new Promise<void>((resolve) => {
  const t = setTimeout(done, ms);
  function done() { clearTimeout(t); signal.removeEventListener('abort', done); resolve(); }
  signal.addEventListener('abort', done, { once: true });
});

/**
 * Counts `seconds` down (clamped to 0 … MAX_COUNTDOWN_S), calling `tick` with the seconds left
 * at the start of each second. Resolves true when the time is up, false when aborted.
 */
export async function countdown(seconds: number, tick: (left: number) => void, signal: AbortSignal, wait = sleep): Promise<boolean> {
  const secs = Math.max(0, Math.min(MAX_COUNTDOWN_S, Math.floor(Number(seconds) || 0)));
  for (let left = secs; left > 0 && !signal.aborted; left--) {
    tick(left);
    await wait(1000, signal);
  }
  return !signal.aborted;
}

/**
 * Sends every frame of `frames` as a background part (the first starts a new background), then
 * asks for their median. Resolves once every part is sent, with how many and the worker's
 * answer to come; null when aborted (a frame not sent is closed). Throws when there was no
 * frame at all.
 */
export async function sendBackground(
  frames: AsyncIterable<BackgroundFrame>, sink: BackgroundSink, signal: AbortSignal,
): Promise<{ frames: number; median: Promise<BackgroundReply> } | null> {
  let last: BackgroundFrame | null = null;
  let sent = 0;
  for await (const f of frames) {
    if (signal.aborted) { if (!(f.data instanceof ArrayBuffer)) f.data.close(); return null; }
    sink.backgroundPart(f, sent === 0);
    sent++;
    last = f;
  }
  if (signal.aborted) return null;
  if (!last) throw new Error('no frame could be decoded');
  return { frames: sent, median: sink.finishBackground(last.width, last.height) };
}
