/**
 * Keyboard and accessibility: axe-core (the npm package, injected into the page) finds no
 * serious or critical violation on the main views (the demo and its plot, the motion graph,
 * the camera panel running on a fake camera, in both its modes); the motif bars are reached and used by keyboard;
 * `0` resets the plot's zoom wherever the focus is, as + and − zoom.
 */
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Page } from 'playwright-core';
import { seriousViolations } from './axe';
import { attr, openBrowser, shot, waitPlotComplete, waitStatus, type Session } from './browser';

const site = inject('site');
async function waitGraphDone(page: Page, clip: string): Promise<void> {
  await page.waitForFunction((name) => {
    const p = document.querySelector<HTMLElement>('#graph-panel')!;
    return p.dataset.state === 'done' && p.dataset.clip === name;
  }, clip, { timeout: 60_000, polling: 50 });
}

/** What has the focus: its tag, class and label. */
const focused = (page: Page) => page.evaluate(() => {
  const e = document.activeElement;
  return { tag: e?.tagName.toLowerCase() ?? '', cls: e?.getAttribute('class') ?? '', label: e?.getAttribute('aria-label') ?? '' };
});

describe('keyboard and accessibility', () => {
  let s: Session;

  beforeAll(async () => {
    s = await openBrowser({ width: 1440, height: 900 }, { args: ['--use-fake-ui-for-media-stream', '--use-fake-device-for-media-stream'] });
    await s.page.goto(site.isolated);
    await waitStatus(s.page, /^walking — .* ready$/);
    await waitPlotComplete(s.page);
    await waitGraphDone(s.page, 'walking');
  });
  afterAll(async () => {
    expect(s.problems).toEqual([]);
    await s.close();
  });

  it('axe-core finds no serious or critical violation with the demo and its motion graph shown', async () => {
    expect(await seriousViolations(s.page)).toEqual([]);
    await s.page.locator('#graph-panel').scrollIntoViewIfNeeded();
    await shot(s.page, '50-a11y-demo-graph');
  });

  it('reaches the motif bars by Tab, moves between them with the arrows and goes to one with Enter', async () => {
    await s.page.evaluate(() => window.scrollTo(0, 0));
    await s.page.locator('[data-testid="triangle"]').focus();
    let at = await focused(s.page);
    for (let k = 0; k < 40 && !at.cls.includes('span'); k++) {
      await s.page.keyboard.press('Tab');
      at = await focused(s.page);
    }
    expect(at.tag).toBe('rect');
    expect(at.label).toMatch(/, frames \d+ to \d+/);
    const first = at.label;
    // One tab stop for the whole band: Tab leaves it.
    expect(await s.page.$$eval('[data-testid="motif-band"] rect.span[tabindex="0"]', (r) => r.length)).toBe(1);
    // The walk's motifs lie one to a lane: ↓ goes to the lane below.
    await s.page.keyboard.press('ArrowDown');
    const second = (await focused(s.page)).label;
    expect(second).not.toBe(first);
    // Focus lights the motif's frames as hovering does.
    await s.page.waitForFunction(() => document.querySelectorAll('[data-testid="motif-band"] .mg-band-hl').length > 0);
    const fromFrame = Number(/frames (\d+) to/.exec(second)![1]);
    await s.page.keyboard.press('Enter');
    // Enter goes there as a click does: the cursor at the motif's first frame (page frames from 0).
    await s.page.waitForFunction((f) => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.frame === String(f), fromFrame - 1);
    // The page's frame keys stay out of the band: ↑ and ← move between motifs, not the cursor.
    await s.page.keyboard.press('ArrowLeft');
    expect((await focused(s.page)).label).toBe(second);
    await s.page.keyboard.press('ArrowUp');
    expect((await focused(s.page)).label).toBe(first);
    expect(await s.page.evaluate(() => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.frame)).toBe(String(fromFrame - 1));
    await shot(s.page, '51-a11y-motif-focus');
  });

  it('0 resets the zoom wherever the focus is, as + and − zoom', async () => {
    await s.page.locator('[data-testid="zoom-in"]').focus();
    await s.page.evaluate(() => (document.activeElement as HTMLElement).blur());
    const fitStep = await attr(s.page, 'triangle', 'data-step');
    const ticks = () => s.page.$$eval('.axis-frames .tick text', (ts) => ts.map((t) => Number(t.textContent)).filter(Number.isFinite));
    const span = async () => { const t = await ticks(); return Math.max(...t) - Math.min(...t); };
    const fit = await span();
    for (let k = 0; k < 4; k++) await s.page.keyboard.press('+');
    await waitPlotComplete(s.page);
    expect(await span()).toBeLessThan(fit / 2);
    // From another control's focus (the speed menu is a select, which keeps its own keys: use the gallery).
    await s.page.locator('[data-testid="demo-walking"]').focus();
    await s.page.keyboard.press('0');
    await waitPlotComplete(s.page);
    expect(await span()).toBe(fit);
    expect(await attr(s.page, 'triangle', 'data-step')).toBe(fitStep);
  });

  it('axe-core finds no serious or critical violation with the camera panel running', async () => {
    await s.page.fill('[data-testid="countdown"]', '0');
    await s.page.click('[data-testid="camera-start"]');
    await s.page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="camera-panel"]')?.dataset.state === 'live', undefined, { timeout: 60_000, polling: 100 });
    await s.page.locator('[data-testid="camera-panel"]').scrollIntoViewIfNeeded();
    expect(await seriousViolations(s.page)).toEqual([]);
    await shot(s.page, '52-a11y-camera');
    await s.page.click('[data-testid="camera-stop"]');
  });

  it('the Gestures mode: chosen, started and its letter strip reached by keyboard; axe-core finds no serious violation', async () => {
    const mode = s.page.locator('[data-testid="camera-mode-gestures"]');
    await s.page.locator('[data-testid="camera-mode-body"]').focus();
    // A radio group: the arrow key moves to (and checks) the other mode.
    await s.page.keyboard.press('ArrowRight');
    expect(await mode.isChecked()).toBe(true);
    await s.page.locator('[data-testid="gesture-start"]').focus();
    await s.page.keyboard.press('Enter');
    await s.page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="gesture-panel"]')?.dataset.state === 'live', undefined, { timeout: 60_000, polling: 100 });
    // The strip is reached with Tab and named.
    await s.page.locator('[data-testid="gesture-stop"]').focus();
    let reached = false;
    for (let k = 0; k < 10 && !reached; k++) {
      await s.page.keyboard.press('Tab');
      reached = await s.page.evaluate(() => document.activeElement?.getAttribute('data-testid') === 'gesture-letters');
    }
    expect(reached).toBe(true);
    expect(await s.page.locator('[data-testid="gesture-letters"]').getAttribute('aria-labelledby')).toBe('gesture-letters-label');
    await s.page.locator('[data-testid="gesture-panel"]').scrollIntoViewIfNeeded();
    expect(await seriousViolations(s.page)).toEqual([]);
    await shot(s.page, '53-a11y-gestures');
    await s.page.click('[data-testid="gesture-stop"]');
    await s.page.check('[data-testid="camera-mode-body"]');
  });
});
