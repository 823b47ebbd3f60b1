/**
 * Live gesture speed in headless Chromium (docs/gestures.md §17): the site, served locally,
 * reads the Vitruvian model spelling HELLO at 640 × 480 from Chromium's fake webcam (the
 * end-to-end test's footage, bench/gestureClips.ts) in the camera panel's Gestures mode, face
 * detection and tracking included, for a while; then prints the frames read a second, the
 * drops, the worker's stage timings (face, skin, blobs, particles, recogniser) and the text
 * read. As the baseline of the same run, the same footage goes through the gesture session in
 * Node (no browser, no frame transfer, no drawing); the ratio is the number to compare between
 * machines. The last line is `gestures live: X fps at 640 × 480`.
 *
 *   npm run bench:gestures-live [-- --seconds 40] [--no-build]   (--no-build serves dist/)
 */
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { loadFaceCascade } from '../src/gestures/faces';
import { Raster } from '../src/gestures/paint';
import { GestureSession } from '../src/gestures/session';
import { TEMPLATE_BACKGROUND } from '../src/gestures/templates';
import { renderBody, VITRUVIAN } from '../src/gestures/vitruvian';
import { mulberry32 } from '../src/mocap/synth/noise';
import { loadOpencvNode, readFaceCascade } from '../src/node/gesturesNode';
import { PROJECT_ROOT } from '../tests/dataDir';
import { serveStatic } from '../tests/e2e/server';
import { CLIP_HEIGHT as H, CLIP_WIDTH as W, HELLO_AT, HELLO_WORD, writeHelloClip } from './gestureClips';

const arg = (name: string) => process.argv.indexOf(name);
const k = arg('--seconds');
const SECONDS = Math.max(5, Number(k >= 0 ? process.argv[k + 1] : 30) || 30);
/** The fake webcam's rate: above the target, so that the source is not what limits the figure. */
const SOURCE_FPS = 30;
const STAGES = ['msFace', 'msSkin', 'msBlobs', 'msParticles', 'msRecogniser', 'msConvert', 'msWorker', 'msPage'] as const;

const scratch = mkdtempSync(join(tmpdir(), 'pp-gestures-live-'));
try {
  let dist = join(PROJECT_ROOT, 'dist');
  if (arg('--no-build') < 0 || !existsSync(join(dist, 'index.html'))) {
    dist = join(scratch, 'dist');
    const env = { ...process.env, NODE_ENV: 'production' };
    execFileSync(process.execPath, [join(PROJECT_ROOT, 'scripts', 'build-wasm.mjs')], { cwd: PROJECT_ROOT, env, stdio: ['ignore', 'ignore', 'inherit'] });
    execFileSync(process.execPath, [join(PROJECT_ROOT, 'node_modules', 'vite', 'bin', 'vite.js'), 'build', '--logLevel', 'error', '--outDir', dist, '--emptyOutDir'], { cwd: PROJECT_ROOT, env, stdio: ['ignore', 'ignore', 'inherit'] });
  }
  const y4m = join(scratch, 'hello.y4m');
  writeHelloClip(y4m, { fps: SOURCE_FPS });

  // ---- the baseline: the same footage through the session in Node
  const { cv } = await loadOpencvNode();
  const session = new GestureSession(cv, loadFaceCascade(cv, readFaceCascade()), W, H);
  const frames: Uint8ClampedArray[] = [];
  const random = mulberry32(7);
  for (let t = 0; t <= HELLO_WORD.durationMs; t += 1000 / SOURCE_FPS) {
    const r = new Raster(W, H);
    r.fill(TEMPLATE_BACKGROUND);
    renderBody(r, VITRUVIAN, { ...HELLO_AT, ...HELLO_WORD.at(t) });
    r.addNoise(4, random);
    frames.push(r.rgba);
  }
  const t0 = performance.now();
  frames.forEach((f, i) => session.step(f, (i * 1000) / SOURCE_FPS));
  const nodeFps = (1000 * frames.length) / (performance.now() - t0);
  session.delete();

  // ---- the page
  const server = await serveStatic(dist, { isolation: true });
  const profile = join(scratch, 'profile');
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 1280, height: 900 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--use-fake-ui-for-media-stream', '--use-fake-device-for-media-stream', `--use-file-for-fake-video-capture=${y4m}`],
  });
  try {
    const page = context.pages()[0] ?? await context.newPage();
    await page.goto(server.url);
    await page.check('[data-testid="camera-mode-gestures"]');
    const tStart = Date.now();
    await page.click('[data-testid="gesture-start"]');
    const data = () => page.evaluate(() => ({ ...document.querySelector<HTMLElement>('[data-testid="gesture-panel"]')!.dataset }));
    await page.waitForFunction(() => Number(document.querySelector<HTMLElement>('[data-testid="gesture-panel"]')?.dataset.frames) >= 1, undefined, { timeout: 300_000, polling: 100 });
    const started = await data();
    const startMs = Date.now() - tStart;
    // Samples every half second: the panel's fps (last 2 s) and its smoothed stage timings.
    const samples: Record<string, string | undefined>[] = [];
    const f0 = Number(started.frames);
    const d0 = Number(started.dropped ?? 0);
    const tRun = Date.now();
    while (Date.now() - tRun < SECONDS * 1000) {
      await page.waitForTimeout(500);
      samples.push(await data());
    }
    const end = samples[samples.length - 1]!;
    const seconds = (Date.now() - tRun) / 1000;
    const read = Number(end.frames) - f0;
    const dropped = Number(end.dropped) - d0;
    const mean = (key: string) => samples.reduce((s, x) => s + Number(x[key] ?? 0), 0) / samples.length;
    const fps = read / seconds;
    console.log(`${W} × ${H} fake webcam at ${SOURCE_FPS} frames/s (HELLO, looped), ${seconds.toFixed(0)} s after the first frame; started in ${(startMs / 1000).toFixed(1)} s (opencv.js, cascade, templates: ${started.msStart} ms in the worker)`);
    console.log(`frames read: ${read} (${fps.toFixed(1)} frames/s; the panel's last-2-s figure averaged ${mean('fps').toFixed(1)}), dropped ${dropped}`);
    console.log(`worker per frame (smoothed, averaged over the run): ${STAGES.map((s) => `${s.slice(2).toLowerCase()} ${mean(s).toFixed(2)} ms`).join(', ')}`);
    console.log(`text read: "${end.text}"; status of the last frame: ${end.status}`);
    console.log(`Node baseline (same session, no browser): ${nodeFps.toFixed(1)} frames/s; browser/Node ${(fps / nodeFps).toFixed(2)}×`);
    console.log(`gestures live: ${fps.toFixed(1)} fps at ${W} × ${H}`);
  } finally {
    await context.close();
    await server.close();
  }
} finally {
  rmSync(scratch, { recursive: true, force: true });
}
