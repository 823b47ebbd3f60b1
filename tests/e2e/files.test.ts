/**
 * Real CMU files chosen in the page (and dropped on it): their plot and status, the figure
 * against forward kinematics, the page against the command line on the same file (frames, fps,
 * automatic θ½, the picture), pairing of AMCs with skeletons, bad files, and a 5000-frame trial
 * (its timings printed as [measure] lines, not asserted).
 */
import { afterAll, beforeAll, expect, inject, it, vi } from 'vitest';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { inflateSync } from 'node:zlib';
import { main as analyze } from '../../src/cli/analyze';
import { parseAmc } from '../../src/mocap/amc';
import { parseAsf } from '../../src/mocap/asf';
import { clipFromAmc } from '../../src/mocap/clip';
import { jointPositions } from '../../src/mocap/kinematics';
import { bodyState } from '../../src/mocap/state';
import { dataPath, describeData } from '../dataDir';
import { attr, dropFiles, openBrowser, plotPixels, shot, waitPlotComplete, waitStatus, type PlotPixels, type Session } from './browser';
import { alignment, expectMirrorImage, expectPose, figureProbe, hipAxis } from './figure';
import { changedShare, lagProfile } from './pixels';

const site = inject('site');
const asf = (n: string) => dataPath('cmu', 'asf', `${n}.asf`);
const amc = (n: string) => dataPath('cmu', 'amc', `${n}.amc`);

async function choose(s: Session, files: string[]): Promise<void> {
  await s.page.setInputFiles('[data-testid="open-files"]', files);
}

/** The command line on the same file(s), in this process: its JSON report (and PNG when asked). */
async function cliReport(args: string[], pngWidth?: number): Promise<{ report: Record<string, number>; png: PlotPixels | null }> {
  const dir = mkdtempSync(join(tmpdir(), 'pp-cli-e2e-'));
  const quiet = vi.spyOn(process.stderr, 'write').mockImplementation(() => true);
  try {
    const extra = pngWidth ? ['--png', join(dir, 'o.png'), '--width', String(pngWidth)] : [];
    expect(await analyze([...args, '--json', join(dir, 'o.json'), ...extra, '--quiet'])).toBe(0);
    const report = JSON.parse(readFileSync(join(dir, 'o.json'), 'utf8')) as Record<string, number>;
    return { report, png: pngWidth ? decodePng(readFileSync(join(dir, 'o.png'))) : null };
  } finally {
    quiet.mockRestore();
    rmSync(dir, { recursive: true, force: true });
  }
}

/** The CLI's PNG (8-bit RGBA, filter 0 rows) as plot pixels. */
function decodePng(b: Buffer): PlotPixels {
  const width = b.readUInt32BE(16);
  const height = b.readUInt32BE(20);
  const idat: Buffer[] = [];
  for (let o = 8; o < b.length;) {
    const len = b.readUInt32BE(o);
    if (b.toString('ascii', o + 4, o + 8) === 'IDAT') idat.push(b.subarray(o + 8, o + 8 + len));
    o += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const data = new Uint8Array(width * height * 4);
  for (let y = 0; y < height; y++) data.set(raw.subarray(y * (width * 4 + 1) + 1, (y + 1) * (width * 4 + 1)), y * width * 4);
  return { width, height, data };
}

describeData('real CMU files', () => {
  let s: Session;
  const tmp = mkdtempSync(join(tmpdir(), 'pp-bad-'));

  beforeAll(async () => {
    s = await openBrowser({ width: 1280, height: 720 });
    await s.page.goto(site.isolated);
    await waitStatus(s.page, /^walking — .* ready$/);
  });
  afterAll(async () => {
    expect(s.problems).toEqual([]);
    await s.close();
  });

  it('renders the plot of a chosen ASF + AMC and says so in the status line', async () => {
    const before = await plotPixels(s.page, 2);
    await choose(s, [asf('135'), amc('135_04')]);
    await waitStatus(s.page, /^135_04\.amc — 1316 frames at 120 fps — Z\/Z\* ready$/);
    await waitPlotComplete(s.page);
    await shot(s.page, '10-cmu-135_04');
    const after = await plotPixels(s.page, 2);
    expect(changedShare(before, after)).toBeGreaterThan(0.2);
    const p = lagProfile(await plotPixels(s.page), 1316);
    // the identity axis is Z = 1; far lags are darker
    expect(p.red[0]!).toBeGreaterThan(200);
    expect(p.red[0]!).toBeGreaterThan(p.red[Math.floor(p.red.length / 2)]! + 40);
    expect(await s.page.textContent('[data-testid="clip-list"]')).toContain('135_04.amc');
  });

  it('draws the figure as the clip\'s forward kinematics, and the mirror ghost in the body\'s own plane', async () => {
    // Frame 650 of 135_04 (a front kick): the subject faces about 30° off the room's axes, so
    // a mirror in a plane of the room would not pass for the body's.
    await s.page.$eval('[data-testid="scrubber"]', (el) => {
      const r = el as HTMLInputElement;
      r.value = '650';
      r.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await s.page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.frame === '650');
    await s.page.check('[data-testid="mirror-ghost"]');
    const drawn = await figureProbe(s.page);
    const sk = parseAsf(readFileSync(asf('135'), 'utf8'), '135.asf');
    const clip = clipFromAmc(sk, parseAmc(readFileSync(amc('135_04'), 'utf8'), sk, '135_04.amc'));
    expect(drawn.frame).toBe(650);
    expect(drawn.joints).toEqual(clip.joints.map((j) => j.name));
    expectPose(drawn.pose, jointPositions(clip, 650), '135_04 frame 650');
    const n = expectMirrorImage(drawn);
    const heading = bodyState(clip).heading[650]!;
    expect(Math.abs(heading)).toBeGreaterThan((20 * Math.PI) / 180);
    expect(alignment(n, [Math.cos(heading), -Math.sin(heading)])).toBeGreaterThan(0.999);
    expect(alignment(n, hipAxis(drawn))).toBeGreaterThan(0.9);
    expect(alignment(n, [1, 0])).toBeLessThan(0.95);
    await shot(s.page, '10b-cmu-135_04-mirror');
    await s.page.uncheck('[data-testid="mirror-ghost"]');
  });

  it('finds the same automatic θ½ as the command line on the same file', async () => {
    const { report } = await cliReport(['--asf', asf('135'), '--amc', amc('135_04')]);
    const page = Number(await attr(s.page, 'triangle', 'data-theta-auto'));
    expect(report.thetaHalfAuto).toBe(true);
    expect(Math.abs(page - report.thetaHalf!)).toBeLessThan(1e-9);
    expect(await s.page.textContent('[data-testid="theta-value"]')).toBe(`${report.thetaHalf!.toFixed(1)}°`);
  });

  it('pairs an AMC chosen alone with the skeleton of its subject loaded earlier, saying so', async () => {
    await choose(s, [amc('135_08')]);
    await waitStatus(s.page, /^135_08\.amc — 291 frames at 120 fps — Z\/Z\* ready$/);
    expect(await s.page.textContent('[data-testid="notes"]')).toContain('135_08.amc paired with 135.asf loaded earlier');
  });

  it('asks for the skeleton of an AMC without one, and pairs it when it comes', async () => {
    await choose(s, [amc('02_01')]);
    await s.page.waitForFunction(() => /02_01\.amc needs its skeleton \(02\.asf\)/.test(document.querySelector('[data-testid="notes"]')?.textContent ?? ''));
    await shot(s.page, '11-needs-skeleton');
    await choose(s, [asf('02')]);
    await waitStatus(s.page, /^02_01\.amc — 343 frames at 120 fps — Z\/Z\* ready$/);
    expect(await s.page.textContent('[data-testid="notes"]')).toContain('02_01.amc paired with 02.asf');
  });

  it('reads a BVH file as the command line does: frames, fps, θ½ and the picture', async () => {
    const file = dataPath('cmu', 'bvh', '16_15.daz.bvh');
    await choose(s, [file]);
    const status = await waitStatus(s.page, /^16_15\.daz\.bvh — \d+ frames at \d+(\.\d+)? fps — Z\/Z\* ready$/);
    await waitPlotComplete(s.page);
    await shot(s.page, '12-bvh');
    const [, frames, fps] = /— (\d+) frames at (\d+(?:\.\d+)?) fps/.exec(status)!.map(Number) as [number, number, number];
    const page = await plotPixels(s.page);
    const { report, png } = await cliReport(['--bvh', file], page.width);
    expect(frames).toBe(report.framesUsed);
    expect(fps).toBe(report.fps);
    expect(Number(await attr(s.page, 'triangle', 'data-step'))).toBe(1);
    expect(Math.abs(Number(await attr(s.page, 'triangle', 'data-theta-auto')) - report.thetaHalf!)).toBeLessThan(1e-9);
    // The same picture: per lag (row), the mean red and cyan of the cells; and pixel by pixel,
    // away from the cells' edges (the page draws cells as scaled bitmaps, the CLI per pixel).
    expect([png!.width, png!.height]).toEqual([page.width, page.height]);
    const a = lagProfile(page, frames);
    const b = lagProfile(png!, frames);
    let rows = 0;
    // (Rows near the apex hold few cells, where the page's one extra edge cell weighs.)
    for (let k = 0; k < a.lag.length; k++) {
      if (a.count[k]! < 100 || b.count[k]! < 100) continue;
      rows++;
      expect(Math.abs(a.red[k]! - b.red[k]!), `red at lag ${a.lag[k]!.toFixed(1)}`).toBeLessThan(4);
      expect(Math.abs(a.cyan[k]! - b.cyan[k]!), `cyan at lag ${a.lag[k]!.toFixed(1)}`).toBeLessThan(4);
    }
    expect(rows).toBeGreaterThan(page.height * 0.6);
    const diffs: number[] = [];
    const k = page.width / frames;
    for (let py = 0; py < page.height; py++) {
      for (let px = 0; px < page.width; px++) {
        // Cell (i, j) is centred at x = (i + j)/2, height (j − i)/2 frames (docs/conventions.md).
        const x = (px + 0.5) / k - 0.5;
        const h = (page.height - py - 0.5) / k;
        const i = x - h;
        const j = x + h;
        if (i < 0 || j > frames - 1 || Math.abs(i - Math.round(i)) > 0.25 || Math.abs(j - Math.round(j)) > 0.25) continue;
        const o = (py * page.width + px) * 4;
        diffs.push(Math.max(Math.abs(page.data[o]! - png!.data[o]!), Math.abs(page.data[o + 1]! - png!.data[o + 1]!)));
      }
    }
    diffs.sort((p, q) => p - q);
    expect(diffs.length).toBeGreaterThan(5000);
    // Most pixels to the level; none beyond a neighbouring cell's difference.
    expect(diffs[Math.floor(diffs.length * 0.85)]).toBeLessThanOrEqual(2);
    expect(diffs[diffs.length - 1]).toBeLessThanOrEqual(16);
  });

  it('shows a bad file as an error naming it and its line, and the page stays usable', async () => {
    const lines = readFileSync(amc('09_06'), 'utf8').split('\n');
    const at = lines.findIndex((l, k) => k > 40 && l.startsWith('ltibia'));
    lines[at] = 'ltibia 12.5 oops';
    const bad = join(tmp, '09_99.amc');
    writeFileSync(bad, lines.join('\n'));
    const noise = join(tmp, 'noise.amc');
    writeFileSync(noise, Buffer.from(Array.from({ length: 3000 }, (_, k) => (k * 37) % 256)));
    const txt = join(tmp, 'notes.txt');
    writeFileSync(txt, 'not motion');
    const status = await s.page.textContent('[data-testid="status"]');
    await choose(s, [asf('09'), bad, noise, txt]);
    await s.page.waitForFunction(() => document.querySelectorAll('[data-testid="errors"] li').length >= 2);
    const errors = await s.page.$$eval('[data-testid="errors"] li .msg', (ls) => ls.map((l) => l.textContent ?? ''));
    expect(errors.some((e) => e.startsWith(`09_99.amc:${at + 1}: `) && e.includes('oops'))).toBe(true);
    expect(errors.some((e) => e.startsWith('noise.amc') && /binary|not a text/i.test(e))).toBe(true);
    expect(await s.page.textContent('[data-testid="notes"]')).toContain('notes.txt is not a motion file');
    await shot(s.page, '13-bad-file');
    // Still showing the last good clip, and still answering.
    expect(await s.page.textContent('[data-testid="status"]')).toBe(status);
    await s.page.click('[data-testid="demo-side-kicks"]');
    await waitStatus(s.page, /^side-kicks — .* ready$/);
    await waitPlotComplete(s.page);
    await s.page.click('[data-testid="errors"] li .dismiss');
  });

  it('takes files dropped anywhere on the page', async () => {
    const files = [
      { name: '09.asf', text: readFileSync(asf('09'), 'utf8') },
      { name: '09_06.amc', text: readFileSync(amc('09_06'), 'utf8') },
    ];
    await dropFiles(s.page, files);
    await waitStatus(s.page, /^09_06\.amc — 141 frames at 120 fps — Z\/Z\* ready$/);
    expect(await s.page.isHidden('#drop-overlay')).toBe(true);
  });
});

describeData('a 5000-frame trial at a 1000×500 plot (measured)', () => {
  let s: Session;
  beforeAll(async () => {
    s = await openBrowser({ width: 1700, height: 1000 });
    // Long tasks (> 50 ms) of the page's main thread, to check it never blocks for 200 ms.
    await s.page.addInitScript(() => {
      const w = window as unknown as { ppLongTasks: number[] };
      w.ppLongTasks = [];
      new PerformanceObserver((list) => { for (const e of list.getEntries()) w.ppLongTasks.push(e.duration); }).observe({ type: 'longtask', buffered: true });
      // Every reading progress the bar showed (each change of its value, however fast).
      const p = window as unknown as { ppProgress: number[] };
      p.ppProgress = [];
      addEventListener('DOMContentLoaded', () => {
        const bar = document.querySelector<HTMLProgressElement>('[data-testid="progress"]')!;
        new MutationObserver(() => { if (!bar.hidden) p.ppProgress.push(bar.value); }).observe(bar, { attributes: true, attributeFilter: ['value', 'hidden'] });
      });
    });
    await s.page.goto(site.isolated);
    await waitStatus(s.page, /^walking — .* ready$/);
  });
  afterAll(async () => {
    expect(s.problems).toEqual([]);
    await s.close();
  });

  it('computes the whole plot, then refines a zoomed window to single frames', async () => {
    const size = await s.page.$eval('[data-testid="triangle-canvas"]', (c) => ({ w: (c as HTMLCanvasElement).clientWidth, h: (c as HTMLCanvasElement).clientHeight }));
    await s.page.evaluate(() => { (window as unknown as { ppLongTasks: number[] }).ppLongTasks.length = 0; });
    const t0 = Date.now();
    await choose(s, [asf('135'), amc('135_02')]);
    await waitStatus(s.page, /^135_02\.amc — 5202 frames at 120 fps — Z\/Z\* ready$/, 60_000);
    const wall = Date.now() - t0;
    const inPage = await s.page.evaluate(() => Number(document.body.dataset.loadToPlotMs));
    console.log(`[measure] 135_02.amc (5202 frames, 4.0 MB): choosing the files → first complete plot ${inPage} ms in the page (${wall} ms seen by the test), plot ${size.w}×${size.h} px`);
    await waitPlotComplete(s.page);
    const long = await s.page.evaluate(() => (window as unknown as { ppLongTasks: number[] }).ppLongTasks);
    console.log(`[measure] main thread while reading and plotting 135_02: ${long.length} long tasks, longest ${long.length ? Math.max(...long).toFixed(0) : 0} ms (target ≤ 200 ms)`);
    // Reading showed its progress on the bar, rising (how many steps depends on the machine's
    // speed: the worker reports at most every 50 ms).
    const progress = await s.page.evaluate(() => (window as unknown as { ppProgress: number[] }).ppProgress);
    expect(progress.some((v) => v > 0)).toBe(true);
    for (let k = 1; k < progress.length; k++) expect(progress[k]).toBeGreaterThanOrEqual(progress[k - 1]!);
    expect(Math.max(...progress)).toBeLessThanOrEqual(1);
    // The page's automatic θ½ on a long clip (a grid of every 11th frame, a sample of its pairs)
    // is the command line's.
    const { report } = await cliReport(['--asf', asf('135'), '--amc', amc('135_02')]);
    expect(report.framesUsed).toBe(5202);
    expect(Math.abs(Number(await attr(s.page, 'triangle', 'data-theta-auto')) - report.thetaHalf!)).toBeLessThan(1e-9);
    await shot(s.page, '20-135_02-whole');
    const overviewStep = Number(await s.page.getAttribute('[data-testid="triangle"]', 'data-step'));
    expect(overviewStep).toBeGreaterThan(1);
    const whole = await plotPixels(s.page);

    // Zoom steps: time from the wheel event to the next painted frame, and the draw call itself.
    const box = (await s.page.locator('[data-testid="triangle-canvas"]').boundingBox())!;
    const steps = await s.page.evaluate(async ({ x, y }) => {
      const plot = document.querySelector<HTMLElement>('[data-testid="triangle"]')!;
      const frame = () => new Promise<void>((r) => requestAnimationFrame(() => r()));
      const out: Array<{ latency: number; draw: number }> = [];
      for (let k = 0; k < 12; k++) {
        await frame();
        const t = performance.now();
        plot.dispatchEvent(new WheelEvent('wheel', { deltaY: k < 8 ? -200 : 120, clientX: x, clientY: y, bubbles: true, cancelable: true }));
        await frame();
        await frame();
        out.push({ latency: performance.now() - t, draw: Number(plot.dataset.drawMs) });
      }
      return out;
    }, { x: box.x + box.width * 0.4, y: box.y + box.height * 0.85 });
    const med = (v: number[]) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)]!;
    console.log(`[measure] zoom step at ${size.w}×${size.h}: draw ${med(steps.map((x) => x.draw)).toFixed(1)} ms median (max ${Math.max(...steps.map((x) => x.draw)).toFixed(1)}), wheel → painted frame ${med(steps.map((x) => x.latency)).toFixed(1)} ms median (two animation frames)`);

    for (let k = 0; k < 10; k++) await s.page.mouse.wheel(0, -300);
    await s.page.mouse.move(box.x + box.width * 0.4, box.y + box.height * 0.85);
    const tRefine = Date.now();
    await waitPlotComplete(s.page);
    console.log(`[measure] refinement of the zoomed window to full resolution: ${Date.now() - tRefine} ms`);
    expect(await s.page.getAttribute('[data-testid="triangle"]', 'data-step')).toBe('1');
    const zoomed = await plotPixels(s.page);
    expect(changedShare(whole, zoomed)).toBeGreaterThan(0.3);
    await shot(s.page, '21-135_02-zoomed-refined');
  });
});
