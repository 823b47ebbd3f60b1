/**
 * Fake-webcam footage of the gesture scenes (docs/gestures.md §15, §17): the Vitruvian model
 * (or any painting) over a plain wall or a seeded cluttered background, with sensor noise, written as a .y4m that
 * Chromium's fake webcam plays in a loop (--use-file-for-fake-video-capture). Node only: the
 * end-to-end test and the live bench write their clips with it.
 */
import { closeSync, openSync, writeSync } from 'node:fs';
import { y4mFrame, y4mFrameBytes, y4mHeader } from '../src/camera/y4m';
import { Raster } from '../src/gestures/paint';
import { semaphorePose } from '../src/gestures/semaphore';
import { SpelledWord } from '../src/gestures/spelling';
import { TEMPLATE_BACKGROUND } from '../src/gestures/templates';
import { renderBody, VITRUVIAN, type VitruvianPlacement } from '../src/gestures/vitruvian';
import { mulberry32 } from '../src/mocap/synth/noise';
import { clutter } from './gestureScenes';

export const CLIP_WIDTH = 640;
export const CLIP_HEIGHT = 480;
/** The end-to-end test's rate; the speed bench plays 30 frames a second so that the source is not the limit. */
export const CLIP_FPS = 15;
/** HELLO with each letter held a little longer than the reader needs (400 ms), so a loaded machine still sees each. */
export const HELLO_WORD = new SpelledWord('HELLO', { holdMs: 1200, restMs: 800, swingMs: 200 });
/** Where the model stands in the HELLO clip. */
export const HELLO_AT = { x: CLIP_WIDTH / 2 + 20, y: 250, head: 52 } as const;

/**
 * Writes `frames` frames, each the background with `paint` over it and noise. The background
 * is a plain wall (the templates' grey) or, with `cluttered`, the benchmark's clutter.
 */
export function writeGestureClip(path: string, frames: number, paint: (r: Raster, k: number) => void, opts: { seed?: number; cluttered?: boolean; fps?: number } = {}): void {
  const W = CLIP_WIDTH, H = CLIP_HEIGHT;
  const random = mulberry32(opts.seed ?? 7);
  const background = new Raster(W, H);
  if (opts.cluttered) clutter(background, random);
  else background.fill(TEMPLATE_BACKGROUND);
  const fd = openSync(path, 'w');
  try {
    writeSync(fd, y4mHeader(W, H, opts.fps ?? CLIP_FPS));
    const buf = new Uint8Array(y4mFrameBytes(W, H));
    const r = new Raster(W, H);
    for (let k = 0; k < frames; k++) {
      r.rgba.set(background.rgba);
      paint(r, k);
      r.addNoise(4, random);
      writeSync(fd, y4mFrame(r.rgba, W, H, buf));
    }
  } finally {
    closeSync(fd);
  }
}

/** The Vitruvian model spelling HELLO once (the fake webcam loops it). */
export function writeHelloClip(path: string, opts: { cluttered?: boolean; at?: Omit<VitruvianPlacement, 'right' | 'left'>; fps?: number } = {}): void {
  const fps = opts.fps ?? CLIP_FPS;
  const frames = Math.ceil((HELLO_WORD.durationMs / 1000) * fps);
  const at = opts.at ?? HELLO_AT;
  writeGestureClip(path, frames, (r, k) => renderBody(r, VITRUVIAN, { ...at, ...HELLO_WORD.at((k * 1000) / fps) }), opts);
}

/**
 * HELLO, then the letter H seen in a mirror (the frames flipped left to right: a sign that is no
 * sign itself, read as H mirrored), then the rest: for reading a file, where every frame counts.
 */
export function writeHelloMirroredClip(path: string): number {
  const hello = Math.ceil((HELLO_WORD.durationMs / 1000) * CLIP_FPS);
  const tail = Math.ceil(1.6 * CLIP_FPS);
  const H = semaphorePose('H');
  writeGestureClip(path, hello + 2 * tail, (r, k) => {
    if (k < hello) renderBody(r, VITRUVIAN, { ...HELLO_AT, ...HELLO_WORD.at((k * 1000) / CLIP_FPS) });
    else if (k < hello + tail) {
      renderBody(r, VITRUVIAN, { ...HELLO_AT, right: H.right, left: H.left });
      flipRows(r);
    } else renderBody(r, VITRUVIAN, { ...HELLO_AT, ...HELLO_WORD.at(0) });
  });
  return hello + 2 * tail;
}

/** Mirrors a raster left to right (the scene seen in a mirror). */
function flipRows(r: Raster): void {
  const px = new Uint32Array(r.rgba.buffer, r.rgba.byteOffset, r.width * r.height);
  for (let y = 0; y < r.height; y++) px.subarray(y * r.width, (y + 1) * r.width).reverse();
}
