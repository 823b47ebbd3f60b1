/**
 * The built page opened with no files: the synthetic demo, read back from its pixels, and the
 * plot ↔ figure links, keyboard playback, zoom and refinement, θ½, channels and exports.
 */
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { synthesize } from '../../src/mocap/synth';
import { decodeNpy } from '../../src/similarity/npy';
import { attr, openBrowser, plotPixels, shot, waitPlotComplete, waitStatus, type Session } from './browser';
import { argmaxIn, axisMean, changedShare, lagProfile } from './pixels';

const site = inject('site');
let s: Session;

/** Frames of the clip shown, from the status line. */
async function framesShown(): Promise<number> {
  const t = await s.page.textContent('[data-testid="status"]');
  return Number(/(\d+) frames/.exec(t ?? '')![1]);
}

async function figureFrame(): Promise<number> {
  return Number(await attr(s.page, 'figure', 'data-frame'));
}

async function canvasBox() {
  await s.page.locator('[data-testid="triangle"]').scrollIntoViewIfNeeded();
  const b = await s.page.locator('[data-testid="triangle-canvas"]').boundingBox();
  if (!b) throw new Error('no plot canvas');
  return b;
}

describe('the demo (synthetic motions)', () => {
  let walkingAxisRatio = 0;

  beforeAll(async () => {
    s = await openBrowser({ width: 1280, height: 720 });
    await s.page.goto(site.isolated);
    await waitStatus(s.page, /^walking — \d+ frames at 120 fps — Z\/Z\* ready$/);
    await waitPlotComplete(s.page);
  });
  afterAll(async () => {
    expect(s.problems).toEqual([]);
    await s.close();
  });

  it('shows synthetic walking: cyan stripes halfway between red ones, parallel to the axis', async () => {
    await shot(s.page, '01-demo-walking');
    const n = await framesShown();
    const truth = synthesize('walking').meta.expected;
    const P = truth.periodFrames!;
    expect(truth.antiPhase).toBe(true);
    const p = lagProfile(await plotPixels(s.page), n);
    // Red: a repeat one period apart; cyan: the mirrored repeat half a period apart.
    const red = argmaxIn(p, p.red, 0.7 * P, 1.3 * P);
    const cyan = argmaxIn(p, p.cyan, 0.3 * P, 0.7 * P);
    expect(Math.abs(p.lag[red]! - P)).toBeLessThan(0.12 * P);
    expect(Math.abs(p.lag[cyan]! - P / 2)).toBeLessThan(0.12 * P);
    expect(p.red[red]!).toBeGreaterThan(p.cyan[red]! + 40);
    expect(p.cyan[cyan]!).toBeGreaterThan(p.red[cyan]! + 40);
    // Parallel to the axis: along the cyan row nearly every cell is cyan, along the red row few.
    expect(p.cyanShare[cyan]!).toBeGreaterThan(0.8);
    expect(p.cyanShare[red]!).toBeLessThan(0.2);
    walkingAxisRatio = axisMean(p, p.cyan) / axisMean(p, p.red);
    expect(axisMean(p, p.red)).toBeGreaterThan(200);
  });

  it('shows jumping jacks: a bright identity axis with both channels lit', async () => {
    await s.page.click('[data-testid="demo-jumping-jacks"]');
    await waitStatus(s.page, /^jumping-jacks — \d+ frames at 120 fps — Z\/Z\* ready$/);
    await waitPlotComplete(s.page);
    await shot(s.page, '02-demo-jumping-jacks');
    const n = await framesShown();
    const p = lagProfile(await plotPixels(s.page), n);
    const r = axisMean(p, p.red);
    const c = axisMean(p, p.cyan);
    expect(r).toBeGreaterThan(200);
    expect(c).toBeGreaterThan(0.8 * r);
    // Walking's axis is red (asymmetric poses); the symmetric jack's is white.
    expect(c / r).toBeGreaterThan(walkingAxisRatio + 0.1);
  });

  it('offers every synthetic motion with a line on how to read it, and its ASF/AMC', async () => {
    const items = await s.page.$$eval('[data-testid="gallery"] button.motion', (bs) => bs.map((b) => ({
      name: (b as HTMLElement).dataset.name, reading: b.querySelector('.motion-reading')?.textContent ?? '',
    })));
    expect(items.map((i) => i.name).sort()).toEqual(['arm-wave', 'butterfly', 'jogging-in-place', 'jumping-jacks', 'limping', 'side-kicks', 'still', 'walking', 'walking-in-place']);
    for (const i of items) expect(i.reading.length).toBeGreaterThan(40);
    const links = s.page.locator('[data-testid="downloads"] a');
    expect(await links.count()).toBe(2);
    const [download] = await Promise.all([s.page.waitForEvent('download'), links.nth(1).click()]);
    expect(download.suggestedFilename()).toBe('jumping-jacks.amc');
    const text = readFileSync(await download.path(), 'utf8');
    expect(text).toMatch(/:DEGREES/);
    expect(text.split('\n').filter((l) => /^\d+\s*$/.test(l)).length).toBe(await framesShown());
  });

  it('poses both frames of a hovered cell on the figure, and a click moves the cursor', async () => {
    await s.page.click('[data-testid="demo-walking"]');
    await waitStatus(s.page, /^walking — .* ready$/);
    await waitPlotComplete(s.page);
    const b = await canvasBox();
    const before = await figureFrame();
    await s.page.mouse.move(b.x + b.width * 0.62, b.y + b.height * 0.7);
    await s.page.waitForFunction((f) => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.frame !== String(f), before);
    const readout = await s.page.textContent('[data-testid="hover-readout"]');
    const frames = [...(readout ?? '').matchAll(/frame (\d+)/g)].map((m) => Number(m[1]));
    expect(frames).toHaveLength(2);
    await s.page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.ghostFrame !== undefined);
    expect(await figureFrame()).toBe(frames[0]);
    expect(Number(await attr(s.page, 'figure', 'data-ghost-frame'))).toBe(frames[1]);
    expect(readout).toMatch(/Z\s*\d\.\d{3}.*Z\*\s*\d\.\d{3}/);
    await shot(s.page, '03-hover');
    await s.page.mouse.click(b.x + b.width * 0.62, b.y + b.height * 0.7);
    await s.page.mouse.move(b.x + b.width + 100, b.y - 30);
    await s.page.waitForFunction((f) => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.frame === String(f), frames[0]);
    expect(await s.page.inputValue('[data-testid="scrubber"]')).toBe(String(frames[0]));
  });

  it('plays, steps and jumps from the keyboard', async () => {
    const n = await framesShown();
    await s.page.click('header .brand');
    await s.page.keyboard.press('Home');
    await s.page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.frame === '0');
    await s.page.keyboard.press('ArrowRight');
    await s.page.keyboard.press('ArrowRight');
    await s.page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.frame === '2');
    await s.page.keyboard.press('End');
    await s.page.waitForFunction((last) => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.frame === String(last), n - 1);
    await s.page.keyboard.press('Home');
    await s.page.keyboard.press(' ');
    const t0 = Date.now();
    const r0 = Number(await attr(s.page, 'figure', 'data-renders'));
    await s.page.waitForTimeout(2000);
    const frame = await figureFrame();
    const r1 = Number(await attr(s.page, 'figure', 'data-renders'));
    const seconds = (Date.now() - t0) / 1000;
    await s.page.keyboard.press(' ');
    expect(frame).toBeGreaterThan(60);
    console.log(`[measure] playback with the plot on screen: ${((r1 - r0) / seconds).toFixed(1)} figure frames/s; clip advanced ${(frame / seconds).toFixed(0)} frames/s (clip fps 120)`);
    // A quarter of the speed: the clip advances by elapsed time × fps × rate.
    await s.page.selectOption('[data-testid="speed"]', '0.25');
    await s.page.click('header .brand');
    await s.page.keyboard.press('Home');
    await s.page.keyboard.press(' ');
    const rate = await s.page.evaluate(async () => {
      const fig = document.querySelector<HTMLElement>('[data-testid="figure"]')!;
      const wait = (ms: number) => new Promise((r) => setTimeout(r, ms));
      await wait(200);
      const f0 = Number(fig.dataset.frame);
      const t0 = performance.now();
      await wait(1500);
      return (Number(fig.dataset.frame) - f0) / ((performance.now() - t0) / 1000);
    });
    await s.page.keyboard.press(' ');
    await s.page.selectOption('[data-testid="speed"]', '1');
    expect(rate).toBeGreaterThan(15);
    expect(rate).toBeLessThan(45);
    await s.page.check('[data-testid="mirror-ghost"]');
    await s.page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    await shot(s.page, '04-mirror-ghost');
    await s.page.uncheck('[data-testid="mirror-ghost"]');
  });

  it('zooms in with the wheel and the keyboard, and refines what it draws', async () => {
    await s.page.click('[data-testid="demo-walking"]');
    await waitPlotComplete(s.page);
    const fit = await plotPixels(s.page);
    const b = await canvasBox();
    await s.page.mouse.move(b.x + b.width * 0.3, b.y + b.height * 0.9);
    for (let k = 0; k < 6; k++) await s.page.mouse.wheel(0, -240);
    await waitPlotComplete(s.page);
    const zoomed = await plotPixels(s.page);
    expect(changedShare(fit, zoomed)).toBeGreaterThan(0.3);
    expect(await attr(s.page, 'triangle', 'data-step')).toBe('1');
    const axisTicks = await s.page.$$eval('.axis-frames .tick text', (ts) => ts.map((t) => Number(t.textContent)).filter(Number.isFinite));
    expect(Math.max(...axisTicks) - Math.min(...axisTicks)).toBeLessThan(300);
    await shot(s.page, '05-zoomed');
    // A drag pans: the time axis moves by the dragged distance.
    const firstTick = async () => Number(await s.page.$eval('.axis-frames .tick text', (t) => t.textContent));
    const ticksBefore = await s.page.$$eval('.axis-frames .tick', (ts) => ts.map((t) => t.getAttribute('transform')));
    await s.page.mouse.move(b.x + b.width * 0.6, b.y + b.height * 0.5);
    await s.page.mouse.down();
    await s.page.mouse.move(b.x + b.width * 0.45, b.y + b.height * 0.5, { steps: 5 });
    await s.page.mouse.up();
    await s.page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const ticksAfter = await s.page.$$eval('.axis-frames .tick', (ts) => ts.map((t) => t.getAttribute('transform')));
    expect(ticksAfter).not.toEqual(ticksBefore);
    expect(await firstTick()).toBeGreaterThanOrEqual(0);
    await s.page.focus('[data-testid="triangle"]');
    await s.page.keyboard.press('+');
    await s.page.keyboard.press('+');
    await waitPlotComplete(s.page);
    expect(changedShare(zoomed, await plotPixels(s.page))).toBeGreaterThan(0.1);
    await s.page.keyboard.press('0');
    await waitPlotComplete(s.page);
    expect(changedShare(fit, await plotPixels(s.page))).toBeLessThan(0.02);
  });

  it('changes θ½ and the channels at draw time, without computing again', async () => {
    const base = await plotPixels(s.page);
    await s.page.uncheck('[data-testid="theta-auto"]');
    await s.page.$eval('[data-testid="theta"]', (el) => {
      const input = el as HTMLInputElement;
      input.value = '40';
      input.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await s.page.waitForFunction(() => document.querySelector('[data-testid="theta-value"]')?.textContent === '40.0°');
    expect(await attr(s.page, 'triangle', 'data-pending')).toBe('0');
    await s.page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const wide = await plotPixels(s.page);
    expect(changedShare(base, wide)).toBeGreaterThan(0.2);
    await shot(s.page, '06-theta-40');
    await s.page.check('[data-testid="theta-auto"]');
    await s.page.click('[data-testid="channel-z"]');
    await s.page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const z = await plotPixels(s.page);
    const n = await framesShown();
    const pz = lagProfile(z, n);
    // (a few edge pixels blend with the background: a trace, not a channel)
    expect(Math.max(...pz.cyan)).toBeLessThan(1);
    expect(Math.max(...pz.red)).toBeGreaterThan(200);
    await s.page.click('[data-testid="channel-zstar"]');
    await s.page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const pc = lagProfile(await plotPixels(s.page), n);
    expect(Math.max(...pc.red)).toBeLessThan(1);
    expect(Math.max(...pc.cyan)).toBeGreaterThan(200);
    await s.page.click('[data-testid="channel-both"]');
    expect(await attr(s.page, 'triangle', 'data-pending')).toBe('0');
  });

  it('labels every control and reaches them from the keyboard', async () => {
    const unnamed = await s.page.$$eval('button, input, select, [tabindex="0"]', (els) => els.filter((el) => {
      const e = el as HTMLInputElement;
      if (e.type === 'hidden' || e.closest('[hidden]')) return false;
      const name = e.getAttribute('aria-label') || e.title || (e.labels && [...e.labels].map((l) => l.textContent).join('')) || e.textContent;
      return !name || !name.trim();
    }).map((el) => el.outerHTML.slice(0, 120)));
    expect(unnamed).toEqual([]);
    // Tab from the top reaches the open button, the plot and the transport.
    await s.page.click('header .brand');
    const seen = new Set<string>();
    for (let k = 0; k < 40; k++) {
      await s.page.keyboard.press('Tab');
      seen.add(await s.page.evaluate(() => document.activeElement?.getAttribute('data-testid') ?? document.activeElement?.id ?? ''));
    }
    for (const id of ['open-button', 'channel-both', 'theta-auto', 'zoom-in', 'export-png', 'triangle', 'play', 'scrubber']) expect(seen, id).toContain(id);
  });

  it('exports the plot as PNG and D, D* of the visible range as NPY', async () => {
    const [png] = await Promise.all([s.page.waitForEvent('download'), s.page.click('[data-testid="export-png"]')]);
    expect(png.suggestedFilename()).toBe('walking_ZZstar.png');
    const bytes = readFileSync(await png.path());
    expect([...bytes.subarray(1, 4)].map((c) => String.fromCharCode(c)).join('')).toBe('PNG');
    const downloads: Array<Promise<import('playwright-core').Download>> = [];
    const got = new Promise<void>((ok) => {
      s.page.on('download', (d) => { downloads.push(Promise.resolve(d)); if (downloads.length === 2) ok(); });
    });
    await s.page.click('[data-testid="export-npy"]');
    await got;
    const [dFile, sFile] = await Promise.all(downloads);
    expect(dFile!.suggestedFilename()).toMatch(/^walking_D_i0-\d+_j0-\d+/);
    expect(sFile!.suggestedFilename()).toMatch(/^walking_Dstar_/);
    const D = decodeNpy(new Uint8Array(readFileSync(await dFile!.path())));
    const Ds = decodeNpy(new Uint8Array(readFileSync(await sFile!.path())));
    const [rows, cols] = D.shape as [number, number];
    expect(Ds.shape).toEqual(D.shape);
    const n = await framesShown();
    const step = Math.ceil(n / rows);
    // D vanishes on the diagonal and is symmetric; D* is symmetric too (MATH.md §4).
    for (let k = 0; k < Math.min(rows, cols); k++) expect(D.data[k * cols + k]).toBeLessThan(1e-6);
    for (let a = 0; a < Math.min(rows, cols); a += 7) {
      for (let b = 0; b < Math.min(rows, cols); b += 11) {
        expect(D.data[a * cols + b]).toBeCloseTo(D.data[b * cols + a]!, 5);
        expect(Ds.data[a * cols + b]).toBeCloseTo(Ds.data[b * cols + a]!, 5);
      }
    }
    expect(step).toBeGreaterThanOrEqual(1);
  });
});
