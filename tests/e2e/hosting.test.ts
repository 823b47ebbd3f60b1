/**
 * Hosting: the built site on a plain static host under a sub-path (no special headers, so not
 * cross-origin isolated) works; after a first visit the service worker opens it with the
 * network cut off (and supplies the isolation headers itself): the page, the demo and a
 * dropped file all work; no request ever leaves the app's own origin. The same offline visit
 * works under `vite preview` (`npm run preview`), whose CORS answers carry `Vary: Origin`.
 */
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { synthesize } from '../../src/mocap/synth';
import { dropFiles, openBrowser, plotPixels, shot, waitPlotComplete, waitStatus, type Session } from './browser';
import { lagProfile } from './pixels';
import { servePreview } from './server';

const site = inject('site');

describe('hosting', () => {
  let s: Session;
  const requests: string[] = [];

  beforeAll(async () => {
    s = await openBrowser({ width: 1280, height: 720 });
    s.page.on('request', (r) => requests.push(r.url()));
  });
  afterAll(async () => {
    expect(s.problems).toEqual([]);
    await s.close();
  });

  it('runs from a sub-path of a plain static host, without isolation headers', async () => {
    await s.page.goto(site.plain);
    await waitStatus(s.page, /^walking — 720 frames at 120 fps — Z\/Z\* ready$/);
    await waitPlotComplete(s.page);
    expect(await s.page.evaluate(() => crossOriginIsolated)).toBe(false);
    const p = lagProfile(await plotPixels(s.page), 720);
    expect(p.red[0]!).toBeGreaterThan(200);
    await shot(s.page, '30-plain-host');
  });

  it('works with the network cut off after the first visit: the page, the demo and a dropped file', async () => {
    await offlineAfterOneVisit(s, '31-offline');
  });

  it('asks nothing of any other origin', () => {
    const origin = new URL(site.plain).origin;
    const foreign = requests.filter((u) => !u.startsWith(origin) && !u.startsWith('blob:') && !u.startsWith('data:'));
    expect(requests.length).toBeGreaterThan(5);
    expect(foreign).toEqual([]);
  });
});

describe('hosting under vite preview (npm run preview)', () => {
  let s: Session;
  let preview: Awaited<ReturnType<typeof servePreview>>;

  beforeAll(async () => {
    preview = await servePreview(site.dist);
    s = await openBrowser({ width: 1280, height: 720 });
  }, 90_000);
  afterAll(async () => {
    // Both closed before anything is checked: a failed check must not leave a server running.
    const problems = s?.problems ?? [];
    await s?.close();
    await preview?.close();
    expect(problems).toEqual([]);
  });

  it('serves the script and stylesheet with Vary: Origin (what the service worker must match past)', async () => {
    const html = await (await fetch(preview.url)).text();
    const script = /<script type="module" crossorigin src="\.\/([^"]+)"/.exec(html)?.[1];
    expect(script).toBeDefined();
    const res = await fetch(new URL(script!, preview.url), { headers: { Origin: new URL(preview.url).origin } });
    expect(res.status).toBe(200);
    expect(res.headers.get('vary') ?? '').toMatch(/origin/i);
  });

  it('opens offline after one visit: the page, the demo and a dropped file', async () => {
    await s.page.goto(preview.url);
    await waitStatus(s.page, /^walking — 720 frames at 120 fps — Z\/Z\* ready$/);
    await waitPlotComplete(s.page);
    expect(await s.page.evaluate(() => crossOriginIsolated)).toBe(true);
    await offlineAfterOneVisit(s, '32-offline-vite-preview');
  });
});

/**
 * With the page visited once: waits for the service worker to have cached the site, cuts the
 * network (the context offline, and every request that still reaches the network aborted),
 * reloads, and checks the page, the demo's plot and a dropped file's analysis.
 */
async function offlineAfterOneVisit(s: Session, shotName: string): Promise<void> {
  const sw = await s.page.evaluate(async () => {
    const reg = await navigator.serviceWorker.ready;
    // installed, its cache filled and in control
    for (let k = 0; k < 400; k++) {
      const keys = (await caches.keys()).filter((c) => c.startsWith('pp-'));
      if (keys.length > 0 && reg.active?.state === 'activated') return { cache: keys[0]!, files: (await (await caches.open(keys[0]!)).keys()).length };
      await new Promise((r) => setTimeout(r, 50));
    }
    return { cache: '', files: 0, state: reg.active?.state ?? reg.installing?.state ?? 'none' };
  });
  expect(sw.cache).toMatch(/^pp-[0-9a-f]{12}$/);
  expect(sw.files).toBeGreaterThan(5);
  // No network at all: the context is offline, and every request that still reaches the
  // network is aborted. (Whether navigator.onLine follows differs between Chromium builds:
  // the test checks what the page does, not the flag.)
  const aborted: string[] = [];
  const failed: string[] = [];
  const onFailed = (r: { url(): string }) => failed.push(r.url());
  await s.context.setOffline(true);
  await s.context.route('**/*', (route) => { aborted.push(route.request().url()); return route.abort('internetdisconnected'); });
  s.page.on('requestfailed', onFailed);
  try {
    await s.page.reload();
    await waitStatus(s.page, /^walking — 720 frames at 120 fps — Z\/Z\* ready$/);
    await waitPlotComplete(s.page);
    expect(await s.page.evaluate(() => crossOriginIsolated)).toBe(true);
    // Styled: the stylesheet came from the cache too.
    expect(await s.page.evaluate(() => document.styleSheets.length)).toBeGreaterThan(0);
    const p = lagProfile(await plotPixels(s.page), 720);
    expect(p.red[0]!).toBeGreaterThan(200);
    await shot(s.page, shotName);
    // A motion file dropped on the page is read (parse worker) and plotted (similarity workers).
    const jj = synthesize('jumping-jacks', { duration: 3 });
    await dropFiles(s.page, [{ name: 'jacks.asf', text: jj.asf }, { name: 'jacks.amc', text: jj.amc }]);
    await waitStatus(s.page, /^jacks\.amc — 360 frames at 120 fps — Z\/Z\* ready$/);
    await waitPlotComplete(s.page);
    const q = lagProfile(await plotPixels(s.page), 360);
    // Jumping jacks: symmetric poses, a white identity axis.
    expect(q.red[0]!).toBeGreaterThan(200);
    expect(q.cyan[0]!).toBeGreaterThan(0.8 * q.red[0]!);
    // Nothing the page asked for failed: every file came from the service worker's cache.
    expect(failed).toEqual([]);
    // What reached the network was refused.
    console.log(`[hosting e2e] offline (${shotName}): ${aborted.length} requests refused by the test's route${aborted.length ? ` (${[...new Set(aborted.map((u) => new URL(u).pathname))].join(', ')})` : ''}`);
  } finally {
    s.page.off('requestfailed', onFailed);
    await s.context.unroute('**/*');
    await s.context.setOffline(false);
  }
}
