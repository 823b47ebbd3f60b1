/**
 * Live gesture speed in Node (docs/gestures.md §13): 640 × 480 footage of the second body model
 * spelling HELLO over clutter, through the gesture session frame by frame, with face tracking
 * (the live setting) and, as the baseline of the same run, with a full face detection on every
 * frame. Prints frames a second and the mean time of each stage; the ratio tracking/baseline
 * is the number to compare between machines. Node's opencv.js is the same WebAssembly the page
 * runs, without the frame transfer and the drawing.
 *
 *   npx tsx bench/gesturesSession.ts [--frames N]
 */
import { loadFaceCascade } from '../src/gestures/faces';
import { Raster } from '../src/gestures/paint';
import { GestureSession } from '../src/gestures/session';
import { SpelledWord } from '../src/gestures/spelling';
import { renderBody } from '../src/gestures/vitruvian';
import { mulberry32 } from '../src/mocap/synth/noise';
import { loadOpencvNode, readFaceCascade } from '../src/node/gesturesNode';
import { clutter, SCENE_SKIN_TONES, secondModel } from './gestureScenes';

const W = 640;
const H = 480;
const FPS = 15;
const k = process.argv.indexOf('--frames');
const limit = Math.max(10, Number(k >= 0 ? process.argv[k + 1] : 120) || 120);

// The footage, rendered first so that only the pipeline is timed.
const random = mulberry32(5);
const background = new Raster(W, H);
clutter(background, random);
const model = secondModel(random, SCENE_SKIN_TONES[0]!);
const word = new SpelledWord('HELLO');
const frames: Uint8ClampedArray[] = [];
for (let t = 0; t <= word.durationMs && frames.length < limit; t += 1000 / FPS) {
  const r = new Raster(W, H);
  r.rgba.set(background.rgba);
  renderBody(r, model, { x: W / 2, y: 250, head: 52, ...word.at(t) });
  r.addNoise(6, random);
  frames.push(r.rgba);
}

const { cv } = await loadOpencvNode();
const cascade = loadFaceCascade(cv, readFaceCascade());

function run(detectEveryFrame: boolean): { fps: number; stages: Record<string, number>; text: string } {
  const session = new GestureSession(cv, cascade, W, H, { detectEveryFrame });
  const stages = { face: 0, skin: 0, blobs: 0, state: 0 };
  const t0 = performance.now();
  frames.forEach((f, i) => {
    const s = session.step(f, (i * 1000) / FPS);
    for (const key of Object.keys(stages) as (keyof typeof stages)[]) stages[key] += s.frame.timings[key];
  });
  const ms = performance.now() - t0;
  const text = session.text;
  session.delete();
  for (const key of Object.keys(stages) as (keyof typeof stages)[]) stages[key] /= frames.length;
  return { fps: (1000 * frames.length) / ms, stages, text };
}

const baseline = run(true);
const tracked = run(false);
const show = (name: string, r: typeof baseline) =>
  console.log(`${name.padEnd(28)} ${r.fps.toFixed(1)} frames/s; per frame: ${Object.entries(r.stages).map(([s, v]) => `${s} ${v.toFixed(1)} ms`).join(', ')}; read "${r.text}"`);
console.log(`${frames.length} frames of ${W} × ${H} (HELLO at ${FPS} frames/s)`);
show('full detection every frame', baseline);
show('tracked (live)', tracked);
console.log(`live speed-up over full detection: ${(tracked.fps / baseline.fps).toFixed(2)}×`);
