/**
 * Smaller things on real files (../shared/data): the NPY export says when it is subsampled
 * and offers every frame of the visible range; two clips of one name are told apart; the
 * eyes and fingers of a BVH skeleton are not drawn; the camera frames a clip's whole height.
 */
import { afterAll, beforeAll, expect, inject, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { decodeNpy } from '../../src/similarity/npy';
import { dataPath, describeData } from '../dataDir';
import { closeSession, openDemoPage, shot, waitPlotComplete, waitStatus, type Session } from './browser';
import { figureProbe } from './figure';

const site = inject('site');
let s: Session;

describeData('details on real files', () => {
  beforeAll(async () => {
    s = await openDemoPage(site.isolated, { width: 1440, height: 900 });
  });
  afterAll(() => closeSession(s));

  it('says when the NPY export is subsampled, and exports every frame of the visible range', async () => {
    await s.page.setInputFiles('[data-testid="open-files"]', [dataPath('cmu', 'asf', '14.asf'), dataPath('cmu', 'amc', '14_20.amc')]);
    await waitStatus(s.page, /^14_20\.amc — 4644 frames .*Z\/Z\* ready$/, 90_000);
    const note = s.page.locator('#plot-host [data-testid="npy-note"]');
    expect(await note.isVisible()).toBe(true);
    const step = Number(/1 frame in (\d+)/.exec((await note.textContent()) ?? '')?.[1]);
    expect(step).toBeGreaterThan(1);
    // The whole 4644-frame clip at every frame is too big for one array: offered once zoomed in.
    const full = s.page.locator('#plot-host [data-testid="export-npy-full"]');
    expect(await full.isDisabled()).toBe(true);
    await shot(s.page, '95-npy-note-fit');
    await s.page.click('header .brand');
    // Zoom in until every frame of the view fits one array, while the view is still subsampled.
    for (let k = 0; k < 12 && (await full.isDisabled()); k++) await s.page.keyboard.press('+');
    await waitPlotComplete(s.page, 60_000);
    expect(await full.isVisible(), 'still subsampled, every frame offered').toBe(true);
    expect(await full.isDisabled()).toBe(false);
    expect(await note.textContent()).toMatch(/1 frame in \d+/);
    const downloads = Promise.all([s.page.waitForEvent('download'), s.page.waitForEvent('download')]);
    const [d1, d2] = await Promise.all([downloads, full.click()]).then(([d]) => d);
    const names = [d1.suggestedFilename(), d2.suggestedFilename()].sort();
    expect(names.every((n) => !/_step\d/.test(n)), names.join(', ')).toBe(true);
    const m = /_i(\d+)-(\d+)_j(\d+)-(\d+)\.npy$/.exec(names[0]!)!;
    const [i0, i1, j0, j1] = m.slice(1).map(Number) as [number, number, number, number];
    const npy = decodeNpy(readFileSync((await d1.path())!));
    expect(npy.shape).toEqual([i1 - i0, j1 - j0]);
    await shot(s.page, '96-npy-full-zoomed');
  });

  it('tells two clips of the same name apart', async () => {
    const bvh = dataPath('cmu', 'bvh', '01_01.bvh');
    await s.page.setInputFiles('[data-testid="open-files"]', [bvh]);
    await waitStatus(s.page, /^01_01\.bvh — /, 90_000);
    await s.page.setInputFiles('[data-testid="open-files"]', [bvh]);
    await s.page.waitForFunction(() => [...document.querySelectorAll('[data-testid="clip-list"] .clip-name')].filter((e) => e.textContent!.startsWith('01_01.bvh')).length === 2, undefined, { timeout: 90_000 });
    const names = await s.page.$$eval('[data-testid="clip-list"] .clip-name', (els) => els.map((e) => e.textContent!));
    const same = names.filter((n) => n.startsWith('01_01.bvh'));
    expect(new Set(same).size, same.join(' | ')).toBe(2);
    expect(same.sort()).toEqual(['01_01.bvh (1)', '01_01.bvh (2)']);
    await s.page.locator('[data-testid="clip-list"]').scrollIntoViewIfNeeded();
    await shot(s.page, '97-same-name-clips');
  });

  it('draws a Daz BVH without its eyes and fingers', async () => {
    await s.page.setInputFiles('[data-testid="open-files"]', [dataPath('cmu', 'bvh', '16_15.daz.bvh')]);
    await waitStatus(s.page, /^16_15\.daz\.bvh — /, 90_000);
    await s.page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.frame !== undefined);
    const f = await figureProbe(s.page);
    const outside = f.joints.filter((n) => /eye|thumb|index|mid\d|ring|pinky/i.test(n));
    expect(outside.length, 'the file has eyes and fingers').toBeGreaterThan(10);
    expect(f.hidden.sort()).toEqual(outside.sort());
    for (const [, child] of f.bones) expect(outside, `bone to ${child}`).not.toContain(child);
    // The limbs of the model are all there.
    for (const n of ['lThigh', 'rShin', 'lShldr', 'rForeArm', 'head', 'lHand']) expect(f.bones.some(([, c]) => c === n), n).toBe(true);
    await s.page.locator('[data-testid="figure"]').scrollIntoViewIfNeeded();
    await shot(s.page, '98-bvh-no-fingers');
  });

  it('frames the clip\'s whole height: raised hands stay in the picture', async () => {
    // 13_31: hands raised over the head at times.
    await s.page.setInputFiles('[data-testid="open-files"]', [dataPath('cmu', 'asf', '13.asf'), dataPath('cmu', 'amc', '13_31.amc')]);
    await waitStatus(s.page, /^13_31\.amc — /, 90_000);
    const top = await s.page.evaluate(() => {
      const fig = document.querySelector<HTMLElement>('[data-testid="figure"]')!;
      return Number(fig.dataset.viewTop ?? NaN);
    });
    expect(top, 'the highest joint of the clip, projected at the start, is inside the view (0 = top edge, 1 = bottom)').toBeGreaterThan(0.02);
    await shot(s.page, '99-framing-13_31');
  });
});
