/**
 * The camera's plots on a real video (../shared/data/video): the whole-recording plot spans
 * the recording and nothing else at fit view, its read-out speaks of body images (there is no
 * figure there).
 */
import { afterAll, beforeAll, expect, inject, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { dataPath, describeData } from '../dataDir';
import { closeSession, openDemoPage, shot, type Session } from './browser';

const site = inject('site');
let s: Session;

describeData('the camera\'s plots on a real video', () => {
  beforeAll(async () => {
    s = await openDemoPage(site.isolated, { width: 1440, height: 900 });
  });
  afterAll(() => closeSession(s));

  it('frames the whole recording on its own span, with a read-out about body images', { timeout: 240_000 }, async () => {
    await s.page.setInputFiles('[data-testid="video-file"]', { name: 'short_hamilton_clip.mp4', mimeType: 'video/mp4', buffer: readFileSync(dataPath('video', 'short_hamilton_clip.mp4')) });
    await s.page.waitForFunction(() => {
      const p = document.querySelector<HTMLElement>('[data-testid="camera-panel"]')!;
      return p.dataset.videoDone === 'true' && Number(p.dataset.fullPlot) > 0;
    }, undefined, { timeout: 200_000, polling: 250 });
    const n = Number(await s.page.getAttribute('[data-testid="camera-panel"]', 'data-full-plot'));
    const full = s.page.locator('[data-testid="camera-panel"] [data-testid="triangle"]');
    await full.scrollIntoViewIfNeeded();
    await s.page.waitForTimeout(500);
    const ticks = await full.locator('.axis-frames .tick').evaluateAll((ts) => ts.map((t) => Number(t.textContent)).filter(Number.isFinite));
    expect(ticks.length).toBeGreaterThan(1);
    expect(Math.min(...ticks), 'no frames before the recording').toBeGreaterThanOrEqual(0);
    expect(Math.max(...ticks), 'no frames after it').toBeLessThanOrEqual(n);
    // The triangle fills its plot: the canvas is twice as wide as tall, its base the recording.
    const c = (await full.locator('[data-testid="triangle-canvas"]').boundingBox())!;
    expect(c.width / c.height).toBeCloseTo(2, 1);
    const seconds = await full.locator('.axis-seconds .tick').evaluateAll((ts) => ts.map((t) => Number(t.textContent)).filter(Number.isFinite));
    expect(Math.min(...seconds)).toBeGreaterThanOrEqual(0);
    const readout = await s.page.locator('[data-testid="camera-panel"] [data-testid="hover-readout"]').textContent();
    expect(readout).toMatch(/body images/);
    expect(readout).not.toMatch(/figure/);
    await shot(s.page, '90-camera-whole-recording');
  });
});
