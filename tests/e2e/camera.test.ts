/**
 * The camera panel end to end in headless Chromium: Chromium's fake webcam plays a .y4m this
 * test writes — a figure on a static background, first empty, then moving both arms together,
 * then one arm — and the test checks that the mask follows the drawn figure, that the live
 * plot's identity axis is white for the symmetric part and red for the one-arm part, that the
 * panel says how many frames it dropped, that exports work, that a denied permission shows the
 * message, and that video files are analysed frame by frame: every frame of a webm whose
 * frames the test drew, the same result twice (once on a busy page), and every frame of a real
 * mp4 when present. How fast the pipeline runs is printed, not asserted.
 *
 * It uses the shared build (tests/e2e/setup.ts); PP_CAMERA_SITE=<url> tests another served
 * build instead.
 */
import { chromium, type BrowserContext, type Page } from 'playwright-core';
import { existsSync, mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { figureMask, performancePose, type Performance } from '../../src/camera/figure';
import { centroid, maskMoments } from '../../src/camera/grid';
import { growShrink } from '../../src/camera/image';
import { decodeNpy } from '../../src/similarity/npy';
import { DATA_DIR } from '../dataDir';
import { writeWebm } from '../webm';
import { ARTIFACTS } from './browser';
import { takeCleanBackground, writeFakeWebcam } from './fakeWebcam';

const W = 640;
const H = 480;
const FPS = 30;
const PERF: Performance = { width: W, height: H, fps: FPS, emptyFrames: 60, symmetricFrames: 75, oneArmFrames: 75 };
const TOTAL = PERF.emptyFrames + PERF.symmetricFrames + PERF.oneArmFrames;
const GROW = 2;
/** Frames the live test records: more than one loop of the clip. */
const RECORDED = 250;
const BASE_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

interface Truth { area: number; cx: number; cy: number }

let work = '';
let y4m = '';
let siteUrl = '';
let truth: Truth[] = [];

/** The truth the pipeline should find: the drawn figure closed by the same grow/shrink. */
function truthOf(k: number): Truth {
  const pose = performancePose(PERF, k);
  if (!pose) return { area: 0, cx: NaN, cy: NaN };
  const full = figureMask(pose, W, H);
  const m0 = maskMoments(full, W, H);
  // Closing acts within GROW pixels of the figure: a crop with a margin is exact and fast.
  const pad = GROW + 2;
  const x0 = Math.max(0, m0.x0 - pad), y0 = Math.max(0, m0.y0 - pad);
  const cw = Math.min(W, m0.x1 + pad) - x0, ch = Math.min(H, m0.y1 + pad) - y0;
  const crop = new Uint8Array(cw * ch);
  for (let y = 0; y < ch; y++) crop.set(full.subarray((y + y0) * W + x0, (y + y0) * W + x0 + cw), y * cw);
  growShrink(crop, cw, ch, GROW);
  const m = maskMoments(crop, cw, ch);
  const c = centroid(m);
  return { area: m.area, cx: c.x + x0, cy: c.y + y0 };
}

async function launch(extra: string[]): Promise<{ context: BrowserContext; page: Page; problems: string[]; close(): Promise<void> }> {
  const dir = mkdtempSync(join(tmpdir(), 'pp-cam-'));
  const context = await chromium.launchPersistentContext(dir, {
    executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 1280, height: 900 }, acceptDownloads: true,
    args: [...BASE_ARGS, ...extra],
  });
  const page = context.pages()[0] ?? await context.newPage();
  const problems: string[] = [];
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  return { context, page, problems, async close() { await context.close(); rmSync(dir, { recursive: true, force: true }); } };
}

const panelData = (page: Page) => page.evaluate(() => ({ ...document.querySelector<HTMLElement>('[data-testid="camera-panel"]')!.dataset }));

async function waitData(page: Page, key: string, test: (v: string) => boolean, timeout: number): Promise<void> {
  const src = test.toString();
  await page.waitForFunction(([k, f]) => {
    const v = document.querySelector<HTMLElement>('[data-testid="camera-panel"]')?.dataset[k];
    return v !== undefined && (new Function(`return (${f})`)() as (v: string) => boolean)(v);
  }, [key, src] as const, { timeout, polling: 50 });
}

beforeAll(async () => {
  work = mkdtempSync(join(tmpdir(), 'pp-cam-clip-'));
  y4m = join(work, 'figure.y4m');
  writeFakeWebcam(y4m, PERF);
  truth = Array.from({ length: TOTAL }, (_, k) => truthOf(k));
  siteUrl = process.env.PP_CAMERA_SITE ?? inject('site').isolated;
}, 180_000);

afterAll(() => {
  if (work) rmSync(work, { recursive: true, force: true });
});

describe('camera panel with the fake webcam', () => {
  it('masks follow the figure, the identity axis is white then red, and the panel counts what it dropped', async () => {
    const s = await launch(['--use-fake-ui-for-media-stream', '--use-fake-device-for-media-stream', `--use-file-for-fake-video-capture=${y4m}`]);
    const { page } = s;
    try {
      await page.goto(siteUrl);
      await page.fill('[data-testid="countdown"]', '0');
      await page.click('[data-testid="camera-start"]');
      await waitData(page, 'state', (v) => v === 'live', 30_000);
      // Like a person stepping out of view: capture when the camera shows the empty scene.
      const noise = await takeCleanBackground(page, PERF);
      // A clean background: only the sensor noise we drew (±3 per channel) remains.
      expect(noise).toBeLessThan(10);
      await waitData(page, 'frames', (v) => Number(v) >= 1, 30_000);
      const tStart = Date.now();
      // More than one loop of the clip (210 frames, 7 s) recorded, however long that takes: a
      // busy machine drops more frames, and then it takes longer.
      await page.waitForFunction((n) => Number(document.querySelector<HTMLElement>('[data-testid="camera-panel"]')?.dataset.frames) >= n, RECORDED, { timeout: 240_000, polling: 100 });
      const live = await panelData(page);
      const seconds = (Date.now() - tStart) / 1000;
      await page.screenshot({ path: join(ARTIFACTS, 'camera-live.png'), fullPage: true });

      // ---- throughput: printed for the record, not asserted (it is the machine's, not the code's)
      const perf = {
        source: live.source, engine: live.engine,
        fps: Number(live.fps), framesPerSecondOverall: Number(live.frames) / seconds,
        msWorker: Number(live.msWorker), msConvert: Number(live.msConvert), msMask: Number(live.msMask), msGrid: Number(live.msGrid),
        msPage: Number(live.msMain) + Number(live.msGrab), dropped: Number(live.dropped),
      };
      mkdirSync(ARTIFACTS, { recursive: true });
      writeFileSync(join(ARTIFACTS, 'camera-perf.json'), JSON.stringify(perf, null, 2));
      console.log(`[measure] camera pipeline ${perf.source} ${perf.engine}: ${perf.fps.toFixed(1)} fps (last 2 s), worker ${perf.msWorker.toFixed(1)} ms/frame ` +
        `(convert ${perf.msConvert}, mask ${perf.msMask}, grid ${perf.msGrid}), page ${perf.msPage.toFixed(1)} ms, dropped ${perf.dropped}`);
      expect(live.source).toBe('640x480');
      expect(live.engine).toBe('opencv');

      // ---- the recording, frame by frame, read back by scrubbing (after Stop it stays)
      await page.click('[data-testid="camera-stop"]');
      await waitData(page, 'state', (v) => v === 'idle', 10_000);
      // The camera is real time: what the pipeline could not take was dropped, and it says how many.
      const stopped = await panelData(page);
      const said = /Stopped after (\d+) frames \((\d+) dropped while the pipeline was behind\)/.exec((await page.textContent('[data-testid="camera-message"]')) ?? '');
      expect(said, 'the stop message counts frames and drops').not.toBeNull();
      expect(Number(said![1])).toBe(Number(stopped.frames));
      expect(Number(said![2])).toBe(Number(stopped.dropped));
      expect(await page.textContent('[data-testid="camera-stats"]')).toMatch(/\d+ dropped while the pipeline was behind/);
      const rec = await page.evaluate(() => {
        const panel = document.querySelector<HTMLElement>('[data-testid="camera-panel"]')!;
        const scrub = panel.querySelector<HTMLInputElement>('[data-testid="camera-scrub"]')!;
        const out: { t: number; area: number; cx: number; cy: number; zs: number }[] = [];
        const n = Number(scrub.max) + 1;
        for (let k = 0; k < n; k++) {
          scrub.value = String(k);
          scrub.dispatchEvent(new Event('input'));
          const d = panel.dataset;
          out.push({ t: Number(d.scrubTime), area: Number(d.scrubArea), cx: Number(d.scrubCx), cy: Number(d.scrubCy), zs: Number(d.scrubZStarIi) });
        }
        return out;
      });
      expect(rec.length).toBeGreaterThanOrEqual(RECORDED);

      // Align the recording with the clip. The fake camera's clock drifts from the clip's frame
      // count when the machine is busy (late frames are delivered late, not skipped), so the
      // recording is followed frame by frame: each mask must equal the drawn figure of a clip
      // frame at most 3 frames from where its timestamp puts it after the previous match, in
      // order. The start comes from the offset that best explains the first second.
      const wrap = (i: number) => ((i % TOTAL) + TOTAL) % TOTAL;
      const matches = (k: number, p: number) => {
        const tr = truth[wrap(p)]!;
        const r = rec[k]!;
        if (!tr.area || !r.area) return tr.area === r.area ? 0 : Infinity;
        const dc = Math.hypot(tr.cx - r.cx, tr.cy - r.cy);
        const da = Math.abs(r.area / tr.area - 1);
        return dc < 2.5 && da < 0.05 ? dc + 50 * da : Infinity;
      };
      // The recording usually starts in the empty stretch (the background is taken when the
      // scene is empty), where every offset fits: the start is fixed by the first frames that
      // show the figure, 15 of them, each matching one pose of the clip only.
      const shown: number[] = [];
      for (let k = 0; k < rec.length && shown.length < 15; k++) if (rec[k]!.area > 0) shown.push(k);
      let start = 0;
      let startScore = -1;
      for (let c = 0; c < TOTAL; c++) {
        let hits = 0;
        for (const k of shown) if (Number.isFinite(matches(k, c + Math.round((rec[k]!.t - rec[0]!.t) * FPS)))) hits++;
        if (hits > startScore) { startScore = hits; start = c; }
      }
      const clipIndex = new Int32Array(rec.length);
      const matched = new Uint8Array(rec.length);
      let prev = start;
      let drift = 0;
      let resyncs = 0;
      for (let k = 0; k < rec.length; k++) {
        const adv = k === 0 ? 0 : Math.round((rec[k]!.t - rec[k - 1]!.t) * FPS);
        let best = prev + adv;
        let bestS = Infinity;
        for (let d = Math.max(k === 0 ? 0 : 1, adv - 3); d <= adv + 3; d++) {
          const sc = matches(k, prev + d) + 0.01 * Math.abs(d - adv);
          if (sc < bestS) { bestS = sc; best = prev + d; }
        }
        if (!Number.isFinite(bestS) && rec[k]!.area > 0) {
          // Lost (the clock drifted unseen through the empty stretch): re-acquire nearby.
          for (let d = adv - 20; d <= adv + 20; d++) {
            const sc = matches(k, prev + d) + 0.01 * Math.abs(d - adv);
            if (sc < bestS) { bestS = sc; best = prev + d; }
          }
          if (Number.isFinite(bestS)) resyncs++;
        }
        if (Number.isFinite(bestS)) matched[k] = 1;
        drift += best - (prev + adv);
        clipIndex[k] = wrap(best);
        prev = best;
      }
      let checked = 0, good = 0, emptyOk = 0, emptyChecked = 0;
      const seg = (i: number) => (i < PERF.emptyFrames ? 0 : i < PERF.emptyFrames + PERF.symmetricFrames ? 1 : 2);
      const worst: string[] = [];
      const clipOf = (k: number) => clipIndex[k]!;
      for (let k = 0; k < rec.length; k++) {
        const p = clipOf(k);
        // Skip frames next to a cut (the pose jumps there).
        if ([0, PERF.emptyFrames, PERF.emptyFrames + PERF.symmetricFrames, TOTAL].some((b) => Math.abs(p - b) <= 3)) continue;
        if (seg(p) === 0) {
          emptyChecked++;
          if (rec[k]!.area === 0) emptyOk++;
          else if (worst.length < 5) worst.push(`frame ${k} (clip ${p}) should be empty: ${JSON.stringify(rec[k])}`);
          continue;
        }
        checked++;
        if (matched[k]) good++;
        else if (worst.length < 5) worst.push(`frame ${k} (clip ${p}): ${JSON.stringify(rec[k])} vs ${JSON.stringify(truth[p])}`);
      }
      console.log(`[camera e2e] clip frame of the first recorded frame ${start}, clock drift ${drift} frames over ${rec.length} (${resyncs} re-syncs); ${good}/${checked} figure frames within 2.5 px and 5 % area; ${emptyOk}/${emptyChecked} empty frames empty`);
      expect(checked).toBeGreaterThan(100);
      // At most one re-sync per pass through the empty stretch (the clip loops every 7 s).
      const passes = Math.ceil(((rec[rec.length - 1]!.t - rec[0]!.t) * FPS) / TOTAL) + 1;
      expect(resyncs).toBeLessThanOrEqual(passes);
      expect(good / checked, worst.join('\n')).toBeGreaterThan(0.9);
      expect(emptyOk, worst.join('\n')).toBe(emptyChecked);

      // ---- the live plot's identity axis: white for the symmetric part, red for one arm.
      // A recorded frame whose last 14 frames all lie well inside the segment: the right end
      // of the live window then shows only that segment on the identity axis.
      const frameIn = (segment: number) => {
        const start = segment === 1 ? PERF.emptyFrames : PERF.emptyFrames + PERF.symmetricFrames;
        const end = segment === 1 ? PERF.emptyFrames + PERF.symmetricFrames : TOTAL;
        for (let k = rec.length - 1; k >= 14; k--) {
          let inside = true;
          for (let d = 0; d < 14 && inside; d++) {
            const c = clipOf(k - d);
            inside = c >= start + 4 && c < end - 4 && clipOf(k - d) <= clipOf(k);
          }
          if (inside) return k;
        }
        return -1;
      };
      const axisColour = async (k: number) => {
        await page.evaluate((f) => {
          const scrub = document.querySelector<HTMLInputElement>('[data-testid="camera-scrub"]')!;
          scrub.value = String(f);
          scrub.dispatchEvent(new Event('input'));
        }, k);
        return page.evaluate(() => {
          const c = document.querySelector<HTMLCanvasElement>('[data-testid="camera-live-plot"]')!;
          const g = c.getContext('2d')!;
          const w = c.width, h = c.height;
          // The last 12 frames on the identity axis: the cells (i, i), the bottom row's even
          // columns (docs/triangle-plot.md §1). The row above holds (i, i + 1), whose value
          // depends on how far apart two kept frames are, so on what a busy machine dropped.
          const img = g.getImageData(w - 24, h - 1, 24, 1).data;
          let r = 0, gg = 0, n = 0;
          for (let q = 0; q < img.length; q += 8) { if (img[q + 3] === 255) { r += img[q]!; gg += img[q + 1]!; n++; } }
          return { r: r / n, g: gg / n, n, zs: Number(document.querySelector<HTMLElement>('[data-testid="camera-panel"]')!.dataset.scrubZStarIi) };
        });
      };
      const kSym = frameIn(1);
      const kOne = frameIn(2);
      expect(kSym).toBeGreaterThan(0);
      expect(kOne).toBeGreaterThan(0);
      // By default the contrast follows the window (its median Z at half brightness): the
      // symmetric part still reads brighter in cyan than the one-arm part.
      expect(await page.locator('[data-testid="contrast-value"]').textContent()).toMatch(/^auto \((off|Z½ 0\.\d\d)\)$/);
      const symAuto = await axisColour(kSym);
      const oneAuto = await axisColour(kOne);
      expect(symAuto.g).toBeGreaterThan(oneAuto.g + 20);
      // The thesis's picture, Z as it is: contrast off.
      await page.locator('[data-testid="contrast-auto"]').uncheck();
      await page.locator('[data-testid="contrast"]').fill('0');
      expect(await page.locator('[data-testid="contrast-value"]').textContent()).toBe('off');
      const sym = await axisColour(kSym);
      await page.screenshot({ path: join(ARTIFACTS, 'camera-symmetric.png'), fullPage: true });
      const one = await axisColour(kOne);
      await page.screenshot({ path: join(ARTIFACTS, 'camera-one-arm.png'), fullPage: true });
      console.log(`[camera e2e] identity axis: symmetric rgb(${sym.r.toFixed(0)}, ${sym.g.toFixed(0)}) Z*ii ${sym.zs}; one arm rgb(${one.r.toFixed(0)}, ${one.g.toFixed(0)}) Z*ii ${one.zs}; under the automatic contrast symmetric rgb(${symAuto.r.toFixed(0)}, ${symAuto.g.toFixed(0)}), one arm rgb(${oneAuto.r.toFixed(0)}, ${oneAuto.g.toFixed(0)})`);
      expect(sym.n).toBeGreaterThanOrEqual(10);
      // White: both channels bright.
      expect(sym.r).toBeGreaterThan(235);
      expect(sym.g).toBeGreaterThan(0.92 * sym.r);
      expect(sym.zs).toBeGreaterThan(0.95);
      // Red: Z bright, Z* clearly lower.
      expect(one.r).toBeGreaterThan(235);
      expect(one.g).toBeLessThan(0.85 * one.r);
      expect(one.zs).toBeLessThan(0.85);

      // ---- exports: the matrices of the whole recording, then the plot as PNG
      const downloads: { name: string; path: string }[] = [];
      page.on('download', async (d) => { downloads.push({ name: d.suggestedFilename(), path: (await d.path()) ?? '' }); });
      await page.click('[data-testid="camera-export-npy"]');
      await page.click('[data-testid="camera-export-png"]');
      await expect.poll(() => downloads.filter((d) => d.path).length, { timeout: 20_000 }).toBe(3);
      const zFile = downloads.find((d) => /_Z\.npy$/.test(d.name))!;
      const zsFile = downloads.find((d) => /_Zstar\.npy$/.test(d.name))!;
      expect(downloads.some((d) => /\.png$/.test(d.name))).toBe(true);
      const { readFileSync } = await import('node:fs');
      const Z = decodeNpy(readFileSync(zFile.path));
      const Zs = decodeNpy(readFileSync(zsFile.path));
      const n = Z.shape[0]!;
      expect(Z.shape).toEqual([n, n]);
      expect(n).toBe(rec.length);
      for (let i = 0; i < n; i += 7) {
        expect(Z.data[i * n + i]).toBe(rec[i]!.area > 0 ? 1 : 0);
        for (let j = 0; j < n; j += 11) {
          expect(Z.data[i * n + j]).toBe(Z.data[j * n + i]);
          expect(Zs.data[i * n + j]).toBe(Zs.data[j * n + i]);
        }
      }

      // ---- hovering the live plot shows the two body images and their Z, Z*
      // In the full page the camera panel sits below the fold: bring the plot on screen first.
      await page.locator('[data-testid="camera-live-plot"]').scrollIntoViewIfNeeded();
      const box = (await page.locator('[data-testid="camera-live-plot"]').boundingBox())!;
      // Glide in from outside the plot so the canvas sees real pointer moves (a move to where
      // the pointer already is dispatches nothing), to points near the identity axis at the
      // window's right end: the live window ends at the one-arm frame scrubbed to last, whose
      // last 14 frames all show the figure (where the recording ended depends on the machine).
      const hoverText = () => page.textContent('[data-testid="camera-hover"]');
      const pairOf = async () => {
        const m = /frames (\d+) .* and (\d+) .*Z\*/s.exec((await hoverText()) ?? '');
        return m ? [Number(m[1]), Number(m[2])] as const : null;
      };
      let hovered: readonly [number, number] | null = null;
      for (const [fx, fy] of [[0.97, 0.97], [0.95, 0.96], [0.93, 0.97], [0.96, 0.93]] as const) {
        await page.mouse.move(box.x - 10, box.y + box.height + 10);
        await page.mouse.move(box.x + box.width * fx, box.y + box.height * fy, { steps: 6 });
        await expect.poll(pairOf, { timeout: 10_000 }).not.toBeNull();
        hovered = await pairOf();
        if (rec[hovered![0]]!.area > 0) break;
      }
      console.log(`[camera e2e] hovered frames ${hovered!.join(' and ')} of ${rec.length} (areas ${rec[hovered![0]]!.area}, ${rec[hovered![1]]!.area})`);
      expect(rec[hovered![0]]!.area, `hovered frames ${hovered}`).toBeGreaterThan(0);
      const drawn = await page.evaluate(() => {
        const c = document.querySelector<HTMLCanvasElement>('[data-testid="hover-i"]')!;
        const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
        let opaque = 0;
        for (let q = 3; q < d.length; q += 4) if (d[q]! > 128) opaque++;
        return opaque;
      });
      // A body image: the figure's pixels, a sizeable part of the thumbnail.
      expect(drawn).toBeGreaterThan(50);

      // ---- the whole recording in the page's triangle view (shown on Stop)
      await page.waitForSelector('[data-testid="camera-full"] [data-testid="triangle-canvas"]', { timeout: 10_000 });

      // ---- its motion graph, through src/graph
      await page.click('[data-testid="camera-graph"]');
      await page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="camera-graph-result"]')?.dataset.nodes !== undefined, undefined, { timeout: 30_000 });
      const graph = await page.evaluate(() => ({ ...document.querySelector<HTMLElement>('[data-testid="camera-graph-result"]')!.dataset }));
      console.log(`[camera e2e] motion graph: ${graph.nodes} states, ${graph.edges} paths; reading: ${graph.labels}`);
      expect(Number(graph.nodes)).toBeGreaterThan(1);
      expect(s.problems).toEqual([]);
    } finally {
      await s.close();
    }
  }, 300_000);

  it('a denied permission shows the message and the panel keeps working', async () => {
    // No --use-fake-ui-for-media-stream: the permission request is refused.
    const s = await launch(['--use-fake-device-for-media-stream']);
    const { page } = s;
    try {
      await page.goto(siteUrl);
      await page.click('[data-testid="camera-start"]');
      await waitData(page, 'state', (v) => v === 'denied', 20_000);
      const msg = await page.textContent('[data-testid="camera-message"]');
      expect(msg).toMatch(/permission was denied/i);
      expect(msg).toMatch(/video file/i);
      // The rest still works: the button can be pressed again, files can be opened, the page answers.
      expect(await page.isEnabled('[data-testid="camera-start"]')).toBe(true);
      expect(await page.isEnabled('[data-testid="video-file"]')).toBe(true);
      await page.click('[data-testid="demo-jumping-jacks"]');
      await page.waitForFunction(() => /^jumping-jacks — \d+ frames at 120 fps — Z\/Z\* ready$/.test(document.querySelector('[data-testid="status"]')?.textContent ?? ''), undefined, { timeout: 30_000 });
      expect(s.problems).toEqual([]);
    } finally {
      await s.close();
    }
  });
});

/** Frames of the test clip, 30 fps: empty for a second, then a figure sliding right. */
const CLIP_FRAMES = 90;
const CLIP_EMPTY = 30;
/** Centre of the figure drawn in frame k (pixels of the 320 × 240 picture). */
const figureX = (k: number) => 80 + 2.5 * (k - CLIP_EMPTY);

/**
 * A webm whose every frame the test knows: drawn and encoded in the page with VideoEncoder
 * (VP8, one key frame a second, timestamps k/30 s), wrapped in WebM by tests/webm.ts.
 */
async function encodedClip(page: Page): Promise<Uint8Array> {
  const chunks = await page.evaluate(async ({ n, empty }) => {
    const c = new OffscreenCanvas(320, 240);
    const g = c.getContext('2d')!;
    const out: { data: string; timestamp: number; key: boolean }[] = [];
    let failure: unknown = null;
    const enc = new VideoEncoder({
      output: (chunk) => {
        const b = new Uint8Array(chunk.byteLength);
        chunk.copyTo(b);
        let bin = '';
        for (let k = 0; k < b.length; k += 0x8000) bin += String.fromCharCode(...b.subarray(k, k + 0x8000));
        out.push({ data: btoa(bin), timestamp: chunk.timestamp, key: chunk.type === 'key' });
      },
      error: (e) => { failure = e; },
    });
    enc.configure({ codec: 'vp8', width: 320, height: 240, bitrate: 2_000_000, framerate: 30 });
    for (let k = 0; k < n; k++) {
      g.fillStyle = '#d8d4cc'; g.fillRect(0, 0, 320, 240);
      g.fillStyle = '#b0a890'; g.fillRect(0, 200, 320, 40);
      if (k >= empty) {
        const x = 80 + 2.5 * (k - empty);
        g.fillStyle = '#203070';
        g.beginPath(); g.arc(x, 60, 14, 0, 2 * Math.PI); g.fill();
        g.fillRect(x - 18, 78, 36, 80); g.fillRect(x - 16, 158, 12, 60); g.fillRect(x + 4, 158, 12, 60);
      }
      const f = new VideoFrame(c, { timestamp: Math.round((k * 1e6) / 30), duration: Math.round(1e6 / 30) });
      enc.encode(f, { keyFrame: k % 30 === 0 });
      f.close();
    }
    await enc.flush();
    enc.close();
    if (failure) throw new Error(String(failure));
    return out;
  }, { n: CLIP_FRAMES, empty: CLIP_EMPTY });
  expect(chunks).toHaveLength(CLIP_FRAMES);
  return writeWebm(chunks.map((c) => ({ data: new Uint8Array(Buffer.from(c.data, 'base64')), timestamp: c.timestamp, key: c.key })), { width: 320, height: 240 });
}

/**
 * Two seconds recorded by MediaRecorder: a live WebM (Segment and Clusters of unknown size), or
 * with `mimeType` 'video/mp4' a fragmented MP4, which the page does not demux itself.
 */
async function recordedClip(page: Page, mimeType = 'video/webm;codecs=vp8'): Promise<Uint8Array> {
  const b64 = await page.evaluate(async (type) => {
    const c = document.createElement('canvas');
    c.width = 320; c.height = 240;
    const g = c.getContext('2d')!;
    const stream = c.captureStream(30);
    const rec = new MediaRecorder(stream, { mimeType: type, videoBitsPerSecond: 2_000_000 });
    const chunks: Blob[] = [];
    rec.ondataavailable = (e) => chunks.push(e.data);
    const t0 = performance.now();
    rec.start(100);
    await new Promise<void>((done) => {
      const tick = () => {
        const t = (performance.now() - t0) / 1000;
        g.fillStyle = '#d8d4cc'; g.fillRect(0, 0, 320, 240);
        if (t > 0.8) { g.fillStyle = '#203070'; g.fillRect(100 + 60 * t, 60, 40, 140); }
        if (t < 2) requestAnimationFrame(tick); else done();
      };
      tick();
    });
    await new Promise<void>((done) => { rec.onstop = () => done(); rec.stop(); });
    const buf = new Uint8Array(await new Blob(chunks).arrayBuffer());
    let bin = '';
    for (let k = 0; k < buf.length; k += 0x8000) bin += String.fromCharCode(...buf.subarray(k, k + 0x8000));
    return btoa(bin);
  }, mimeType);
  return new Uint8Array(Buffer.from(b64, 'base64'));
}

interface FileAnalysis {
  frames: { t: number; area: number; cx: number }[];
  dataset: Record<string, string | undefined>;
  Z: Float32Array;
  Zstar: Float32Array;
  n: number;
}

/** Opens a video file in the panel, waits for every frame, reads the recording back and exports Z, Z*. */
async function analyseFile(page: Page, file: { name: string; mimeType: string; buffer: Buffer }, timeout = 120_000): Promise<FileAnalysis> {
  await page.evaluate(() => { delete document.querySelector<HTMLElement>('[data-testid="camera-panel"]')!.dataset.videoDone; });
  await page.setInputFiles('[data-testid="video-file"]', file);
  await waitData(page, 'videoDone', (v) => v === 'true', timeout);
  const frames = await page.evaluate(() => {
    const panel = document.querySelector<HTMLElement>('[data-testid="camera-panel"]')!;
    const scrub = panel.querySelector<HTMLInputElement>('[data-testid="camera-scrub"]')!;
    const out: { t: number; area: number; cx: number }[] = [];
    for (let k = 0; k <= Number(scrub.max); k++) {
      scrub.value = String(k);
      scrub.dispatchEvent(new Event('input'));
      out.push({ t: Number(panel.dataset.scrubTime), area: Number(panel.dataset.scrubArea), cx: Number(panel.dataset.scrubCx) });
    }
    return out;
  });
  const dataset = await panelData(page);
  const files: Promise<import('playwright-core').Download>[] = [];
  const two = new Promise<void>((ok) => {
    const on = (d: import('playwright-core').Download) => { files.push(Promise.resolve(d)); if (files.length === 2) { page.off('download', on); ok(); } };
    page.on('download', on);
  });
  await page.click('[data-testid="camera-export-npy"]');
  await two;
  const got = await Promise.all(files);
  const { readFileSync } = await import('node:fs');
  const npy = async (re: RegExp) => decodeNpy(readFileSync((await got.find((d) => re.test(d.suggestedFilename()))!.path())!));
  const Z = await npy(/_Z\.npy$/);
  const Zs = await npy(/_Zstar\.npy$/);
  return { frames, dataset, Z: Z.data as Float32Array, Zstar: Zs.data as Float32Array, n: Z.shape[0]! };
}

function expectSameAnalysis(a: FileAnalysis, b: FileAnalysis): void {
  expect(b.frames.length).toBe(a.frames.length);
  expect(b.frames).toEqual(a.frames);
  expect(b.n).toBe(a.n);
  expect(Buffer.from(b.Z.buffer, b.Z.byteOffset, b.Z.byteLength).equals(Buffer.from(a.Z.buffer, a.Z.byteOffset, a.Z.byteLength))).toBe(true);
  expect(Buffer.from(b.Zstar.buffer, b.Zstar.byteOffset, b.Zstar.byteLength).equals(Buffer.from(a.Zstar.buffer, a.Zstar.byteOffset, a.Zstar.byteLength))).toBe(true);
}

describe('camera panel with video files', () => {
  // One page for the files below: the vision worker (and opencv.js) starts once.
  let s: Awaited<ReturnType<typeof launch>>;
  let page: Page;
  beforeAll(async () => {
    s = await launch([]);
    page = s.page;
    await page.goto(siteUrl);
  }, 180_000);
  afterAll(async () => {
    expect(s.problems).toEqual([]);
    await s.close();
  });

  it('a webm is analysed frame by frame: every frame once, masks on the figure, the same again on a busy page', async () => {
    const clip = { name: 'figure.webm', mimeType: 'video/webm', buffer: Buffer.from(await encodedClip(page)) };
    const first = await analyseFile(page, clip);
    expect(first.dataset.videoMethod).toBe('decoder');
    // Every frame of the file, once, in order: frame k at k/30 s.
    expect(first.frames).toHaveLength(CLIP_FRAMES);
    expect(first.n).toBe(CLIP_FRAMES);
    expect(Number(first.dataset.fullPlot)).toBe(CLIP_FRAMES);
    first.frames.forEach((f, k) => expect(Math.abs(f.t - k / 30), `frame ${k}`).toBeLessThan(0.001));
    // Empty before the figure enters; then its centroid is where frame k drew it.
    for (let k = 0; k < CLIP_FRAMES; k++) {
      const f = first.frames[k]!;
      if (k < CLIP_EMPTY) { expect(f.area, `frame ${k} is empty`).toBe(0); continue; }
      expect(f.area, `frame ${k}`).toBeGreaterThan(2500);
      expect(Math.abs(f.cx - figureX(k)), `frame ${k}: cx ${f.cx} vs ${figureX(k)}`).toBeLessThan(1.5);
    }
    expect(await page.textContent('[data-testid="camera-stats"]')).toMatch(/every frame analysed/);
    await page.waitForSelector('[data-testid="camera-full"] [data-testid="triangle-canvas"]');

    // Again, with the page's own thread three-quarters busy (long tasks of 30 ms every 40 ms):
    // a real-time player would skip frames; frame by frame gives the same body images.
    await page.evaluate(() => {
      (window as unknown as { ppBusy: number }).ppBusy = window.setInterval(() => { const t = performance.now(); while (performance.now() - t < 30) { /* busy */ } }, 40);
    });
    const second = await analyseFile(page, clip);
    await page.evaluate(() => clearInterval((window as unknown as { ppBusy: number }).ppBusy));
    expectSameAnalysis(first, second);

    // A MediaRecorder file (Segment and Clusters of unknown size) is read to its end too.
    const live = { name: 'recorded.webm', mimeType: 'video/webm', buffer: Buffer.from(await recordedClip(page)) };
    const a = await analyseFile(page, live);
    expect(a.dataset.videoMethod).toBe('decoder');
    expect(a.frames.length).toBeGreaterThan(20);
    for (let k = 1; k < a.frames.length; k++) expect(a.frames[k]!.t).toBeGreaterThan(a.frames[k - 1]!.t);
    expect(a.frames.some((f) => f.area > 2000)).toBe(true);

    // A fragmented MP4 (what MediaRecorder writes) is demuxed from its movie fragments and
    // decoded frame by frame too: the same result every time.
    if (await page.evaluate(() => MediaRecorder.isTypeSupported('video/mp4;codecs=avc1'))) {
      const fragmented = { name: 'recorded.mp4', mimeType: 'video/mp4', buffer: Buffer.from(await recordedClip(page, 'video/mp4;codecs=avc1')) };
      const x = await analyseFile(page, fragmented);
      expect(x.dataset.videoMethod).toBe('decoder');
      expect(x.frames.length).toBeGreaterThan(20);
      for (let k = 1; k < x.frames.length; k++) expect(x.frames[k]!.t).toBeGreaterThan(x.frames[k - 1]!.t);
      expect(x.frames.some((f) => f.area > 2000)).toBe(true);
      expectSameAnalysis(x, await analyseFile(page, fragmented));
    } else {
      console.warn('[camera e2e] this Chromium records no H.264 MP4: fragmented MP4 is not exercised');
    }
    // A codec the page does not hand to the decoder (AV1 in MP4) is stepped through by seeking
    // the browser's player, 30 steps a second, each step waiting for its frame to be shown.
    if (await page.evaluate(() => MediaRecorder.isTypeSupported('video/mp4;codecs=av01'))) {
      const av1 = { name: 'recorded-av1.mp4', mimeType: 'video/mp4', buffer: Buffer.from(await recordedClip(page, 'video/mp4;codecs=av01')) };
      const y = await analyseFile(page, av1);
      expect(y.dataset.videoMethod).toBe('seek');
      expect(y.frames.length).toBeGreaterThan(20);
      for (let k = 1; k < y.frames.length; k++) expect(y.frames[k]!.t).toBeGreaterThan(y.frames[k - 1]!.t);
      expect(y.frames.some((f) => f.area > 2000)).toBe(true);
    } else {
      console.warn('[camera e2e] this Chromium records no AV1 MP4: the seeking fallback is not exercised');
    }
  }, 300_000);

  it('a real clip from the data folder: every frame of the mp4', async (ctx) => {
    const clip = join(DATA_DIR, 'video', 'short_hamilton_clip.mp4');
    if (!existsSync(clip)) { ctx.skip(); return; }
    const h264 = await page.evaluate(async () => (await VideoDecoder.isConfigSupported({ codec: 'avc1.42c01e', codedWidth: 640, codedHeight: 360 })).supported);
    if (!h264) {
      console.warn('[camera e2e] this Chromium has no H.264 decoder: the mp4 test is skipped');
      ctx.skip();
      return;
    }
    const { readFileSync } = await import('node:fs');
    const bytes = readFileSync(clip);
    // The frames the file declares: the count in its video track's sample-size table ('stsz'
    // after the 'vide' handler), found by a plain byte search.
    const declared = bytes.readUInt32BE(bytes.indexOf('stsz', bytes.indexOf('vide')) + 12);
    const t0 = Date.now();
    const r = await analyseFile(page, { name: 'short_hamilton_clip.mp4', mimeType: 'video/mp4', buffer: bytes }, 180_000);
    console.log(`[measure] short_hamilton_clip.mp4 (640×360 H.264) frame by frame: ${r.frames.length} frames in ${((Date.now() - t0) / 1000).toFixed(1)} s, opening to export`);
    expect(r.dataset.videoMethod).toBe('decoder');
    expect(r.frames.length).toBe(declared);
    // 29.97 fps (the manifest): frame k at k / 29.97 s.
    r.frames.forEach((f, k) => expect(Math.abs(f.t - (k * 1001) / 30000), `frame ${k}`).toBeLessThan(0.002));
    expect(Number(r.dataset.frames)).toBe(r.frames.length);
    expect(r.dataset.source).toBe('640x360');
    expect(Number(r.dataset.fullPlot)).toBe(r.frames.length);
    expect(r.n).toBe(r.frames.length);
  }, 300_000);
});
