/**
 * Playback bench: the page's frame cost while playing a 100,000-frame clip against a
 * 1,000-frame one (synthetic walking at 200 fps: the synthesiser makes up to 600 s), each at fit view and zoomed in to a few pixels
 * per frame, with the root trail on and off. Headless Chromium (the system /usr/bin/chromium)
 * on the built site (`npm run build` first, or PP_BENCH_DIST=folder).
 *
 * Measured per case: the mean interval between animation frames over 240 frames of playback
 * (what a viewer sees as fps; 16.7 ms when the page keeps up) and the stick figure's own
 * render time. The ratio long / short, per case, says whether per-frame work grows with the
 * clip's length (1 = it does not). The last line is the largest ratio of the four cases.
 */
import { mkdtempSync, rmSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium, type Page } from 'playwright-core';
import { synthesize } from '../src/mocap/synth';
import { serveStatic } from '../tests/e2e/server';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const DIST = process.env.PP_BENCH_DIST ? resolve(process.env.PP_BENCH_DIST) : join(ROOT, 'dist');
const log = (s = '') => process.stdout.write(s + '\n');
const FRAMES = 240;
/** The synthesiser makes at most 600 s: 100,000 frames at 200 fps (both clips at that rate). */
const FPS = 200;

if (!existsSync(join(DIST, 'index.html'))) {
  log(`no built site at ${DIST}: run \`npm run build\` first`);
  process.exit(1);
}

interface Sample { intervalMs: number; p95Ms: number; renderMs: number }

async function waitFor(page: Page, fn: string, timeout = 600_000): Promise<void> {
  await page.waitForFunction(fn, undefined, { timeout, polling: 200 });
}

/** Plays for FRAMES animation frames from the middle of the clip; returns the frame intervals. */
async function measure(page: Page): Promise<Sample> {
  // A string, not a function: tsx's helpers (keepNames) do not exist in the page.
  const r = await page.evaluate(`new Promise((done) => {
    const fig = document.querySelector('[data-testid="figure"]');
    const dts = [];
    const renders = [];
    let last = -1;
    function tick(now) {
      if (last >= 0) { dts.push(now - last); renders.push(Number(fig.dataset.renderMs || 0)); }
      last = now;
      if (dts.length < ${FRAMES}) requestAnimationFrame(tick); else done({ dts, renders });
    }
    requestAnimationFrame(tick);
  })`) as { dts: number[]; renders: number[] };
  const sorted = [...r.dts].sort((a, b) => a - b);
  const mean = (a: number[]) => a.reduce((x, y) => x + y, 0) / a.length;
  return { intervalMs: mean(r.dts), p95Ms: sorted[Math.floor(sorted.length * 0.95)]!, renderMs: mean(r.renders) };
}

/** Frames across the plot, from the frame axis's tick labels. */
async function framesShown(page: Page): Promise<number> {
  return page.evaluate(() => {
    const ticks = [...document.querySelectorAll('#plot-host .axis-frames .tick')].map((t) => ({
      f: Number(t.textContent), x: t.querySelector('line')!.getBoundingClientRect().x,
    })).filter((t) => Number.isFinite(t.f));
    const a = ticks[0]!, z = ticks[ticks.length - 1]!;
    const w = document.querySelector('#plot-host [data-testid="triangle-canvas"]')!.getBoundingClientRect().width;
    return (w * (z.f - a.f)) / (z.x - a.x);
  });
}

async function run(page: Page, n: number, dir: string): Promise<Map<string, Sample>> {
  const t0 = Date.now();
  const synth = synthesize('walking', { duration: n / FPS + 0.001, fps: FPS });
  const asf = join(dir, `bench${n}.asf`);
  const amc = join(dir, `bench${n}.amc`);
  writeFileSync(asf, synth.asf);
  writeFileSync(amc, synth.amc);
  await page.setInputFiles('[data-testid="open-files"]', [asf, amc]);
  await waitFor(page, `/^bench${n}\\.amc — ${synth.nFrames} frames .* ready$/.test(document.querySelector('[data-testid="status"]').textContent)`);
  await waitFor(page, `document.querySelector('#graph-panel').dataset.state === 'done' || document.querySelector('#graph-panel').dataset.state === 'error'`);
  log(`  ${synth.nFrames} frames: synthesised, read, plotted and analysed in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
  const out = new Map<string, Sample>();
  for (const view of ['fit', 'zoomed'] as const) {
    await page.click('[data-testid="zoom-reset"]');
    // Start in the middle of the clip.
    await page.$eval('[data-testid="scrubber"]', (el, f) => {
      const s = el as HTMLInputElement; s.value = String(f); s.dispatchEvent(new Event('input', { bubbles: true }));
    }, Math.floor(synth.nFrames / 2));
    if (view === 'zoomed') {
      await page.click('header .brand');
      for (let k = 0; k < 40 && (await framesShown(page)) > 150; k++) await page.keyboard.press('+');
    }
    for (const trail of [true, false]) {
      await page.setChecked('[data-testid="root-trail"]', trail);
      await page.click('header .brand');
      await page.keyboard.press(' ');
      await page.waitForTimeout(300);
      const s = await measure(page);
      await page.keyboard.press(' ');
      const name = `${view}, trail ${trail ? 'on' : 'off'}`;
      out.set(name, s);
      log(`  ${String(synth.nFrames).padStart(6)} frames, ${name.padEnd(16)} frame ${s.intervalMs.toFixed(1)} ms (${(1000 / s.intervalMs).toFixed(0)} fps), p95 ${s.p95Ms.toFixed(1)} ms, figure render ${s.renderMs.toFixed(2)} ms${view === 'zoomed' ? ` · ${(await framesShown(page)).toFixed(0)} frames across` : ''}`);
    }
  }
  return out;
}

const dir = mkdtempSync(join(tmpdir(), 'pp-bench-playback-'));
const server = await serveStatic(DIST, { isolation: true });
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
  await page.goto(server.url);
  await waitFor(page, `/ready$/.test(document.querySelector('[data-testid="status"]').textContent)`);
  log('Playback frame cost, synthetic walking at 200 fps, 1× speed, 1440×900 headless Chromium:');
  const short = await run(page, 1_000, dir);
  const long = await run(page, 100_000, dir);
  let worst = 0;
  for (const [name, s] of short) {
    const l = long.get(name)!;
    const ratio = l.intervalMs / s.intervalMs;
    worst = Math.max(worst, ratio);
    log(`  ${name.padEnd(16)} 100,000 / 1,000 frames: frame ${ratio.toFixed(2)}×, figure render ${(l.renderMs / Math.max(1e-3, s.renderMs)).toFixed(2)}×`);
  }
  log(`playback frame cost ratio 100,000 / 1,000 frames (worst of fit/zoomed × trail on/off): ${worst.toFixed(2)}`);
} finally {
  await browser.close();
  await server.close();
  rmSync(dir, { recursive: true, force: true });
}
