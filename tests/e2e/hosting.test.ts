/**
 * Hosting: the built site on a plain static host under a sub-path (no special headers, so not
 * cross-origin isolated) works; after a first visit the service worker opens it offline (and
 * supplies the isolation headers itself); no request ever leaves the app's own origin.
 */
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { openBrowser, plotPixels, shot, waitPlotComplete, waitStatus, type Session } from './browser';
import { lagProfile } from './pixels';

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

  it('opens offline after the first visit, isolated by its service worker', async () => {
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
    await s.context.setOffline(true);
    try {
      await s.page.reload();
      await waitStatus(s.page, /^walking — 720 frames at 120 fps — Z\/Z\* ready$/);
      await waitPlotComplete(s.page);
      expect(await s.page.evaluate(() => navigator.onLine)).toBe(false);
      expect(await s.page.evaluate(() => crossOriginIsolated)).toBe(true);
      await shot(s.page, '31-offline');
    } finally {
      await s.context.setOffline(false);
    }
  });

  it('asks nothing of any other origin', () => {
    const origin = new URL(site.plain).origin;
    const foreign = requests.filter((u) => !u.startsWith(origin) && !u.startsWith('blob:') && !u.startsWith('data:'));
    expect(requests.length).toBeGreaterThan(5);
    expect(foreign).toEqual([]);
  });
});
