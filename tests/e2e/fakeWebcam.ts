/**
 * Chromium's fake webcam for the camera tests: a .y4m of the synthetic performer
 * (src/camera/figure.ts) that Chromium plays in a loop, and a wait for the empty scene in it
 * (where the background is taken, as a person steps out of view).
 */
import { closeSync, openSync, writeSync } from 'node:fs';
import type { Page } from 'playwright-core';
import { backgroundImage, figureFrame, performancePose, type Performance } from '../../src/camera/figure';
import { y4mFrame, y4mHeader } from '../../src/camera/y4m';

/** Frames in one loop of the performance. */
export const performanceFrames = (p: Performance) => p.emptyFrames + p.symmetricFrames + p.oneArmFrames;

/** Writes the performance as a .y4m, sensor noise seeded per frame. */
export function writeFakeWebcam(path: string, p: Performance): void {
  const bg = backgroundImage(p.width, p.height);
  const fd = openSync(path, 'w');
  writeSync(fd, y4mHeader(p.width, p.height, p.fps));
  const buf = new Uint8Array(p.width * p.height * 3 / 2 + 6);
  for (let k = 0; k < performanceFrames(p); k++) writeSync(fd, y4mFrame(figureFrame(performancePose(p, k), p.width, p.height, bg, 3, k + 1), p.width, p.height, buf));
  closeSync(fd);
}

/** A 64 × 48 picture of the empty scene, to recognise it in the camera's picture. */
function smallBackground(p: Performance): number[] {
  const bg = backgroundImage(p.width, p.height);
  const out: number[] = [];
  const sx = p.width / 64, sy = p.height / 48;
  for (let y = 0; y < 48; y++) for (let x = 0; x < 64; x++) {
    const q = (Math.floor((y + 0.5) * sy) * p.width + Math.floor((x + 0.5) * sx)) * 4;
    out.push(bg[q]!, bg[q + 1]!, bg[q + 2]!);
  }
  return out;
}

/**
 * Waits until the video shows the empty scene; with `fresh`, until it has just become empty
 * (the clip looped), so the whole empty stretch is ahead.
 */
export async function waitForEmptyScene(page: Page, p: Performance, fresh: boolean): Promise<void> {
  await page.evaluate(async ([ref, needTransition, w, h]) => {
    const v = document.querySelector<HTMLVideoElement>('[data-testid="camera-video"]')!;
    const c = document.createElement('canvas');
    c.width = w; c.height = h;
    const g = c.getContext('2d', { willReadFrequently: true })!;
    const sx = w / 64, sy = h / 48;
    let sawFigure = !needTransition;
    const t0 = performance.now();
    for (;;) {
      g.drawImage(v, 0, 0, w, h);
      const d = g.getImageData(0, 0, w, h).data;
      let diff = 0;
      for (let y = 0, k = 0; y < 48; y++) for (let x = 0; x < 64; x++, k += 3) {
        const q = (Math.floor((y + 0.5) * sy) * w + Math.floor((x + 0.5) * sx)) * 4;
        diff += Math.abs(d[q]! - ref[k]!) + Math.abs(d[q + 1]! - ref[k + 1]!) + Math.abs(d[q + 2]! - ref[k + 2]!);
      }
      const empty = diff / (64 * 48 * 3) < 3;
      if (!empty) sawFigure = true;
      else if (sawFigure) return;
      if (performance.now() - t0 > 30_000) throw new Error('the camera never showed the empty scene');
      await new Promise((r) => setTimeout(r, 20));
    }
  }, [smallBackground(p), fresh, p.width, p.height] as const);
}

/**
 * Takes the background as a person stepping out of view would: when the camera shows the empty
 * scene, up to three times until it is clean (noise under 10 grey levels). Returns the noise.
 */
export async function takeCleanBackground(page: Page, p: Performance): Promise<number> {
  let noise = Infinity;
  for (let attempt = 0; attempt < 3 && noise >= 10; attempt++) {
    await waitForEmptyScene(page, p, attempt > 0);
    await page.click('[data-testid="capture-background"]');
    await page.waitForFunction((n) => {
      const d = document.querySelector<HTMLElement>('[data-testid="camera-panel"]')!.dataset;
      return d.background === 'set' && d.backgroundCount === String(n);
    }, attempt + 1, { timeout: 60_000, polling: 50 });
    noise = Number(await page.$eval('[data-testid="camera-panel"]', (e) => (e as HTMLElement).dataset.noise));
  }
  return noise;
}
