/**
 * The page on a phone (390×844 and 360 wide, a touch screen): the status, notes and scrubber
 * visible, nothing wider than the screen, the plot the full width with its legend below, and
 * touch on the plot: a tap sets the time cursor, a pinch zooms, a drag pans, and press and hold
 * shows the two poses of the cell under the finger.
 */
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { CDPSession } from 'playwright-core';
import { frameAxis, openBrowser, shot, waitPlotComplete, waitStatus, type Session } from './browser';

const site = inject('site');
let s: Session;
let cdp: CDPSession;

type Box = { x: number; y: number; width: number; height: number };
async function box(testid: string): Promise<Box> {
  const b = await s.page.locator(`[data-testid="${testid}"]`).boundingBox();
  if (!b) throw new Error(`${testid} is not laid out`);
  return b;
}

/** One finger (or two) on the screen, through the browser's own touch input. */
async function touch(type: 'touchStart' | 'touchMove' | 'touchEnd', points: { x: number; y: number }[]): Promise<void> {
  await cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points.map((p, id) => ({ x: p.x, y: p.y, id })) });
}

/** The frame the cursor stands at (the scrubber's value). */
async function cursor(): Promise<number> {
  return Number(await s.page.inputValue('[data-testid="scrubber"]'));
}

/** The identity-axis point (frame x, lag 0) and a point `lag` frames of h above it, from the axis ticks. */
async function plotPoint(frameX: number, h: number): Promise<{ x: number; y: number }> {
  const ax = await frameAxis(s.page);
  const c = await box('triangle-canvas');
  // The identity axis is the canvas's bottom edge at fit view; h frames up is h · px per frame.
  return { x: ax.xOf(frameX), y: c.y + c.height - h * ax.pxPerFrame };
}

describe('on a phone (390×844, touch)', () => {
  beforeAll(async () => {
    s = await openBrowser({ width: 390, height: 844 }, { touch: true });
    await s.page.goto(site.isolated);
    await waitStatus(s.page, /^walking — \d+ frames at 120 fps — Z\/Z\* ready$/);
    await waitPlotComplete(s.page);
    cdp = await s.context.newCDPSession(s.page);
  });
  afterAll(async () => {
    await cdp?.detach().catch(() => undefined);
    await s?.close();
  });

  it('shows the status, the scrubber and the time readout within the screen, with no sideways scroll', async () => {
    await shot(s.page, '60-phone-390');
    const status = await box('status');
    expect(status.width, 'the status line has room').toBeGreaterThan(250);
    expect(status.x).toBeGreaterThanOrEqual(0);
    expect(status.x + status.width).toBeLessThanOrEqual(390);
    expect(await s.page.isVisible('[data-testid="status"]')).toBe(true);
    const scrub = await box('scrubber');
    expect(scrub.width, 'the scrubber is usable').toBeGreaterThan(250);
    const time = await box('time');
    expect(time.x).toBeGreaterThanOrEqual(0);
    expect(time.x + time.width).toBeLessThanOrEqual(390);
    const widths = await s.page.evaluate(() => ({ doc: document.documentElement.scrollWidth, body: document.body.scrollWidth }));
    expect(widths.doc, 'no horizontal scroll').toBeLessThanOrEqual(390);
    expect(widths.body).toBeLessThanOrEqual(390);
    // A note (here: from a file the page cannot read) is shown the full width under the status.
    await s.page.setInputFiles('[data-testid="open-files"]', { name: 'readme.txt', mimeType: 'text/plain', buffer: Buffer.from('not motion') });
    await s.page.waitForFunction(() => {
      const n = document.querySelector<HTMLElement>('[data-testid="notes"]')!;
      const e = document.querySelector<HTMLElement>('[data-testid="errors"]')!;
      return (!n.hidden && n.textContent) || (!e.hidden && e.textContent);
    });
    const shown = await s.page.evaluate(() => [...document.querySelectorAll<HTMLElement>('[data-testid="notes"], [data-testid="errors"]')]
      .filter((el) => !el.hidden).map((el) => el.getBoundingClientRect().width));
    expect(Math.max(...shown), 'the note or error has the screen\'s width').toBeGreaterThan(300);
    expect(await s.page.evaluate(() => document.documentElement.scrollWidth)).toBeLessThanOrEqual(390);
  });

  it('draws the plot the full width, with the read-out and legend below it', async () => {
    const plot = await box('triangle');
    expect(plot.width / 390, 'plot width / screen width').toBeGreaterThanOrEqual(0.9);
    const canvas = await box('triangle-canvas');
    expect(canvas.height, 'the plot is not squashed').toBeGreaterThan(120);
    const legend = await s.page.locator('.tri-legend').boundingBox();
    const readout = await box('hover-readout');
    expect(legend!.y, 'legend under the plot').toBeGreaterThan(plot.y + plot.height);
    expect(readout.y, 'read-out under the plot').toBeGreaterThan(plot.y + plot.height);
    // The speed track and scrubber stay next to the plot's time axis, above the legend.
    expect((await box('speed-track')).y).toBeLessThan(legend!.y);
  });

  it('sets the time cursor where a finger taps the plot', async () => {
    await s.page.locator('[data-testid="triangle"]').scrollIntoViewIfNeeded();
    for (const [fx, h] of [[300, 60], [520, 20]] as const) {
      const p = await plotPoint(fx, h);
      await s.page.touchscreen.tap(p.x, p.y);
      await s.page.waitForFunction((f) => Math.abs(Number(document.querySelector<HTMLInputElement>('[data-testid="scrubber"]')!.value) - f) <= 3, fx - h, { timeout: 5000 });
      // The cell (i, j) under the finger has i = x − h: the cursor goes to frame i.
      expect(Math.abs(await cursor() - (fx - h)), `tap at frame ${fx}, lag ${h} frames`).toBeLessThanOrEqual(3);
    }
    await shot(s.page, '61-phone-tap');
  });

  it('shows the two poses while a finger rests on the plot, and keeps them after it lifts', async () => {
    const p = await plotPoint(400, 90);
    await touch('touchStart', [p]);
    await s.page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.ghostFrame !== undefined, undefined, { timeout: 5000 });
    const readout = await s.page.textContent('[data-testid="hover-readout"]');
    const [ti, tj] = [...(readout ?? '').matchAll(/frame (\d+)/g)].map((m) => Number(m[1]));
    expect(Math.abs(ti! - 310), 'frame i of the held cell').toBeLessThanOrEqual(3);
    expect(Math.abs(tj! - 490), 'frame j of the held cell').toBeLessThanOrEqual(3);
    expect(Number(await s.page.getAttribute('[data-testid="figure"]', 'data-ghost-frame'))).toBe(tj);
    expect(Number(await s.page.getAttribute('[data-testid="figure"]', 'data-frame'))).toBe(ti);
    // Sliding the held finger moves the hovered cell, not the view.
    const before = await frameAxis(s.page);
    const q = await plotPoint(450, 90);
    await touch('touchMove', [q]);
    await s.page.waitForFunction((f) => Math.abs(Number(document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.frame) - f) <= 3, 360);
    expect((await frameAxis(s.page)).xOf(400)).toBeCloseTo(before.xOf(400), 0);
    await touch('touchEnd', []);
    await s.page.locator('[data-testid="figure"]').scrollIntoViewIfNeeded();
    await shot(s.page, '62-phone-hold');
    expect(await s.page.getAttribute('[data-testid="figure"]', 'data-ghost-frame'), 'the poses stay after the finger lifts').not.toBeNull();
  });

  it('zooms with a pinch and pans with a drag', async () => {
    await s.page.locator('[data-testid="triangle"]').scrollIntoViewIfNeeded();
    const c = await box('triangle-canvas');
    const mid = { x: c.x + c.width / 2, y: c.y + c.height * 0.6 };
    const k0 = (await frameAxis(s.page)).pxPerFrame;
    await touch('touchStart', [{ x: mid.x - 30, y: mid.y }, { x: mid.x + 30, y: mid.y }]);
    for (let d = 40; d <= 90; d += 10) await touch('touchMove', [{ x: mid.x - d, y: mid.y }, { x: mid.x + d, y: mid.y }]);
    await touch('touchEnd', []);
    const k1 = (await frameAxis(s.page)).pxPerFrame;
    expect(k1 / k0, 'pinch apart by 3× zooms in by about 3×').toBeGreaterThan(2.4);
    expect(k1 / k0).toBeLessThan(3.6);
    const f0 = (await frameAxis(s.page)).frameAt(mid.x);
    await touch('touchStart', [mid]);
    for (let d = 10; d <= 80; d += 10) await touch('touchMove', [{ x: mid.x - d, y: mid.y }]);
    await touch('touchEnd', []);
    const f1 = (await frameAxis(s.page)).frameAt(mid.x);
    // Dragging left by 80 px brings later frames under the same spot.
    expect(f1 - f0).toBeCloseTo(80 / k1, 0);
    await shot(s.page, '63-phone-zoomed');
    expect(s.problems).toEqual([]);
  });
});

describe('at 360 px wide', () => {
  it('still fits: status, plot and scrubber visible, no sideways scroll', async () => {
    const n = await openBrowser({ width: 360, height: 740 }, { touch: true });
    try {
      await n.page.goto(site.isolated);
      await waitStatus(n.page, /Z\/Z\* ready$/);
      const w = await n.page.evaluate(() => {
        const r = (t: string) => document.querySelector(`[data-testid="${t}"]`)!.getBoundingClientRect();
        return { doc: document.documentElement.scrollWidth, status: r('status').width, plot: r('triangle').width, scrub: r('scrubber').width };
      });
      await shot(n.page, '64-phone-360');
      expect(w.doc).toBeLessThanOrEqual(360);
      expect(w.status).toBeGreaterThan(200);
      expect(w.plot / 360).toBeGreaterThanOrEqual(0.9);
      expect(w.scrub).toBeGreaterThan(200);
    } finally {
      await n.close();
    }
  });
});
