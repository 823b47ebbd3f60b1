/**
 * "Drive a sprite" in the camera panel, end to end: Chromium's fake webcam plays the synthetic
 * performer (at 15 frames a second, which a loaded machine keeps up with: the graph of a
 * recording with many frames dropped is too thin to steer in depth) swaying sideways and
 * walking toward and away from the camera while raising both
 * arms; after a recording and its motion graph, the body images are walked toward a target
 * typed into the form, then toward one clicked on the stage off the x axis (farther from the
 * camera). Ground truth: the targets themselves — where the sprite stands on the floor
 * (data-sprite-x, data-sprite-z) must end within reach of each (a 24th of the picture's width),
 * though the performer never moved more than 12 % of the width from the middle nor its feet
 * more than 8 % of the height. How long it takes is not asserted.
 */
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, expect, inject, it } from 'vitest';
import type { Performance } from '../../src/camera/figure';
import { ARTIFACTS, closeSession, openBrowser, type Session } from './browser';
import { takeCleanBackground, writeFakeWebcam } from './fakeWebcam';

const PERF: Performance = { width: 640, height: 480, fps: 15, emptyFrames: 45, symmetricFrames: 240, oneArmFrames: 0, depth: 0.08 };
const REACH = PERF.width / 24;
/** Frames recorded: most of one loop of the clip. */
const RECORDED = 200;

let work = '';
let s: Session;

beforeAll(async () => {
  work = mkdtempSync(join(tmpdir(), 'pp-sprite-'));
  const y4m = join(work, 'sway.y4m');
  writeFakeWebcam(y4m, PERF);
  s = await openBrowser({ width: 1280, height: 1000 }, {
    args: ['--use-fake-ui-for-media-stream', '--use-fake-device-for-media-stream', `--use-file-for-fake-video-capture=${y4m}`],
  });
}, 180_000);

afterAll(async () => {
  if (s) await closeSession(s);
  if (work) rmSync(work, { recursive: true, force: true });
});

const sprite = (page: Page) => page.$eval('[data-testid="sprite-panel"]', (e) => ({ ...(e as HTMLElement).dataset }) as Record<string, string>);

async function walkDone(page: Page): Promise<Record<string, string>> {
  await page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="sprite-panel"]')?.dataset.state === 'done', undefined, { timeout: 90_000, polling: 100 });
  return sprite(page);
}

it('walks the recording’s body images to a typed target and to a clicked one', { timeout: 400_000 }, async () => {
  const { page } = s;
  await page.goto(inject('site').isolated);
  await page.fill('[data-testid="countdown"]', '0');
  await page.click('[data-testid="camera-start"]');
  await page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="camera-panel"]')?.dataset.state === 'live', undefined, { timeout: 30_000 });
  expect(await takeCleanBackground(page, PERF)).toBeLessThan(10);
  await page.waitForFunction((n) => Number(document.querySelector<HTMLElement>('[data-testid="camera-panel"]')?.dataset.frames) >= n, RECORDED, { timeout: 240_000, polling: 100 });
  await page.click('[data-testid="camera-stop"]');
  await page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="camera-panel"]')?.dataset.state === 'idle', undefined, { timeout: 10_000 });

  // No sprite before a motion graph has been read.
  expect(await page.isVisible('[data-testid="sprite-panel"]')).toBe(false);
  await page.click('[data-testid="camera-graph"]');
  // The graph is read in the graph worker, then the sprite's paths are built: either ends in a
  // status (generous: the machine may be loaded), shown whole if it is not the ready one.
  await page.waitForFunction(() => /^(Ready: \d+ paths|The sprite cannot be driven)/.test(document.querySelector('[data-testid="sprite-status"]')?.textContent ?? ''), undefined, { timeout: 180_000, polling: 100 });
  const ready = (await page.textContent('[data-testid="sprite-status"]')) ?? '';
  console.log(`[sprite e2e] ${ready} (recorded ${(await page.getAttribute('[data-testid="camera-panel"]', 'data-frames'))} frames, ${(await page.getAttribute('[data-testid="camera-panel"]', 'data-dropped'))} dropped)`);
  expect(ready).toMatch(/^Ready: \d+ paths/);
  // The performer walks in depth: the sprite can be steered on the whole floor.
  expect((await sprite(page)).depth).toBe('true');
  expect(await page.textContent('[data-testid="sprite-status"]')).not.toMatch(/only move along x/);

  // The walk is computed before it plays; played 8× faster, it ends the same.
  await page.selectOption('[data-testid="sprite-speed"]', '8');
  // ---- a target typed into the form: half a picture to the right of the start
  const typed = PERF.width / 2;
  await page.fill('[data-testid="sprite-x"]', String(typed));
  await page.click('[data-testid="sprite-go"]');
  await page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="sprite-panel"]')?.dataset.state === 'walking', undefined, { timeout: 10_000, polling: 20 });
  let d = await walkDone(page);
  const status = (await page.textContent('[data-testid="sprite-status"]')) ?? '';
  console.log(`[sprite e2e] to x = ${typed}: ${status}; ends at ${d.spriteX} px`);
  expect(status).toMatch(/^reached target in \d+\.\d s \(\d+ paths?\)$/);
  expect(d.reached).toBe('true');
  expect(Number(d.targetX)).toBe(typed);
  expect(Math.hypot(Number(d.spriteX) - typed, Number(d.spriteZ))).toBeLessThanOrEqual(REACH);
  expect(Number(d.frame)).toBeGreaterThanOrEqual(0);
  await page.locator('[data-testid="sprite-panel"]').scrollIntoViewIfNeeded();
  await page.locator('[data-testid="sprite-panel"]').screenshot({ path: join(ARTIFACTS, 'sprite-typed-target.png') });

  // ---- a target clicked on the stage: a sixth of the stage from its left edge (−1 picture width),
  // 60 % of the way down the picture: above the feet's row, that is farther from the camera
  const canvas = page.locator('[data-testid="sprite-canvas"]');
  const box = (await canvas.boundingBox())!;
  await canvas.click({ position: { x: box.width / 6, y: box.height * 0.6 } });
  d = await walkDone(page);
  const clicked = [Number(d.targetX), Number(d.targetZ)] as const;
  console.log(`[sprite e2e] clicked (${clicked.join(', ')}): ${await page.textContent('[data-testid="sprite-status"]')}; ends at (${d.spriteX}, ${d.spriteZ}) px`);
  // A sixth of a stage three pictures wide, centred on the start: one picture width to the left.
  expect(clicked[0]).toBeCloseTo(-PERF.width, -1);
  // The feet stand at 78 % of the picture's height (±8 %): 60 % is 58–134 px farther away.
  expect(clicked[1]).toBeGreaterThan(0.18 * PERF.height - 0.08 * PERF.height - 2);
  expect(clicked[1]).toBeLessThan(0.18 * PERF.height + 0.08 * PERF.height + 2);
  expect(Number(await page.inputValue('[data-testid="sprite-x"]'))).toBeCloseTo(clicked[0], 0);
  expect(Number(await page.inputValue('[data-testid="sprite-z"]'))).toBe(clicked[1]);
  expect(d.reached).toBe('true');
  expect(Math.hypot(Number(d.spriteX) - clicked[0], Number(d.spriteZ) - clicked[1])).toBeLessThanOrEqual(REACH);
  await page.locator('[data-testid="sprite-panel"]').screenshot({ path: join(ARTIFACTS, 'sprite-clicked-target.png') });

  // ---- a bad target is refused by name, and the sprite stays where it is
  await page.fill('[data-testid="sprite-x"]', 'far');
  await page.click('[data-testid="sprite-go"]');
  expect(await page.textContent('[data-testid="sprite-status"]')).toMatch(/target x expects a number/);
  expect(await page.getAttribute('[data-testid="sprite-x"]', 'aria-invalid')).toBe('true');
  expect((await sprite(page)).spriteX).toBe(d.spriteX);
});
