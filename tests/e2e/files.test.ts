/**
 * Real CMU files chosen in the page (and dropped on it): their plot and status, pairing of
 * AMCs with skeletons, bad files, and the measured targets for a 5000-frame trial.
 */
import { afterAll, beforeAll, expect, inject, it } from 'vitest';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { dataPath, describeData } from '../dataDir';
import { openBrowser, plotPixels, shot, waitPlotComplete, waitStatus, type Session } from './browser';
import { changedShare, lagProfile } from './pixels';

const site = inject('site');
const asf = (n: string) => dataPath('cmu', 'asf', `${n}.asf`);
const amc = (n: string) => dataPath('cmu', 'amc', `${n}.amc`);

async function choose(s: Session, files: string[]): Promise<void> {
  await s.page.setInputFiles('[data-testid="open-files"]', files);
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

  it('reads a BVH file', async () => {
    await choose(s, [dataPath('cmu', 'bvh', '16_15.daz.bvh')]);
    await waitStatus(s.page, /^16_15\.daz\.bvh — \d+ frames at \d+(\.\d+)? fps — Z\/Z\* ready$/);
    await waitPlotComplete(s.page);
    await shot(s.page, '12-bvh');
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
    await s.page.evaluate((fs) => {
      const dt = new DataTransfer();
      for (const f of fs) dt.items.add(new File([f.text], f.name, { type: 'text/plain' }));
      const target = document.querySelector('.figure-panel')!;
      target.dispatchEvent(new DragEvent('dragenter', { dataTransfer: dt, bubbles: true }));
      target.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
      target.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, files);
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
      // The largest reading progress the bar showed.
      const p = window as unknown as { ppProgress: number };
      p.ppProgress = 0;
      setInterval(() => {
        const bar = document.querySelector<HTMLProgressElement>('[data-testid="progress"]');
        if (bar && !bar.hidden) p.ppProgress = Math.max(p.ppProgress, bar.value);
      }, 5);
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
    console.log(`[measure] main thread while reading and plotting 135_02: ${long.length} long tasks, longest ${long.length ? Math.max(...long).toFixed(0) : 0} ms`);
    expect(Math.max(0, ...long)).toBeLessThan(200);
    // Reading showed its progress on the bar along the way.
    expect(await s.page.evaluate(() => (window as unknown as { ppProgress: number }).ppProgress)).toBeGreaterThan(0.3);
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
