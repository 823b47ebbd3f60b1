/**
 * The plot and the motion graph on one screen at 1440×900: both in view without scrolling, so
 * hovering a state lights its frames on a plot that is visible; and the graph of a real trial
 * with many states drawn with no two states or labels meeting (measured on the page's own
 * rendering, not on the layout's estimates).
 */
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Page } from 'playwright-core';
import { dataPath, describeData } from '../dataDir';
import { openBrowser, shot, waitPlotComplete, waitStatus, type Session } from './browser';

const site = inject('site');
let s: Session;

async function waitGraph(page: Page, clip: string): Promise<void> {
  await page.waitForFunction((name) => {
    const p = document.querySelector<HTMLElement>('#graph-panel')!;
    return p.dataset.state === 'done' && p.dataset.clip === name;
  }, clip, { timeout: 150_000, polling: 100 });
}

/** Screen boxes of the drawn states (circles) and every text of the graph drawing. */
async function drawnShapes(page: Page) {
  return page.evaluate(() => {
    const svg = document.querySelector('[data-testid="graph-svg-drawing"]')!;
    const circles = [...svg.querySelectorAll<SVGCircleElement>('.mg-node circle')].map((c) => {
      const r = c.getBoundingClientRect();
      return { id: (c.parentNode as SVGGElement).dataset.id!, cx: r.x + r.width / 2, cy: r.y + r.height / 2, r: r.width / 2 };
    });
    const texts = [...svg.querySelectorAll<SVGTextElement>('text')].filter((t) => t.textContent && getComputedStyle(t).display !== 'none' && t.getAttribute('display') !== 'none').map((t) => {
      const r = t.getBoundingClientRect();
      const owner = t.closest<SVGGElement>('.mg-node')?.dataset.id ?? null;
      return { text: t.textContent!, owner, x: r.x, y: r.y, w: r.width, h: r.height };
    });
    return { circles, texts };
  });
}

function overlaps(shapes: Awaited<ReturnType<typeof drawnShapes>>): string[] {
  const out: string[] = [];
  const { circles, texts } = shapes;
  for (let i = 0; i < circles.length; i++) for (let j = i + 1; j < circles.length; j++) {
    const a = circles[i]!, b = circles[j]!;
    if (Math.hypot(a.cx - b.cx, a.cy - b.cy) < a.r + b.r) out.push(`states ${a.id} / ${b.id}`);
  }
  // Glyph boxes include the font's ascent and descent: shrink them a little, as ink is smaller.
  const ink = (t: (typeof texts)[number]) => ({ ...t, x: t.x + 1, y: t.y + t.h * 0.18, w: t.w - 2, h: t.h * 0.64 });
  const T = texts.map(ink);
  for (let i = 0; i < T.length; i++) {
    const a = T[i]!;
    for (let j = i + 1; j < T.length; j++) {
      const b = T[j]!;
      if (a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h) out.push(`labels '${a.text}' / '${b.text}'`);
    }
    for (const c of circles) {
      if (c.id === a.owner) continue;
      const nx = Math.max(a.x, Math.min(c.cx, a.x + a.w));
      const ny = Math.max(a.y, Math.min(c.cy, a.y + a.h));
      if (Math.hypot(c.cx - nx, c.cy - ny) < c.r) out.push(`label '${a.text}' / state ${c.id}`);
    }
  }
  return out;
}

const inView = (b: { x: number; y: number; width: number; height: number }) => b.y >= 0 && b.y + b.height <= 900 && b.x >= 0 && b.x + b.width <= 1440;

describe('plot and motion graph on one screen (1440×900)', () => {
  beforeAll(async () => {
    s = await openBrowser({ width: 1440, height: 900 });
    await s.page.goto(site.isolated);
    await waitStatus(s.page, /^walking — \d+ frames at 120 fps — Z\/Z\* ready$/);
    await waitPlotComplete(s.page);
    await waitGraph(s.page, 'walking');
  });
  afterAll(async () => { await s?.close(); });

  it('shows the plot, the figure and the graph without scrolling; a hovered state lights the visible plot', async () => {
    expect(await s.page.evaluate(() => window.scrollY)).toBe(0);
    const plot = (await s.page.locator('[data-testid="triangle-canvas"]').boundingBox())!;
    const graph = (await s.page.locator('[data-testid="graph-svg-drawing"]').boundingBox())!;
    const figure = (await s.page.locator('[data-testid="figure"]').boundingBox())!;
    expect(inView(plot), 'plot in view').toBe(true);
    expect(inView(graph), 'graph in view').toBe(true);
    expect(inView(figure), 'figure in view').toBe(true);
    expect(graph.x, 'graph beside the plot').toBeGreaterThan(plot.x + plot.width);
    expect(graph.width).toBeGreaterThan(300);
    const node = s.page.locator('[data-testid^="graph-node-"]').first();
    await node.hover();
    await s.page.waitForFunction(() => document.querySelector('[data-testid="triangle-highlights"]')!.getAttribute('data-spans') !== '');
    // The lit sub-triangles lie on the plot, which is still in view.
    const lit = await s.page.$$eval('[data-testid="triangle-highlights"] path, [data-testid="triangle-highlights"] rect', (els) =>
      els.map((e) => e.getBoundingClientRect()).filter((r) => r.width > 0).map((r) => ({ x: r.x, y: r.y, width: r.width, height: r.height })));
    expect(lit.length).toBeGreaterThan(0);
    expect(await s.page.evaluate(() => window.scrollY)).toBe(0);
    expect(inView((await s.page.locator('[data-testid="triangle-canvas"]').boundingBox())!)).toBe(true);
    expect(lit.some((r) => r.x >= plot.x - 2 && r.x + r.width <= plot.x + plot.width + 2 && r.y >= plot.y - 30 && r.y + r.height <= 900)).toBe(true);
    await shot(s.page, '70-wide-graph-hover');
    expect(overlaps(await drawnShapes(s.page))).toEqual([]);
  });
});

describeData('a real trial with many states', () => {
  beforeAll(async () => {
    s = await openBrowser({ width: 1440, height: 900 });
    await s.page.goto(site.isolated);
    await waitStatus(s.page, /Z\/Z\* ready$/);
  });
  afterAll(async () => { await s?.close(); });

  it.each([['14', '14_20'], ['13', '13_30']])('%s/%s: no two states or labels meet in the drawing', { timeout: 300_000 }, async (subject, trial) => {
    await s.page.setInputFiles('[data-testid="open-files"]', [dataPath('cmu', 'asf', `${subject}.asf`), dataPath('cmu', 'amc', `${trial}.amc`)]);
    await waitStatus(s.page, new RegExp(`^${trial}\\.amc — .*Z/Z\\* ready$`), 90_000);
    await waitGraph(s.page, `${trial}.amc`);
    const shapes = await drawnShapes(s.page);
    expect(shapes.circles.length, 'states drawn').toBeGreaterThanOrEqual(8);
    await shot(s.page, `71-wide-graph-${trial}`);
    expect(overlaps(shapes)).toEqual([]);
    // Racemised (mirrors added): still clean.
    await s.page.check('[data-testid="graph-racemic"]');
    expect(overlaps(await drawnShapes(s.page))).toEqual([]);
    await s.page.uncheck('[data-testid="graph-racemic"]');
  });
});
