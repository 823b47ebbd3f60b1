/**
 * The built page opened with no files: the synthetic demo, read back from its pixels, and the
 * plot ↔ figure links, keyboard playback, zoom and refinement, θ½, channels and exports.
 */
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { jointPositions } from '../../src/mocap/kinematics';
import { bodyState, mirrorState } from '../../src/mocap/state';
import { clipFromSynth, synthesize } from '../../src/mocap/synth';
import { decodeNpy } from '../../src/similarity/npy';
import { distanceTileReference } from '../../src/similarity/reference';
import { attr, frameAxis, openBrowser, plotPixels, shot, waitPlotComplete, waitStatus, type Session } from './browser';
import { alignedOnto, alignment, expectMirrorImage, expectPose, figureProbe, hipAxis } from './figure';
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

/** The demo walking as the page builds it: the synthesiser's ASF/AMC text, parsed. */
function demoWalking() {
  return clipFromSynth(synthesize('walking'));
}

/**
 * Playback over `frames` animation frames, read in the page: the rAF timestamps and the cursor
 * (the scrubber) at each. Playback advances the clip by elapsed time × fps × rate, with a
 * single step clamped at 0.25 s (a stall is not a jump), so from its own clock the test knows
 * where the cursor must be, however irregular the frames come on a loaded machine.
 */
async function playbackTrace(frames: number): Promise<{ now: number; cursor: number }[]> {
  return s.page.evaluate((count) => new Promise((done) => {
    const scrub = document.querySelector<HTMLInputElement>('[data-testid="scrubber"]')!;
    const out: { now: number; cursor: number }[] = [];
    const tick = (now: number) => {
      out.push({ now, cursor: Number(scrub.value) });
      if (out.length < count) requestAnimationFrame(tick); else done(out);
    };
    requestAnimationFrame(tick);
  }), frames);
}

/** Cursor advance against elapsed clip time: returns [advanced, expected, tolerance] in frames. */
function advanceOf(trace: { now: number; cursor: number }[], fps: number, rate: number): [number, number, number] {
  let expected = 0;
  let worstStep = 0;
  for (let k = 1; k < trace.length; k++) {
    const dt = Math.min(0.25, (trace[k]!.now - trace[k - 1]!.now) / 1000);
    expected += dt * fps * rate;
    worstStep = Math.max(worstStep, dt * fps * rate);
  }
  // The cursor is a whole frame (floor), and the test's callback may run just before or just
  // after playback's in the same animation frame: one step either way.
  return [trace[trace.length - 1]!.cursor - trace[0]!.cursor, expected, 1.01 + worstStep];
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
    expect(items.map((i) => i.name).sort()).toEqual(['arm-wave', 'butterfly', 'jogging-in-place', 'jumping-jacks', 'limping', 'side-kicks', 'still', 'walking', 'walking-in-place', 'walking-turns']);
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
    // What is drawn: the figure is frame i's forward kinematics, the ghost frame j's, standing
    // on the figure's root and facing its way (as Ψ compares them).
    const drawn = await figureProbe(s.page);
    const clip = demoWalking();
    expect(drawn.joints).toEqual(clip.joints.map((j) => j.name));
    expect(drawn.frame).toBe(frames[0]);
    expectPose(drawn.pose, jointPositions(clip, frames[0]!), `figure at frame ${frames[0]}`);
    expect(drawn.ghost).not.toBeNull();
    expectPose(drawn.ghost!, alignedOnto(jointPositions(clip, frames[1]!), jointPositions(clip, frames[0]!), drawn.joints), `ghost at frame ${frames[1]}, aligned`, 0.03);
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
    // Real time: the clip advances at its 120 fps by the page's own clock.
    const r0 = Number(await attr(s.page, 'figure', 'data-renders'));
    const normal = await playbackTrace(60);
    const r1 = Number(await attr(s.page, 'figure', 'data-renders'));
    await s.page.keyboard.press(' ');
    const [moved, expected, tol] = advanceOf(normal, 120, 1);
    const seconds = (normal[normal.length - 1]!.now - normal[0]!.now) / 1000;
    console.log(`[measure] playback with the plot on screen: ${((r1 - r0) / seconds).toFixed(1)} figure frames/s; clip advanced ${(moved / seconds).toFixed(0)} frames/s (clip fps 120)`);
    expect(moved).toBeGreaterThan(0);
    expect(Math.abs(moved - expected), `advanced ${moved} frames, the clock says ${expected.toFixed(1)}`).toBeLessThanOrEqual(tol);
    // A quarter of the speed: the same clock, a quarter of the frames.
    await s.page.selectOption('[data-testid="speed"]', '0.25');
    await s.page.click('header .brand');
    await s.page.keyboard.press('Home');
    await s.page.keyboard.press(' ');
    const slow = await playbackTrace(90);
    await s.page.keyboard.press(' ');
    await s.page.selectOption('[data-testid="speed"]', '1');
    const [movedSlow, expectedSlow, tolSlow] = advanceOf(slow, 120, 0.25);
    expect(movedSlow).toBeGreaterThan(0);
    expect(Math.abs(movedSlow - expectedSlow), `at 0.25×: advanced ${movedSlow} frames, the clock says ${expectedSlow.toFixed(1)}`).toBeLessThanOrEqual(tolSlow);
    // The mirror ghost: the pose reflected in the body's sagittal plane, left and right swapped.
    await s.page.check('[data-testid="mirror-ghost"]');
    const drawn = await figureProbe(s.page);
    const normalAxis = expectMirrorImage(drawn);
    // That plane is the body's: its normal is the left-right axis of the heading …
    const heading = bodyState(demoWalking()).heading[drawn.frame]!;
    expect(alignment(normalAxis, [Math.cos(heading), -Math.sin(heading)])).toBeGreaterThan(0.999);
    // … which runs from hip to hip.
    expect(alignment(normalAxis, hipAxis(drawn))).toBeGreaterThan(0.9);
    await shot(s.page, '04-mirror-ghost');
    await s.page.uncheck('[data-testid="mirror-ghost"]');
    expect((await figureProbe(s.page)).mirror).toBeNull();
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
    const axisBefore = await frameAxis(s.page);
    await s.page.mouse.move(b.x + b.width * 0.6, b.y + b.height * 0.5);
    await s.page.mouse.down();
    await s.page.mouse.move(b.x + b.width * 0.45, b.y + b.height * 0.5, { steps: 5 });
    await s.page.mouse.up();
    await s.page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const axisAfter = await frameAxis(s.page);
    // Same scale; every frame now sits 0.15 of the plot's width further left.
    expect(Math.abs(axisAfter.pxPerFrame / axisBefore.pxPerFrame - 1)).toBeLessThan(0.01);
    const f = axisBefore.frameAt(b.x + b.width * 0.5);
    expect(Math.abs(axisAfter.xOf(f) - (axisBefore.xOf(f) - b.width * 0.15))).toBeLessThan(1.5);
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
    // The two downloads may arrive in either order.
    const files = await Promise.all(downloads);
    const dFile = files.find((d) => !d.suggestedFilename().includes('_Dstar_'));
    const sFile = files.find((d) => d.suggestedFilename().includes('_Dstar_'));
    expect(dFile!.suggestedFilename()).toMatch(/^walking_D_i0-\d+_j0-\d+/);
    expect(sFile!.suggestedFilename()).toMatch(/^walking_Dstar_/);
    const D = decodeNpy(new Uint8Array(readFileSync(await dFile!.path())));
    const Ds = decodeNpy(new Uint8Array(readFileSync(await sFile!.path())));
    const [rows, cols] = D.shape as [number, number];
    expect(Ds.shape).toEqual(D.shape);
    // The file names say which pairs: frames i0 … i1 by j0 … j1, every step-th.
    const m = /_i(\d+)-(\d+)_j(\d+)-(\d+)(?:_step(\d+))?\.npy$/.exec(dFile!.suggestedFilename())!;
    const [i0, i1, j0, j1] = [1, 2, 3, 4].map((k) => Number(m[k]));
    const step = Number(m[5] ?? 1);
    // The fitted view shows the whole clip.
    expect([i0, i1, j0, j1]).toEqual([0, await framesShown(), 0, await framesShown()]);
    expect([rows, cols]).toEqual([Math.ceil((i1! - i0!) / step), Math.ceil((j1! - j0!) / step)]);
    // The values are D and D* of those pairs, by the reference computation on the same clip.
    const st = bodyState(demoWalking());
    const mirror = mirrorState(st.psi, st.twin);
    for (let r = 0; r < rows; r += 13) {
      for (let c = 0; c < cols; c += 17) {
        const d = new Float64Array(1);
        const ds = new Float64Array(1);
        const i = i0! + r * step;
        const j = j0! + c * step;
        distanceTileReference(st.psi, mirror, st.weights, { i0: i, i1: i + 1, j0: j, j1: j + 1 }, d, ds);
        expect(Math.abs(D.data[r * cols + c]! - d[0]!), `D(${i}, ${j})`).toBeLessThan(1e-6);
        expect(Math.abs(Ds.data[r * cols + c]! - ds[0]!), `D*(${i}, ${j})`).toBeLessThan(1e-6);
      }
    }
  });
});
