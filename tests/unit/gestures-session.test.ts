/**
 * The live half of the gestures without a browser (docs/gestures.md §13): footage of a body
 * spelling HELLO in flag semaphore — the benchmark's second body model, not the templates', in
 * front of a still cluttered background with pixel noise — through the tracking pipeline and
 * the recogniser, frame by frame in time order. The text must read HELLO.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { clutter, SCENE_SKIN_TONES, secondModel } from '../../bench/gestureScenes';
import type { GesturesCv as Cv } from '../../src/gestures/opencvGestures';
import { loadFaceCascade } from '../../src/gestures/faces';
import { Raster } from '../../src/gestures/paint';
import { GestureSession } from '../../src/gestures/session';
import { SpelledWord, wordSymbols } from '../../src/gestures/spelling';
import { shippedSemaphoreTemplates } from '../../src/gestures/templates';
import { renderBody } from '../../src/gestures/vitruvian';
import { mulberry32 } from '../../src/mocap/synth/noise';
import { loadOpencvNode, readFaceCascade } from '../../src/node/gesturesNode';

const W = 640;
const H = 480;

describe('a spelled word as timed arm positions', () => {
  it('holds each letter, rests between letters, swings in between', () => {
    const word = new SpelledWord('HELLO', { holdMs: 900, restMs: 500, swingMs: 200 });
    expect(word.symbols).toEqual(['rest', 'H', 'rest', 'E', 'rest', 'L', 'rest', 'L', 'rest', 'O', 'rest']);
    expect(word.durationMs).toBe(6 * 500 + 5 * 900 + 10 * 200);
    expect(word.at(250)).toMatchObject({ symbol: 'rest', right: 270, left: 270 });
    expect(word.at(700 + 450)).toMatchObject({ symbol: 'H', right: 225, left: 180 });
    expect(word.at(600).symbol).toBeNull();
    expect(() => wordSymbols('HELL0')).toThrow(/not a letter/);
  });
});

describe('a live session spells HELLO from rendered footage', () => {
  let cv: Cv;
  let session: GestureSession;
  beforeAll(async () => {
    ({ cv } = await loadOpencvNode());
    // The shipped templates (the same renders, tests/unit/gestures-semaphore.test.ts checks).
    session = new GestureSession(cv, loadFaceCascade(cv, readFaceCascade()), W, H, {}, {}, shippedSemaphoreTemplates());
  }, 300_000);
  afterAll(() => session?.delete());

  it('reads H, E, L, L, O at 12 frames a second', { timeout: 600_000 }, () => {
    const random = mulberry32(5);
    const background = new Raster(W, H);
    clutter(background, random);
    const model = secondModel(random, SCENE_SKIN_TONES[1]!);
    const word = new SpelledWord('HELLO');
    const frame = new Raster(W, H);
    const statuses = new Map<string, number>();
    for (let t = 0; t <= word.durationMs; t += 1000 / 12) {
      frame.rgba.set(background.rgba);
      renderBody(frame, model, { x: W / 2 + 20, y: 250, head: 52, ...word.at(t) });
      frame.addNoise(6, random);
      const step = session.step(frame.rgba, t);
      statuses.set(step.frame.status, (statuses.get(step.frame.status) ?? 0) + 1);
    }
    console.log(`frames by status: ${[...statuses].map(([k, v]) => `${k} ${v}`).join(', ')}; read: ${session.events.map((e) => e.symbol).join(' ')}`);
    expect(session.text).toBe('HELLO');
    expect(session.events.every((e) => !e.mirrored)).toBe(true);
  });
});
