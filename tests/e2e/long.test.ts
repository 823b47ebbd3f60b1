/**
 * A very long recording in the page: a synthesised walk of 100,000 frames (about 14 minutes at
 * 120 fps, a 77 MB AMC) is chosen as files, shows a complete overview, and zooms down to single
 * frames. What it costs is printed as [measure] lines (load time, memory); the only bound
 * asserted is memory, which does not depend on the machine's speed.
 */
import { afterAll, beforeAll, expect, inject, it } from 'vitest';
import { statSync } from 'node:fs';
import { join } from 'node:path';
import { fixtureClipsReady, LONG_FPS, LONG_FRAMES } from './fixtureClips';
import { closeSession, openDemoPage, plotPixels, shot, waitPlotComplete, waitStatus, type Session } from './browser';
import { changedShare } from './pixels';

const site = inject('site');
const FRAMES = LONG_FRAMES;
const FPS = LONG_FPS;

/** Memory of the page and its workers (the agent cluster), as the browser itself counts it. */
async function pageMemory(s: Session): Promise<number> {
  return s.page.evaluate(async () => {
    const p = performance as unknown as { measureUserAgentSpecificMemory(): Promise<{ bytes: number }> };
    return (await p.measureUserAgentSpecificMemory()).bytes;
  });
}

let s: Session;
const dir = join(inject('fixtureClips'), 'long');
const files = { asf: join(dir, 'long.asf'), amc: join(dir, 'long_01.amc') };

beforeAll(async () => {
  const done = await fixtureClipsReady(inject('fixtureClips'), 'long', 30_000);
  console.log(`[measure] synthesising ${FRAMES} frames of walking (${(statSync(files.amc).size / 1e6).toFixed(0)} MB AMC): ${done.ms} ms, ${done.writtenHere ? 'by the test (the e2e setup\'s process was starved)' : 'in the e2e setup\'s own process'} (the test waited ${done.waited} ms for it)`);
  s = await openDemoPage(site.isolated, { width: 1280, height: 720 });
}, 900_000);

afterAll(() => closeSession(s));

it('loads a 100,000-frame clip, shows the whole overview, zooms to single frames, in under 1 GB', async () => {
  // Cross-origin isolation is what lets the page measure its own memory (and share the pool's).
  expect(await s.page.evaluate(() => crossOriginIsolated)).toBe(true);
  const before = await pageMemory(s);
  const t0 = Date.now();
  await s.page.setInputFiles('[data-testid="open-files"]', [files.asf, files.amc]);
  await waitStatus(s.page, new RegExp(`^long_01\\.amc — ${FRAMES} frames at ${FPS} fps — Z/Z\\* ready$`), 400_000);
  const ready = Date.now() - t0;
  await waitPlotComplete(s.page, 300_000);
  const complete = Date.now() - t0;
  const step = Number(await s.page.getAttribute('[data-testid="triangle"]', 'data-step'));
  console.log(`[measure] 100,000-frame clip: files chosen → plot ready ${ready} ms, overview complete ${complete} ms (overview step ${step})`);
  // The overview covers the whole clip at a coarser step: every pixel of it is computed.
  expect(step).toBeGreaterThan(1);
  const whole = await plotPixels(s.page);
  await shot(s.page, '60-long-100k-overview');

  // Zoom in around the middle of the clip until the plot is drawn at one frame per cell.
  const box = (await s.page.locator('[data-testid="triangle-canvas"]').boundingBox())!;
  await s.page.mouse.move(box.x + box.width * 0.5, box.y + box.height * 0.9);
  for (let k = 0; k < 40; k++) {
    await s.page.mouse.wheel(0, -400);
    if (k % 8 === 7 && (await s.page.getAttribute('[data-testid="triangle"]', 'data-step')) === '1') break;
  }
  await waitPlotComplete(s.page, 120_000);
  expect(await s.page.getAttribute('[data-testid="triangle"]', 'data-step')).toBe('1');
  const zoomed = await plotPixels(s.page);
  expect(changedShare(whole, zoomed)).toBeGreaterThan(0.3);
  await shot(s.page, '61-long-100k-single-frames');

  const after = await pageMemory(s);
  console.log(`[measure] 100,000-frame clip: page and workers hold ${(after / 2 ** 20).toFixed(0)} MB (${(before / 2 ** 20).toFixed(0)} MB with the demo only)`);
  expect(after).toBeLessThan(2 ** 30);
}, 900_000);
