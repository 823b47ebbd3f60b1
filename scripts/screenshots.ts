/**
 * The README's screenshots, from the built site (`npm run build` first): the page at
 * 1440×900 (plot, figure and motion graph on one screen, a state hovered) and on a phone at
 * 390×844 (touch), both with the built-in demo. Writes docs/screenshot-1440x900.png and
 * docs/screenshot-390x844.png. Run: `npm run screenshots`.
 */
import { existsSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { serveStatic } from '../tests/e2e/server';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const DIST = join(ROOT, 'dist');
if (!existsSync(join(DIST, 'index.html'))) {
  process.stdout.write('no dist/: run `npm run build` first\n');
  process.exit(1);
}
const server = await serveStatic(DIST, { isolation: true });
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--headless', '--no-sandbox', '--disable-gpu'] });
try {
  for (const [width, height, phone] of [[1440, 900, false], [390, 844, true]] as const) {
    const ctx = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: 1, ...(phone ? { isMobile: true, hasTouch: true } : {}) });
    const page = await ctx.newPage();
    await page.goto(server.url);
    await page.waitForFunction("/ready$/.test(document.querySelector('[data-testid=\"status\"]').textContent)", undefined, { timeout: 60_000 });
    await page.waitForFunction("document.querySelector('#graph-panel').dataset.state === 'done'", undefined, { timeout: 60_000 });
    await page.waitForFunction("document.querySelector('[data-testid=\"triangle\"]').dataset.complete === 'true'", undefined, { timeout: 60_000 });
    if (!phone) {
      // A state hovered: its visits lit on the plot; a cell hovered would pose the ghost.
      await page.hover('[data-testid^="graph-node-"]');
    }
    await page.waitForTimeout(800);
    const file = join(ROOT, 'docs', `screenshot-${width}x${height}.png`);
    await page.screenshot({ path: file });
    process.stdout.write(`${file}\n`);
    await ctx.close();
  }
} finally {
  await browser.close();
  await server.close();
}
