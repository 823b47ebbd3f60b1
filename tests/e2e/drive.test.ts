/**
 * "Drive" in the page: the synthesiser's walk with turns, its motion graph found by the page,
 * a target 3 m away typed into the form; the figure walks there on the graph and the walk is
 * added as a clip. Ground truth: the command line (`npm run synthesize`'s own code, on the same
 * synthesised files, with the same seed and settings) must end at the same place, with the same
 * paths; and the target itself (within the reach of 0.5 m). Bad settings get a clear message
 * and lose nothing.
 */
import { afterAll, beforeAll, expect, inject, it } from 'vitest';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { runSynthesize, type SynthesizeReport } from '../../src/cli/synthesize';
import { parseAmc } from '../../src/mocap/amc';
import { parseAsf } from '../../src/mocap/asf';
import { parseBvh } from '../../src/mocap/bvh';
import { clipFromAmc } from '../../src/mocap/clip';
import { bodyState } from '../../src/mocap/state';
import { synthesize } from '../../src/mocap/synth';
import { closeSession, openDemoPage, shot, waitStatus, type Session } from './browser';

const site = inject('site');
let s: Session;
const dir = mkdtempSync(join(tmpdir(), 'pp-drive-e2e-'));
const TARGET: [number, number] = [3, 0];
const SEED = 1;

beforeAll(async () => {
  s = await openDemoPage(site.isolated, { width: 1440, height: 900 });
});

afterAll(() => closeSession(s, dir));

const panel = (page: Page) => page.$eval('[data-testid="drive-panel"]', (e) => ({ ...(e as HTMLElement).dataset }) as Record<string, string>);
const driveStatus = async (page: Page) => (await page.textContent('[data-testid="synth-status"]')) ?? '';
const clipNames = (page: Page) => page.$$eval('[data-testid="clip-list"] li, #clips-host li', (li) => li.map((e) => e.textContent ?? ''));

async function fillForm(page: Page, v: Record<string, string>): Promise<void> {
  for (const [k, val] of Object.entries(v)) await page.fill(`[data-testid="synth-target"] [data-testid="synth-${k}"]`, val);
}

/** The command line's run on the same synthesised files. */
async function cliRun(target: [number, number]): Promise<SynthesizeReport> {
  const synth = synthesize('walking-turns');
  writeFileSync(join(dir, 'walking-turns.asf'), synth.asf);
  writeFileSync(join(dir, 'walking-turns.amc'), synth.amc);
  const { report } = await runSynthesize({
    asf: join(dir, 'walking-turns.asf'), amc: join(dir, 'walking-turns.amc'), target, start: [0, 0], seconds: 30, seed: SEED, betaM: 0.5, maxTurnDeg: 15,
  });
  return report;
}

it('walks the figure to a target 3 m away typed into the form, as the command line does', async () => {
  const { page } = s;
  await page.click('[data-testid="demo-walking-turns"]');
  await waitStatus(page, /^walking-turns — .* ready$/, 60_000);
  await page.waitForFunction(() => /ready to walk walking-turns/.test(document.querySelector('[data-testid="synth-status"]')?.textContent ?? ''),
    undefined, { timeout: 120_000, polling: 100 });
  await fillForm(page, { x: String(TARGET[0]), z: String(TARGET[1]), beta: '0.5', seed: String(SEED), 'max-turn': '15' });
  await page.click('[data-testid="synth-go"]');
  await page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="drive-panel"]')!.dataset.state === 'done',
    undefined, { timeout: 120_000, polling: 100 });
  const d = await panel(page);
  const status = await driveStatus(page);
  expect(status).toMatch(/^reached target in \d+\.\d s \(\d+ paths\)/);
  expect(d.reached).toBe('true');
  const root: [number, number] = [Number(d.rootX), Number(d.rootZ)];
  expect(Math.hypot(root[0] - TARGET[0], root[1] - TARGET[1])).toBeLessThanOrEqual(0.5);
  // The walk is a clip of its own, shown in the figure and the status line.
  expect(d.clip).toBe('walking-turns → (3.0, 0.0)');
  await waitStatus(page, /^walking-turns → \(3\.0, 0\.0\) — /, 60_000);

  // Independently, in Node: the command line's code on the same clip, seed and settings.
  const r = await cliRun(TARGET);
  expect(r.reached).toBe(true);
  expect(Math.hypot(root[0] - TARGET[0], root[1] - TARGET[1])).toBeCloseTo(r.finalDistance_m, 3);
  expect(status.startsWith(`reached target in ${r.timeToTarget_s!.toFixed(1)} s (`)).toBe(true);
  // The path sequence exported by the page is the command line's.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('[data-testid="synth-export-paths-json"]')]);
  const file = join(dir, download.suggestedFilename());
  await download.saveAs(file);
  expect(JSON.parse(readFileSync(file, 'utf8')).paths).toEqual(r.paths);
  // AMC (with its ASF) and BVH are offered for the synthesised source.
  for (const kind of ['amc', 'asf', 'bvh']) expect(await page.isEnabled(`[data-testid="synth-export-${kind}"]`)).toBe(true);
  const [bvh] = await Promise.all([page.waitForEvent('download'), page.click('[data-testid="synth-export-bvh"]')]);
  await bvh.saveAs(join(dir, 'drive.bvh'));
  expect(readFileSync(join(dir, 'drive.bvh'), 'utf8')).toMatch(/^HIERARCHY/);
  // The figure marks the target on its floor while the walk is shown.
  expect(await page.getAttribute('[data-testid="figure"]', 'data-marker')).toBe(`${TARGET[0]},${TARGET[1]}`);
  // P drawn, with the row of the path played last marked.
  const pMap = await page.$eval('[data-testid="synth-p"]', (c) => ({ n: Number((c as HTMLElement).dataset.n), row: Number((c as HTMLElement).dataset.row), hidden: (c as HTMLElement).hidden }));
  expect(pMap.hidden).toBe(false);
  expect(pMap.n).toBeGreaterThan(1);
  expect(pMap.row).toBeGreaterThanOrEqual(0);
  expect(pMap.row).toBeLessThan(pMap.n);
  // Following playback: at the walk's first frame the first path played is lit on the source's
  // graph and its row marked on P; at the last, the last path's (the exported sequence is the truth).
  const lit = () => page.evaluate(() => {
    const p = document.querySelector<HTMLElement>('[data-testid="drive-panel"]')!.dataset;
    const el = document.querySelectorAll('[data-testid="synth-graph"] .mg-cursor');
    return { path: p.currentPath, edge: p.currentEdge, count: el.length, ids: [...el].map((e) => e.getAttribute('data-id')), title: el[0]?.querySelector('title')?.textContent ?? '', row: document.querySelector<HTMLElement>('[data-testid="synth-p"]')!.dataset.row };
  });
  await page.click('button[data-act="first"]');
  await page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="drive-panel"]')!.dataset.currentPath !== undefined, undefined, { polling: 50, timeout: 10_000 });
  const first = await lit();
  expect(first.count).toBe(1);
  expect(first.ids).toEqual([first.edge]);
  expect(first.row).toBe(first.path);
  if (r.paths[0]!.edge) expect(first.title.startsWith(`${r.paths[0]!.edge} (`)).toBe(true);
  // The figure at the walk's last frame, standing by the marked target.
  await page.click('button[data-act="last"]');
  await page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.frame !== '0', undefined, { polling: 50 });
  const last = await lit();
  expect(last.count).toBe(1);
  expect(last.row).toBe(last.path);
  if (r.paths.at(-1)!.edge) expect(last.title.startsWith(`${r.paths.at(-1)!.edge} (`)).toBe(true);
  await page.locator('[data-testid="figure"]').scrollIntoViewIfNeeded();
  await shot(page, 'drive');
});

it('a click on the figure’s floor sets the target there, and the figure walks toward it', async () => {
  const { page } = s;
  const canvas = page.locator('[data-testid="figure"] canvas');
  await canvas.scrollIntoViewIfNeeded();
  const box = (await canvas.boundingBox())!;
  const before = (await panel(page)).clip;
  // Low in the picture: the floor in front of the figure (the camera looks down on it).
  await canvas.click({ position: { x: box.width * 0.3, y: box.height * 0.85 } });
  await page.waitForFunction((c) => {
    const d = document.querySelector<HTMLElement>('[data-testid="drive-panel"]')!.dataset;
    return d.state === 'done' && d.clip !== c;
  }, before, { timeout: 120_000, polling: 100 });
  const target: [number, number] = [Number(await page.inputValue('[data-testid="synth-x"]')), Number(await page.inputValue('[data-testid="synth-z"]'))];
  expect(target.every(Number.isFinite)).toBe(true);
  expect(target).not.toEqual(TARGET);
  const d = await panel(page);
  console.log(`[drive e2e] clicked the floor at (${target.join(', ')}): ${await driveStatus(page)}`);
  expect(d.clip).toBe(`walking-turns → (${target[0].toFixed(1)}, ${target[1].toFixed(1)})`);
  expect(await page.getAttribute('[data-testid="figure"]', 'data-marker')).toBe(`${target[0]},${target[1]}`);
  const left = Math.hypot(Number(d.rootX) - target[0], Number(d.rootZ) - target[1]);
  // It walked toward the point from the origin it starts at; when it says it arrived, it did.
  expect(left).toBeLessThan(Math.hypot(...target));
  if (d.reached === 'true') expect(left).toBeLessThanOrEqual(0.5);
  await shot(page, 'drive-floor-click');
});

it('Stop keeps the walk so far: added as a clip of its own, exportable', async () => {
  const { page } = s;
  await page.check('[data-testid="synth-random"]');
  try {
    await stopWalkAfterOneSecond(page);
    await page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="drive-panel"]')!.dataset.state === 'stopped', undefined, { timeout: 30_000, polling: 50 });
    const status = await driveStatus(page);
    expect(status).toMatch(/^stopped after (\d+\.\d) s \(\d+ paths?\), random walk; the walk so far is added$/);
    const walked = Number(/after (\d+\.\d) s/.exec(status)![1]);
    expect(walked).toBeGreaterThanOrEqual(1);
    expect(walked).toBeLessThan(30);
    const d = await panel(page);
    expect(d.clip).toBe('walking-turns → random walk (seed 1) (stopped)');
    await waitStatus(page, /^walking-turns → random walk \(seed 1\) \(stopped\) — /, 60_000);
    const [bvh] = await Promise.all([page.waitForEvent('download'), page.click('[data-testid="synth-export-bvh"]')]);
    await bvh.saveAs(join(dir, 'stopped.bvh'));
    // The file holds what was walked: its frames, at the clip's rate, are the time the status gives.
    const back = parseBvh(readFileSync(join(dir, 'stopped.bvh'), 'utf8'), 'stopped.bvh').clip;
    expect((back.nFrames - 1) / back.fps).toBeCloseTo(walked, 1);
  } finally {
    await page.uncheck('[data-testid="synth-random"]');
  }
});

/**
 * Starts a random walk (it runs its whole 30 s unless stopped) and stops it once it has walked
 * a little. Stop is pressed inside the page, as the status first shows a second walked: a press
 * sent from the test would race the walk, which a fast machine finishes before it lands.
 */
async function stopWalkAfterOneSecond(page: Page): Promise<void> {
  await page.evaluate(() => {
    const status = document.querySelector('[data-testid="synth-status"]')!;
    const watch = new MutationObserver(() => {
      if (!/walking… ([1-9]|\d\d)\.\d s/.test(status.textContent ?? '')) return;
      watch.disconnect();
      document.querySelector<HTMLButtonElement>('[data-testid="synth-stop"]')!.click();
    });
    watch.observe(status, { childList: true, characterData: true, subtree: true });
  });
  await page.click('[data-testid="synth-go"]');
}

it('refuses a target that is not a number, with a clear message, and loses nothing', async () => {
  const { page } = s;
  const before = await panel(page);
  const clips = await clipNames(page);
  const shown = await page.textContent('[data-testid="status"]');
  for (const [x, z, field] of [['three', '0', 'target x'], ['1', 'NaN', 'target z'], ['', '2', 'target x']] as const) {
    await fillForm(page, { x, z });
    await page.click('[data-testid="synth-go"]');
    expect(await driveStatus(page)).toBe(`Drive: ${field} expects metres (a number within ±1000), got "${field === 'target x' ? x : z}"`);
    const after = await panel(page);
    expect(after.state).toBe('error');
    expect([after.rootX, after.rootZ, after.reached, after.clip]).toEqual([before.rootX, before.rootZ, before.reached, before.clip]);
    expect(await clipNames(page)).toEqual(clips);
    expect(await page.textContent('[data-testid="status"]')).toBe(shown);
    expect(await page.getAttribute(`[data-testid="synth-${field === 'target x' ? 'x' : 'z'}"]`, 'aria-invalid')).toBe('true');
  }
  // The last drive's exports are still there.
  expect(await page.isEnabled('[data-testid="synth-export-paths-json"]')).toBe(true);
});

it('a clip opened as ASF + AMC is written back as AMC on its own ASF: the command line’s walk, Ψ to 1e-6', { timeout: 300_000 }, async () => {
  const { page } = s;
  const synth = synthesize('walking-turns');
  writeFileSync(join(dir, 'turns.asf'), synth.asf);
  writeFileSync(join(dir, 'turns.amc'), synth.amc);
  await page.setInputFiles('[data-testid="open-files"]', [join(dir, 'turns.asf'), join(dir, 'turns.amc')]);
  await waitStatus(page, /^turns\.amc — .* ready$/, 60_000);
  // Its motion graph found (the Drive status keeps the last drive's words until Go).
  await page.waitForFunction(() => {
    const g = document.querySelector<HTMLElement>('#graph-panel')!.dataset;
    return g.state === 'done' && g.clip === 'turns.amc';
  }, undefined, { timeout: 120_000, polling: 100 });
  await fillForm(page, { x: '-1', z: '2.5', beta: '0.5', seed: '2', 'max-turn': '15' });
  await page.click('[data-testid="synth-go"]');
  await page.waitForFunction(() => {
    const d = document.querySelector<HTMLElement>('[data-testid="drive-panel"]')!.dataset;
    return d.state === 'done' && d.clip === 'turns.amc → (-1.0, 2.5)';
  }, undefined, { timeout: 120_000, polling: 100 });
  const save = async (kind: string, name: string) => {
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click(`[data-testid="synth-export-${kind}"]`)]);
    await dl.saveAs(join(dir, name));
    return { text: readFileSync(join(dir, name), 'utf8'), suggested: dl.suggestedFilename() };
  };
  const asf = await save('asf', 'page.asf');
  expect(asf.suggested).toBe('turns.asf');
  expect(asf.text).toBe(synth.asf);
  const amc = await save('amc', 'page.amc');
  // The command line on the same files and settings writes its AMC; both read back alike.
  await runSynthesize({ asf: join(dir, 'turns.asf'), amc: join(dir, 'turns.amc'), target: [-1, 2.5], start: [0, 0], seconds: 30, seed: 2, betaM: 0.5, maxTurnDeg: 15, amcOut: join(dir, 'cli.amc') });
  const sk = parseAsf(synth.asf, 'turns.asf');
  const fromPage = clipFromAmc(sk, parseAmc(amc.text, sk, 'page.amc'), 'page');
  const fromCli = clipFromAmc(sk, parseAmc(readFileSync(join(dir, 'cli.amc'), 'utf8'), sk, 'cli.amc'), 'cli');
  expect(fromPage.nFrames).toBe(fromCli.nFrames);
  const a = bodyState(fromPage).psi, b = bodyState(fromCli).psi;
  let worst = 0;
  for (let k = 0; k < a.length; k++) worst = Math.max(worst, Math.abs(a[k]! - b[k]!));
  expect(worst).toBeLessThan(1e-6);
});

