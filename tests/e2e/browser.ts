/**
 * Headless Chromium for the e2e tests (the system /usr/bin/chromium, driven by playwright-core;
 * never a downloaded browser), with helpers to read the page back.
 */
import { expect } from 'vitest';
import { chromium, type BrowserContext, type Page } from 'playwright-core';
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { PROJECT_ROOT } from '../dataDir';

export const ARTIFACTS = join(PROJECT_ROOT, 'tests', 'e2e', 'artifacts');

export interface Session {
  context: BrowserContext;
  page: Page;
  /** Console errors and uncaught exceptions seen so far. */
  problems: string[];
  close(): Promise<void>;
}

/**
 * `touch`: a phone's touch screen (touch events, `pointerType` touch) instead of a mouse;
 * `args`: more Chromium switches (e.g. a fake camera).
 */
export async function openBrowser(viewport = { width: 1280, height: 720 }, opts: { touch?: boolean; args?: string[] } = {}): Promise<Session> {
  const dir = mkdtempSync(join(tmpdir(), 'pp-e2e-'));
  const context = await chromium.launchPersistentContext(dir, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport,
    ...(opts.touch ? { hasTouch: true, isMobile: true } : {}),
    acceptDownloads: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync', ...(opts.args ?? [])],
  });
  const page = context.pages()[0] ?? await context.newPage();
  const problems: string[] = [];
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  mkdirSync(ARTIFACTS, { recursive: true });
  return {
    context, page, problems,
    async close() {
      await context.close();
      rmSync(dir, { recursive: true, force: true });
    },
  };
}

/** A browser on `url` with the demo shown (the page's first state), as most tests begin. */
export async function openDemoPage(url: string, viewport = { width: 1280, height: 720 }): Promise<Session> {
  const s = await openBrowser(viewport);
  await s.page.goto(url);
  await waitStatus(s.page, /^walking — .* ready$/, 60_000);
  return s;
}

/** Ends a test file's session: nothing went wrong in the page, the browser is closed, `scratch` removed. */
export async function closeSession(s: Session, scratch?: string): Promise<void> {
  expect(s.problems).toEqual([]);
  await s.close();
  if (scratch) rmSync(scratch, { recursive: true, force: true });
}

export async function shot(page: Page, name: string): Promise<void> {
  await page.screenshot({ path: join(ARTIFACTS, `${name}.png`) });
}

/** Waits until the status line matches. */
export async function waitStatus(page: Page, re: RegExp, timeout = 30_000): Promise<string> {
  const handle = await page.waitForFunction(
    ([src, flags]) => {
      const t = document.querySelector('[data-testid="status"]')?.textContent ?? '';
      return new RegExp(src, flags).test(t) ? t : null;
    },
    [re.source, re.flags] as const,
    { timeout, polling: 50 },
  );
  return (await handle.jsonValue()) as string;
}

/** Waits until the plot has computed everything it wants for the current view. */
export async function waitPlotComplete(page: Page, timeout = 30_000): Promise<void> {
  await page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="triangle"]')?.dataset.complete === 'true', undefined, { timeout, polling: 50 });
  // and painted
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

export interface PlotPixels { width: number; height: number; data: Uint8Array }

/** The plot canvas's pixels (RGBA), downsampled by `every` on both axes (sent as base64). */
export async function plotPixels(page: Page, every = 1): Promise<PlotPixels> {
  const r = await page.evaluate((k) => {
    const c = document.querySelector<HTMLCanvasElement>('[data-testid="triangle-canvas"]')!;
    const g = c.getContext('2d')!;
    const img = g.getImageData(0, 0, c.width, c.height);
    const w = Math.floor(c.width / k);
    const h = Math.floor(c.height / k);
    const out = new Uint8Array(w * h * 4);
    for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) {
      const src = ((y * k) * c.width + x * k) * 4;
      out.set(img.data.subarray(src, src + 4), (y * w + x) * 4);
    }
    let bin = '';
    for (let i = 0; i < out.length; i += 0x8000) bin += String.fromCharCode(...out.subarray(i, i + 0x8000));
    return { width: w, height: h, b64: btoa(bin) };
  }, every);
  return { width: r.width, height: r.height, data: new Uint8Array(Buffer.from(r.b64, 'base64')) };
}

export async function attr(page: Page, testid: string, name: string): Promise<string | null> {
  return page.getAttribute(`[data-testid="${testid}"]`, name);
}

/** Drops text files on the page as a user drags them from a file manager. */
export async function dropFiles(page: Page, files: { name: string; text: string }[]): Promise<void> {
  await page.evaluate((fs) => {
    const dt = new DataTransfer();
    for (const f of fs) dt.items.add(new File([f.text], f.name, { type: 'text/plain' }));
    const target = document.querySelector('.figure-panel')!;
    target.dispatchEvent(new DragEvent('dragenter', { dataTransfer: dt, bubbles: true }));
    target.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
    target.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, files);
}

/** The plot's frame axis, from its tick labels: x = x0 + pxPerFrame · frame (CSS pixels). */
export async function frameAxis(page: Page): Promise<{ pxPerFrame: number; xOf(f: number): number; frameAt(x: number): number }> {
  const ticks = await page.$$eval('.axis-frames .tick', (ts) => ts.map((t) => {
    const r = t.querySelector('line')!.getBoundingClientRect();
    return { f: Number(t.textContent), x: r.left + r.width / 2 };
  }).filter((t) => Number.isFinite(t.f)));
  if (ticks.length < 2) throw new Error(`the frame axis shows ${ticks.length} ticks`);
  const a = ticks[0]!;
  const z = ticks[ticks.length - 1]!;
  const k = (z.x - a.x) / (z.f - a.f);
  return { pxPerFrame: k, xOf: (f) => a.x + (f - a.f) * k, frameAt: (x) => a.f + (x - a.x) / k };
}
