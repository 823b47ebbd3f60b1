/**
 * The motion graph in the page: the graph beside the plot and the motifs along its time axis
 * for the demo clips and real trials, linked both ways with the triangle, the band and the
 * figure; thresholds re-run the analysis only; every export downloads; a long trial's graph is
 * read while the page keeps answering.
 */
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { readFileSync } from 'node:fs';
import type { Page } from 'playwright-core';
import { clipFromSynth, synthesize } from '../../src/mocap/synth';
import { bodyState, mirrorState } from '../../src/mocap/state';
import { stateDistance } from '../../src/similarity/reference';
import { angleOfDistance } from '../../src/similarity/sensitivity';
import { OVERLINE } from '../../src/lib/constants';
import { dataPath, describeData } from '../dataDir';
import { frameAxis, openBrowser, shot, waitPlotComplete, waitStatus, type Session } from './browser';

const site = inject('site');

/** Waits until the graph panel shows the analysis of `clip`; returns the status line. */
async function waitGraph(page: Page, clip: string, timeout = 60_000): Promise<string> {
  await page.waitForFunction((name) => {
    const p = document.querySelector<HTMLElement>('#graph-panel')!;
    return p.dataset.state === 'done' && p.dataset.clip === name;
  }, clip, { timeout, polling: 50 });
  return (await page.textContent('[data-testid="graph-status"]')) ?? '';
}

interface DrawnGraph {
  nodes: { id: string; text: string; symmetric: boolean; title: string }[];
  edges: { id: string; text: string; reversible: boolean; title: string }[];
}

async function drawnGraph(page: Page): Promise<DrawnGraph> {
  return page.evaluate(() => ({
    nodes: [...document.querySelectorAll<SVGGElement>('[data-testid^="graph-node-"]')].map((g) => ({
      id: g.dataset.id!, text: g.querySelector('text')!.textContent!, symmetric: g.classList.contains('symmetric'),
      title: g.querySelector('title')!.textContent!,
    })),
    edges: [...document.querySelectorAll<SVGGElement>('[data-testid^="graph-edge-"]')].map((g) => ({
      id: g.dataset.id!, text: g.querySelector('text')!.textContent!, reversible: g.querySelector('path.line')!.hasAttribute('marker-start'),
      title: g.querySelector('title')!.textContent!,
    })),
  }));
}

/** The spans lit on the triangle, page frames [from, to). */
async function litSpans(page: Page): Promise<{ from: number; to: number }[]> {
  const a = (await page.getAttribute('[data-testid="triangle-highlights"]', 'data-spans')) ?? '';
  return a.split(' ').filter(Boolean).map((t) => {
    const [from, to] = t.split('-').map(Number) as [number, number];
    return { from, to };
  });
}

const classification = (page: Page) => page.$eval('#graph-panel', (p) => (p as HTMLElement).dataset.classification ?? '');
const figureFrame = async (page: Page) => Number(await page.getAttribute('[data-testid="figure"]', 'data-frame'));

/** Largest angle (degrees) between a pose of the demo walking and its mirror image. */
function largestAsymmetry(name: string): number {
  const state = bodyState(clipFromSynth(synthesize(name)));
  const mirror = mirrorState(state.psi, state.twin);
  const S = state.weights.length * 4;
  let worst = 0;
  for (let f = 0; f < state.nFrames; f++) {
    const d = stateDistance(state.psi.subarray(f * S, f * S + S), mirror.subarray(f * S, f * S + S), state.weights);
    worst = Math.max(worst, d);
  }
  return angleOfDistance(worst);
}

/** Types a threshold and commits it with Enter, as from the keyboard. */
async function setThreshold(page: Page, name: string, value: number): Promise<void> {
  const input = page.locator(`[data-testid="graph-thresholds"] input[name="${name}"]`);
  await input.fill(String(value));
  await input.press('Enter');
}

/** Screen point halfway along a path of the graph (its bounding box's centre may miss a curve). */
async function edgePoint(page: Page, id: string): Promise<{ x: number; y: number }> {
  await page.locator(`[data-testid="graph-edge-${id}"]`).scrollIntoViewIfNeeded();
  return page.$eval(`[data-testid="graph-edge-${id}"] path.hit`, (el) => {
    const p = el as SVGPathElement;
    const q = p.getPointAtLength(p.getTotalLength() / 2);
    const m = p.getScreenCTM()!;
    return { x: q.x * m.a + q.y * m.c + m.e, y: q.x * m.b + q.y * m.d + m.f };
  });
}

describe('the motion graph of the demo clips', () => {
  let s: Session;

  beforeAll(async () => {
    s = await openBrowser({ width: 1280, height: 720 });
    await s.page.goto(site.isolated);
    await waitStatus(s.page, /^walking — \d+ frames at 120 fps — Z\/Z\* ready$/);
  });
  afterAll(async () => {
    expect(s.problems).toEqual([]);
    await s.close();
  });

  it('draws walking as A and A* joined by aa* and (aa*)*, an anti-phase cycle with its period', async () => {
    const status = await waitGraph(s.page, 'walking');
    const truth = synthesize('walking').meta;
    expect((await classification(s.page)).split(' ')[0]).toBe('anti-phase-cycle');
    const period = Number(/period (\d+\.\d+) s/.exec(status)![1]);
    expect(Math.abs(period - truth.period_s) / truth.period_s).toBeLessThan(0.05);
    expect(status).toMatch(/^Anti-phase cycle, period \d\.\d\d s · 2 states, 2 paths/);
    const g = await drawnGraph(s.page);
    expect(g.nodes.map((n) => n.text).sort()).toEqual(['A', 'A*']);
    expect(g.nodes.every((n) => !n.symmetric)).toBe(true);
    expect(g.edges.map((e) => e.text).sort()).toEqual(['(aa*)*', 'aa*']);
    expect(g.edges.every((e) => !e.reversible)).toBe(true);
    // The motifs lie along the plot's time axis: the anti-phase cycle covers most of the clip.
    const band = await s.page.locator('[data-testid="motif-band"]').boundingBox();
    const plot = await s.page.locator('[data-testid="triangle-canvas"]').boundingBox();
    const cycle = s.page.locator('[data-testid="motif-band"] rect[data-label="anti-phase-cycle"]');
    expect(await cycle.count()).toBeGreaterThan(0);
    const cb = (await cycle.first().boundingBox())!;
    expect(band!.y).toBeGreaterThan(plot!.y + plot!.height);
    expect(cb.x).toBeGreaterThanOrEqual(plot!.x - 1);
    expect(cb.x + cb.width).toBeLessThanOrEqual(plot!.x + plot!.width + 1);
    expect(cb.width).toBeGreaterThan(0.7 * plot!.width);
    await shot(s.page, '39-graph-page-top');
    await s.page.locator('#graph-panel').scrollIntoViewIfNeeded();
    await shot(s.page, '40-graph-walking');
    const measured = await s.page.evaluate(() => ({ ...document.body.dataset }));
    console.log(`[measure] demo walking: plot ready → graph shown ${measured.plotToGraphMs} ms (reading D/D* ${measured.graphReadMs} ms, analysis ${measured.graphAnalyseMs} ms in the worker)`);
  });

  it('lights a hovered state\'s visits on the triangle and the band, half a cycle from its mirror', async () => {
    const g = await drawnGraph(s.page);
    const A = g.nodes.find((n) => n.text === 'A')!;
    const B = g.nodes.find((n) => n.text === 'A*')!;
    const visits = (t: string) => t.replace(/^.*frames /, '').split(', ').map(Number);
    await s.page.hover(`[data-testid="graph-node-${A.id}"]`);
    await s.page.waitForFunction(() => document.querySelector('[data-testid="triangle-highlights"]')!.getAttribute('data-spans') !== '');
    const spans = await litSpans(s.page);
    const aFrames = visits(A.title);
    expect(spans).toHaveLength(aFrames.length);
    // Every visit (1-based file frame) lies in its lit span of page frames.
    aFrames.forEach((f, k) => {
      expect(f - 1).toBeGreaterThanOrEqual(spans[k]!.from);
      expect(f - 1).toBeLessThan(spans[k]!.to);
    });
    // A state recurs once a period; its mirror state half a period later.
    const P = synthesize('walking').meta.period_s * 120;
    for (let k = 1; k < aFrames.length; k++) expect(Math.abs(aFrames[k]! - aFrames[k - 1]! - P)).toBeLessThan(0.1 * P);
    for (const f of visits(B.title)) {
      const nearest = Math.min(...aFrames.map((a) => Math.abs(f - a)));
      expect(Math.abs(nearest - P / 2)).toBeLessThan(0.1 * P);
    }
    // The band lights the same spans; the triangle marks where the visits meet (A = A: red spots).
    expect(await s.page.locator('[data-testid="motif-band"] .mg-band-hl').count()).toBe(spans.length);
    expect(await s.page.locator('[data-testid="triangle-highlights"] .mg-span-pair').count()).toBe((spans.length * (spans.length - 1)) / 2);
    await shot(s.page, '41-graph-hover-state');
    await s.page.mouse.move(5, 5);
    await s.page.waitForFunction(() => document.querySelector('[data-testid="triangle-highlights"]')!.getAttribute('data-spans') === '');
  });

  it('poses a clicked state on the figure, and marks the state the cursor is in', async () => {
    const g = await drawnGraph(s.page);
    const B = g.nodes.find((n) => n.text === 'A*')!;
    const first = Number(B.title.replace(/^.*frames /, '').split(', ')[0]);
    await s.page.click(`[data-testid="graph-node-${B.id}"]`);
    await s.page.waitForFunction((f) => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.frame === String(f), first - 1);
    expect(await s.page.inputValue('[data-testid="scrubber"]')).toBe(String(first - 1));
    expect(await s.page.getAttribute(`[data-testid="graph-node-${B.id}"]`, 'class')).toContain('mg-cursor');
    // The cursor moved off the state, onto a path: the graph follows.
    await s.page.click('header .brand');
    for (let k = 0; k < 12; k++) await s.page.keyboard.press('ArrowRight');
    await s.page.waitForFunction(() => document.querySelectorAll('.mg-edge.mg-cursor').length === 1);
    expect(await s.page.getAttribute(`[data-testid="graph-node-${B.id}"]`, 'class')).not.toContain('mg-cursor');
  });

  it('plays a clicked path on the figure and stops at its end', async () => {
    const g = await drawnGraph(s.page);
    const e = g.edges.find((x) => x.text === 'aa*')!;
    const [from, to] = /(\d+)–(\d+)/.exec(e.title)!.slice(1).map(Number) as [number, number];
    const at = await edgePoint(s.page, e.id);
    await s.page.mouse.move(at.x, at.y);
    // A path's traversals meet along ridges parallel to the identity axis (path repetition).
    await s.page.waitForFunction(() => document.querySelectorAll('[data-testid="triangle-highlights"] .mg-span-ridge').length > 0);
    await shot(s.page, '42-graph-hover-path');
    // Every frame the figure draws, recorded in the page (however few a loaded machine paints).
    await s.page.evaluate(() => {
      const fig = document.querySelector<HTMLElement>('[data-testid="figure"]')!;
      const w = window as unknown as { ppFrames: number[] };
      w.ppFrames = [];
      new MutationObserver(() => w.ppFrames.push(Number(fig.dataset.frame))).observe(fig, { attributes: true, attributeFilter: ['data-frame'] });
    });
    await s.page.mouse.click(at.x, at.y);
    await s.page.waitForFunction(() => document.querySelector('[data-testid="play"]')!.getAttribute('aria-pressed') === 'true');
    await s.page.waitForFunction(() => document.querySelector('[data-testid="play"]')!.getAttribute('aria-pressed') === 'false', undefined, { timeout: 30_000 });
    await expect.poll(() => figureFrame(s.page), { timeout: 30_000 }).toBe(to - 1);
    const seen = await s.page.evaluate(() => (window as unknown as { ppFrames: number[] }).ppFrames);
    // From the path's first frame forward to its last, and through it: a playback step is at
    // most a quarter second (30 frames at 120 fps), so a longer path shows frames in between.
    // (the click puts the cursor on the first frame; had it been there already, no redraw)
    expect(seen[0]).toBeGreaterThanOrEqual(from - 1);
    expect(seen[0]).toBeLessThanOrEqual(from - 1 + 30);
    expect(seen[seen.length - 1]).toBe(to - 1);
    for (let k = 1; k < seen.length; k++) expect(seen[k]).toBeGreaterThanOrEqual(seen[k - 1]!);
    expect(to - from).toBeGreaterThan(30);
    expect(seen.some((f) => f > from - 1 && f < to - 1)).toBe(true);
  });

  it('moves the cursor to a motif clicked in the band', async () => {
    const rect = s.page.locator('[data-testid="motif-band"] rect.span').last();
    const title = (await rect.locator('title').textContent())!;
    const from = Number(/frames (\d+)–/.exec(title)![1]);
    await rect.click();
    await s.page.waitForFunction((f) => (document.querySelector('[data-testid="scrubber"]') as HTMLInputElement).value === String(f), from - 1);
    // the figure redraws on its next animation frame
    await expect.poll(() => figureFrame(s.page), { timeout: 30_000 }).toBe(from - 1);
  });

  it('keeps the motifs on the plot\'s time axis when it is zoomed and panned', async () => {
    // Zoom about the start of the latest-starting motif (the cursor goes there), then pan.
    const starts = await s.page.$$eval('[data-testid="motif-band"] rect.span title', (ts) => ts.map((t) => Number(/frames (\d+)–/.exec(t.textContent!)![1])));
    const latest = Math.max(...starts);
    expect(latest).toBeGreaterThan(1);
    await s.page.locator('[data-testid="motif-band"] rect.span').nth(starts.indexOf(latest)).click();
    await s.page.focus('[data-testid="triangle"]');
    for (let k = 0; k < 3; k++) await s.page.keyboard.press('+');
    await s.page.keyboard.press('Shift+ArrowLeft');
    await waitPlotComplete(s.page);
    // The frame axis of the plot, from its ticks.
    const { xOf } = await frameAxis(s.page);
    const plot = (await s.page.locator('[data-testid="triangle-canvas"]').boundingBox())!;
    const spans = await s.page.$$eval('[data-testid="motif-band"] rect.span', (rs) => rs.map((r) => {
      const bb = r.getBoundingClientRect();
      return { title: r.querySelector('title')!.textContent!, left: bb.left, right: bb.right };
    }));
    expect(spans.length).toBeGreaterThan(0);
    let inside = 0;
    for (const sp of spans) {
      const [from, to] = /frames (\d+)–(\d+)/.exec(sp.title)!.slice(1).map(Number) as [number, number];
      // Page frame = file frame − 1; a frame's cell spans ±½ frame about its centre.
      const left = Math.max(plot.x, xOf(from - 1 - 0.5));
      const right = Math.min(plot.x + plot.width, xOf(to - 1 + 0.5));
      expect(Math.abs(sp.left - left), sp.title).toBeLessThan(1.5);
      expect(Math.abs(sp.right - right), sp.title).toBeLessThan(1.5);
      if (left > plot.x + 2) inside++;
    }
    // At least one motif starts on screen, not just clipped by the plot's edges.
    expect(inside).toBeGreaterThan(0);
    await shot(s.page, '47-graph-band-zoomed');
    await s.page.focus('[data-testid="triangle"]');
    await s.page.keyboard.press('0');
    await waitPlotComplete(s.page);
  });

  it('re-runs only the analysis when a threshold changes, and the graph follows', async () => {
    const statuses: string[] = [];
    await s.page.exposeFunction('ppStatus', (t: string) => statuses.push(t));
    await s.page.evaluate(() => {
      const el = document.querySelector('[data-testid="graph-status"]')!;
      new MutationObserver(() => (window as unknown as { ppStatus(t: string): void }).ppStatus(el.textContent ?? '')).observe(el, { childList: true, characterData: true, subtree: true });
    });
    // θs above the largest asymmetry of any walking pose: every pose counts as symmetric.
    const thetaS = Math.ceil(largestAsymmetry('walking')) + 2;
    expect(thetaS).toBeLessThan(60);
    await setThreshold(s.page, 'thetaS', thetaS);
    await s.page.waitForFunction(() => /symmetric 100 %/.test(document.querySelector('[data-testid="graph-status"]')!.textContent ?? ''));
    let g = await drawnGraph(s.page);
    expect(g.nodes.length).toBeGreaterThan(0);
    expect(g.nodes.every((n) => n.symmetric)).toBe(true);
    // A cluster tolerance wider than A is from A*: one state.
    await setThreshold(s.page, 'thetaS', 12);
    await s.page.waitForFunction(() => /symmetric 0 %/.test(document.querySelector('[data-testid="graph-status"]')!.textContent ?? ''));
    await setThreshold(s.page, 'clusterTolerance', 40);
    await s.page.waitForFunction(() => document.querySelectorAll('[data-testid^="graph-node-"]').length === 1);
    await shot(s.page, '43-graph-threshold');
    await setThreshold(s.page, 'clusterTolerance', 8);
    await s.page.waitForFunction(() => document.querySelectorAll('[data-testid^="graph-node-"]').length === 2);
    g = await drawnGraph(s.page);
    expect(g.nodes.map((n) => n.text).sort()).toEqual(['A', 'A*']);
    await s.page.evaluate(() => new Promise((r) => setTimeout(r, 100)));
    expect(statuses.some((t) => /Analysing again/.test(t))).toBe(true);
    expect(statuses.filter((t) => /Reading motion graph/.test(t))).toEqual([]);
  });

  it('labels the threshold controls and reaches them from the keyboard', async () => {
    const names = await s.page.$$eval('[data-testid="graph-thresholds"] input', (els) => els.map((e) => ((e as HTMLInputElement).labels?.[0]?.textContent ?? '').trim()));
    expect(names).toHaveLength(4);
    for (const n of names) expect(n.length).toBeGreaterThan(1);
    await s.page.focus('[data-testid="graph-racemic"]');
    const reached: string[] = [];
    for (let k = 0; k < 4; k++) {
      await s.page.keyboard.press('Tab');
      reached.push(await s.page.evaluate(() => (document.activeElement as HTMLInputElement).name ?? ''));
    }
    expect(reached).toEqual(['thetaHalf', 'thetaS', 'minStillness', 'clusterTolerance']);
  });

  it('draws jumping jacks from the gallery as two symmetric states joined by one reversible path', async () => {
    await s.page.click('[data-testid="demo-jumping-jacks"]');
    await waitStatus(s.page, /^jumping-jacks — .* ready$/);
    const status = await waitGraph(s.page, 'jumping-jacks');
    expect((await classification(s.page)).split(' ')[0]).toBe('symmetric-palindrome');
    expect(status).toMatch(/2 states, 1 path/);
    const g = await drawnGraph(s.page);
    expect(g.nodes).toHaveLength(2);
    expect(g.nodes.every((n) => n.symmetric)).toBe(true);
    expect(g.edges).toHaveLength(1);
    expect(g.edges[0]!.reversible).toBe(true);
    // Its traversals run both ways: the ridges between them cross the identity axis.
    const at = await edgePoint(s.page, g.edges[0]!.id);
    await s.page.mouse.move(at.x, at.y);
    await s.page.waitForFunction(() => document.querySelectorAll('[data-testid="triangle-highlights"] .mg-span-ridge').length > 0);
    const spans = await litSpans(s.page);
    expect(spans.length).toBeGreaterThanOrEqual(4);
    await s.page.locator('#graph-panel').scrollIntoViewIfNeeded();
    await shot(s.page, '44-graph-jumping-jacks');
    await s.page.mouse.move(5, 5);
  });

  it('exports the graph as node-link JSON, DOT, GraphML and SVG, and the motifs as CSV and JSON', async () => {
    const download = async (testid: string) => {
      const [d] = await Promise.all([s.page.waitForEvent('download'), s.page.click(`[data-testid="${testid}"]`)]);
      return { name: d.suggestedFilename(), text: readFileSync(await d.path(), 'utf8') };
    };
    const drawn = await drawnGraph(s.page);
    const json = await download('export-graph-json');
    expect(json.name).toBe('jumping-jacks_motion-graph.json');
    const nl = JSON.parse(json.text) as { directed: boolean; nodes: { id: string; name: string; symmetric: boolean }[]; links: { source: string; target: string; reversible: boolean }[] };
    expect(nl.directed).toBe(true);
    expect(nl.nodes.map((n) => n.id).sort()).toEqual(drawn.nodes.map((n) => n.id).sort());
    expect(nl.nodes.every((n) => n.symmetric && n.name.includes(OVERLINE))).toBe(true);
    expect(nl.links).toHaveLength(1);
    expect(nl.links[0]!.reversible).toBe(true);
    expect(new Set([nl.links[0]!.source, nl.links[0]!.target])).toEqual(new Set(nl.nodes.map((n) => n.id)));
    const dot = await download('export-graph-dot');
    expect(dot.name).toBe('jumping-jacks_motion-graph.dot');
    expect(dot.text).toMatch(/^digraph "jumping-jacks" \{/);
    expect(dot.text).toContain('dir=both');
    expect((dot.text.match(/->/g) ?? []).length).toBe(1);
    const gml = await download('export-graph-graphml');
    expect(gml.text).toContain('<graphml');
    expect((gml.text.match(/<node /g) ?? []).length).toBe(2);
    expect((gml.text.match(/<edge /g) ?? []).length).toBe(1);
    const svg = await download('export-graph-svg');
    expect(svg.name).toBe('jumping-jacks_motion-graph.svg');
    expect(svg.text).toMatch(/^<\?xml[^>]*>\s*<svg[^>]*xmlns="http:\/\/www.w3.org\/2000\/svg"/);
    expect((svg.text.match(/class="mg-node[ "]/g) ?? []).length).toBe(2);
    const bandSpans = await s.page.$$eval('[data-testid="motif-band"] rect.span', (rs) => rs.map((r) => r.getAttribute('data-label')));
    const csv = await download('export-motifs-csv');
    expect(csv.name).toBe('jumping-jacks_motifs.csv');
    const rows = csv.text.trim().split('\n');
    expect(rows[0]).toBe('label,from,to,period_s,score');
    expect(rows.slice(1).map((r) => r.split(',')[0]).sort()).toEqual([...bandSpans].sort());
    const mj = JSON.parse((await download('export-motifs-json')).text) as { motifs: { label: string; from: number; to: number }[]; classification: { labels: string[] } };
    expect(mj.classification.labels[0]).toBe('symmetric-palindrome');
    expect(mj.motifs.map((m) => `${m.label},${m.from},${m.to}`)).toEqual(rows.slice(1).map((r) => r.split(',').slice(0, 3).join(',')));
  });
});

describeData('the motion graph of real CMU trials', () => {
  let s: Session;

  beforeAll(async () => {
    s = await openBrowser({ width: 1280, height: 720 });
    await s.page.goto(site.isolated);
    await waitStatus(s.page, /^walking — .* ready$/);
    await waitGraph(s.page, 'walking');
  });
  afterAll(async () => {
    expect(s.problems).toEqual([]);
    await s.close();
  });

  it('reads the walking trial 07_03 as an anti-phase cycle with a gait period of 0.9–1.3 s', async () => {
    await s.page.setInputFiles('[data-testid="open-files"]', [dataPath('cmu', 'asf', '07.asf'), dataPath('cmu', 'amc', '07_03.amc')]);
    await waitStatus(s.page, /^07_03\.amc — \d+ frames at 120 fps — Z\/Z\* ready$/);
    const status = await waitGraph(s.page, '07_03.amc');
    expect((await classification(s.page)).split(' ')).toContain('anti-phase-cycle');
    const period = Number(/period (\d+\.\d+) s/.exec(status)![1]);
    expect(period).toBeGreaterThanOrEqual(0.9);
    expect(period).toBeLessThanOrEqual(1.3);
    const g = await drawnGraph(s.page);
    expect(g.nodes.some((n) => n.text.endsWith('*'))).toBe(true);
    await waitPlotComplete(s.page);
    await s.page.locator('#graph-panel').scrollIntoViewIfNeeded();
    await shot(s.page, '45-graph-cmu-07_03');
  });

  it('shows the graph of the 5202-frame kata 135_02 without blocking the page', async () => {
    // A heartbeat on the page's thread: a message to itself, answered as soon as the thread is
    // free. It counts its beats in each phase the graph panel shows; a phase run on the page's
    // thread would get none, however fast or slow the machine (counted, not timed). The longest
    // gap between beats is only printed.
    const startHeartbeat = () => s.page.evaluate(() => {
      const w = window as unknown as { ppBeats: Record<string, number>; ppBeat: boolean; ppGap: number };
      w.ppBeats = {};
      w.ppBeat = true;
      w.ppGap = 0;
      const status = document.querySelector('[data-testid="graph-status"]')!;
      const ch = new MessageChannel();
      let last = performance.now();
      ch.port1.onmessage = () => {
        const now = performance.now();
        w.ppGap = Math.max(w.ppGap, now - last);
        last = now;
        const t = status.textContent ?? '';
        const phase = /analysing|Analysing/.test(t) ? 'analysing' : /^Reading motion graph… \d+ %/.test(t) ? 'reading' : /^Probe: blocked/.test(t) ? 'blocked' : 'other';
        w.ppBeats[phase] = (w.ppBeats[phase] ?? 0) + 1;
        if (w.ppBeat) ch.port2.postMessage(0);
      };
      ch.port2.postMessage(0);
    });
    const stopHeartbeat = () => s.page.evaluate(() => {
      const w = window as unknown as { ppBeats: Record<string, number>; ppBeat: boolean; ppGap: number };
      w.ppBeat = false;
      return { beats: w.ppBeats, gap: w.ppGap };
    });

    // The heartbeat tells: a phase that holds the thread (the status shows it, then 120 ms of
    // work on the page's thread) gets no beat at all.
    await startHeartbeat();
    await s.page.evaluate(async () => {
      const status = document.querySelector('[data-testid="graph-status"]')!;
      const before = status.textContent;
      await new Promise((r) => setTimeout(r, 20));
      status.textContent = 'Probe: blocked';
      const t0 = performance.now();
      while (performance.now() - t0 < 120) { /* a deliberate long task */ }
      status.textContent = before;
      await new Promise((r) => setTimeout(r, 20));
    });
    const control = await stopHeartbeat();
    expect(control.beats.blocked ?? 0).toBe(0);
    expect(control.beats.other).toBeGreaterThan(10);

    await s.page.evaluate(() => {
      for (const k of ['plotToGraphMs', 'graphReadMs', 'graphAnalyseMs']) delete document.body.dataset[k];
    });
    // Beating from before the file is chosen, so no phase of the job can slip by unseen.
    await startHeartbeat();
    await s.page.setInputFiles('[data-testid="open-files"]', [dataPath('cmu', 'asf', '135.asf'), dataPath('cmu', 'amc', '135_02.amc')]);
    await waitStatus(s.page, /^135_02\.amc — 5202 frames at 120 fps — Z\/Z\* ready$/, 120_000);
    await waitGraph(s.page, '135_02.amc', 120_000);
    const { beats, gap } = await stopHeartbeat();
    await s.page.waitForFunction(() => document.body.dataset.plotToGraphMs !== undefined && document.body.dataset.graphReadMs !== undefined);
    const m = await s.page.evaluate(() => {
      const d = document.body.dataset;
      return { plotToGraphMs: d.plotToGraphMs, graphReadMs: d.graphReadMs, graphAnalyseMs: d.graphAnalyseMs };
    });
    // The page answered all along: while D and D* were read, and while the worker analysed.
    expect(beats.reading ?? 0, JSON.stringify(beats)).toBeGreaterThan(3);
    expect(beats.analysing ?? 0, JSON.stringify(beats)).toBeGreaterThan(3);
    const g = await drawnGraph(s.page);
    expect(g.nodes.length).toBeGreaterThan(0);
    console.log(`[measure] 135_02 (5202 frames, 2601 rows): plot ready → graph shown ${m.plotToGraphMs} ms (reading D/D* ${m.graphReadMs} ms, analysis ${m.graphAnalyseMs} ms in the worker); longest main-thread block meanwhile ${gap.toFixed(0)} ms; heartbeats ${JSON.stringify(beats)}`);
    await s.page.locator('#graph-panel').scrollIntoViewIfNeeded();
    await shot(s.page, '46-graph-cmu-135_02');
  });
});
