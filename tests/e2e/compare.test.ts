/**
 * "Compare" in the page: two loaded clips against each other, the rectangle of Z/Z* with A's
 * frames across and B's up, the time-warp path and its cost, and the two poses on hover.
 * Ground truth: a clip against itself (its own triangle: a red diagonal, a warp of cost 0 along
 * the diagonal), and the command line's --compare-amc on the same synthesised files.
 */
import { afterAll, beforeAll, expect, inject, it } from 'vitest';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { main as analyze } from '../../src/cli/analyze';
import { synthesize } from '../../src/mocap/synth';
import { closeSession, openDemoPage, shot, waitStatus, type Session } from './browser';

const site = inject('site');
let s: Session;
const dir = mkdtempSync(join(tmpdir(), 'pp-compare-e2e-'));

beforeAll(async () => {
  s = await openDemoPage(site.isolated, { width: 1440, height: 900 });
});

afterAll(() => closeSession(s, dir));

async function compare(a: string, b: string): Promise<Record<string, string>> {
  await s.page.selectOption('[data-testid="compare-a"]', { label: a });
  await s.page.selectOption('[data-testid="compare-b"]', { label: b });
  const before = await s.page.getAttribute('[data-testid="compare-panel"]', 'data-warp-path');
  await s.page.click('[data-testid="compare-go"]');
  await s.page.waitForFunction((old) => {
    const d = document.querySelector<HTMLElement>('[data-testid="compare-panel"]')!.dataset;
    return d.state === 'ready' && d.warpPath !== old;
  }, before, { timeout: 60_000, polling: 100 });
  return s.page.$eval('[data-testid="compare-panel"]', (e) => ({ ...(e as HTMLElement).dataset }) as Record<string, string>);
}

it('compares the demo with itself: a red diagonal and a warp of cost 0 along it', async () => {
  const frames = Number(/(\d+) frames/.exec((await s.page.textContent('[data-testid="status"]')) ?? '')![1]);
  const d = await compare(`walking (${frames} frames)`, `walking (${frames} frames)`);
  expect(Number(d.warpCost)).toBeLessThan(1e-4);
  const steps = d.warpPath!.split(' ').map((p) => p.split(':').map(Number) as [number, number]);
  for (const [a, b] of steps) expect(a).toBe(b);
  expect(steps.at(-1)![0]).toBeGreaterThan(frames - 1 - Number(d.step) - 1);
  // The picture: bright red on the diagonal (D = 0 there), the warp drawn over it in yellow.
  const px = await s.page.$eval('[data-testid="compare-canvas"]', (c) => {
    const cv = c as HTMLCanvasElement;
    const g = cv.getContext('2d')!;
    const { width: w, height: h } = cv;
    const at = (x: number, y: number) => Array.from(g.getImageData(x, y, 1, 1).data);
    // just off the diagonal (the path covers the diagonal itself), and far from it
    return { w, h, near: at(Math.floor(w * 0.5) + 2, h - 1 - Math.floor(h * 0.5)), corner: at(2, 2), onPath: at(Math.floor(w * 0.3), h - 1 - Math.floor(h * 0.3)) };
  });
  expect(px.w).toBe(px.h);
  expect(px.near[0]).toBeGreaterThan(200);
  expect(px.onPath.slice(0, 3)).toEqual([255, 255, 0]);
  await s.page.locator('[data-testid="compare-panel"]').scrollIntoViewIfNeeded();
  await shot(s.page, '70-compare-self');
});

it('compares two files as the command line does, and shows both poses on hover', async () => {
  const a = synthesize('walking', { duration: 4 });
  const b = synthesize('walking', { duration: 3, period: 1.4, seed: 7 });
  writeFileSync(join(dir, 'walk.asf'), a.asf);
  writeFileSync(join(dir, 'walk_01.amc'), a.amc);
  writeFileSync(join(dir, 'walk_02.amc'), b.amc);
  await s.page.setInputFiles('[data-testid="open-files"]', [join(dir, 'walk.asf'), join(dir, 'walk_01.amc'), join(dir, 'walk_02.amc')]);
  await waitStatus(s.page, /^walk_0[12]\.amc — .* ready$/, 60_000);
  await s.page.waitForFunction(() => document.querySelectorAll('[data-testid="compare-a"] option').length >= 3, undefined, { timeout: 60_000 });
  const d = await compare(`walk_01.amc (${a.nFrames} frames)`, `walk_02.amc (${b.nFrames} frames)`);
  expect(await analyze(['--asf', join(dir, 'walk.asf'), '--amc', join(dir, 'walk_01.amc'), '--compare-amc', join(dir, 'walk_02.amc'), '--json', join(dir, 'r.json'), '--quiet'])).toBe(0);
  const r = JSON.parse(readFileSync(join(dir, 'r.json'), 'utf8')) as { overviewShape: [number, number]; dtw: { cost: number; length: number } };
  expect([Number(d.rows), Number(d.cols)]).toEqual(r.overviewShape);
  expect(d.warpPath!.split(' ').length).toBe(r.dtw.length);
  expect(Math.abs(Number(d.warpCost) - r.dtw.cost)).toBeLessThan(1e-3 * Math.max(1, r.dtw.cost));
  await expectStatus(/walk_01\.amc × walk_02\.amc: \d+ × \d+ frames compared — time warp: mean [\d.]+° between aligned poses/);
  // Two walks at different tempos align closely: a few degrees per joint, not tens.
  const mean = Number(/mean ([\d.]+)°/.exec((await s.page.textContent('[data-testid="compare-status"]'))!)![1]);
  expect(mean).toBeLessThan(20);

  // Hover a cell: the two frames it pairs, both figures drawn side by side.
  await s.page.locator('[data-testid="compare-panel"]').scrollIntoViewIfNeeded();
  const box = (await s.page.locator('[data-testid="compare-canvas"]').boundingBox())!;
  await s.page.mouse.move(box.x + box.width * 0.25, box.y + box.height * 0.75);
  await s.page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="compare-pair"]')!.textContent!.startsWith('A frame'));
  const hover = await s.page.$eval('[data-testid="compare-panel"]', (e) => ({ a: Number((e as HTMLElement).dataset.hoverA), b: Number((e as HTMLElement).dataset.hoverB) }));
  expect(Math.abs(hover.a - 0.25 * a.nFrames)).toBeLessThan(0.02 * a.nFrames + 2);
  expect(Math.abs(hover.b - 0.25 * b.nFrames)).toBeLessThan(0.02 * b.nFrames + 2);
  const inked = await s.page.$eval('[data-testid="compare-figures"]', (c) => {
    const cv = c as HTMLCanvasElement;
    const data = cv.getContext('2d')!.getImageData(0, 0, cv.width, cv.height).data;
    let left = 0;
    let right = 0;
    for (let y = 20; y < cv.height; y++) for (let x = 0; x < cv.width; x++) if (data[(y * cv.width + x) * 4 + 3]! > 0) { if (x < cv.width / 2) left++; else right++; }
    return { left, right };
  });
  expect(inked.left).toBeGreaterThan(100);
  expect(inked.right).toBeGreaterThan(100);
  // The arrow keys move the pair too.
  await s.page.focus('[data-testid="compare-canvas"]');
  await s.page.keyboard.press('ArrowRight');
  const moved = Number(await s.page.getAttribute('[data-testid="compare-panel"]', 'data-hover-a'));
  expect(moved).toBe(hover.a + Number(d.step));
  await shot(s.page, '71-compare-two-files');
});

async function expectStatus(re: RegExp): Promise<void> {
  expect(await s.page.textContent('[data-testid="compare-status"]')).toMatch(re);
}
