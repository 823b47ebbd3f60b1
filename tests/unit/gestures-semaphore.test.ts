/**
 * Flag semaphore (docs/gestures.md §7–§9): the alphabet's table, the templates rendered from
 * the Vitruvian model, the recogniser's hold time and hysteresis, a mirrored sign flagged, and
 * a reduced set of the benchmark's renders (a second body model on clutter) read correctly.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { renderScene, sceneGrid } from '../../bench/gestureScenes';
import type { GesturesCv as Cv } from '../../src/gestures/opencvGestures';
import { loadFaceCascade } from '../../src/gestures/faces';
import { Raster } from '../../src/gestures/paint';
import { gestureAntiSimilarity, gestureSimilarity } from '../../src/gestures/particles';
import { GesturePipeline } from '../../src/gestures/pipeline';
import { readSemaphore, SemaphoreRecogniser } from '../../src/gestures/recogniser';
import { SEMAPHORE, SEMAPHORE_SIGNS, semaphorePose, spellSemaphore, type SemaphoreSymbol } from '../../src/gestures/semaphore';
import { buildSemaphoreTemplates, SHIPPED_TEMPLATE_SIZE, shippedSemaphoreTemplates, templatesFromJson, templatesToJson, type SemaphoreTemplate } from '../../src/gestures/templates';
import { renderBody, VITRUVIAN } from '../../src/gestures/vitruvian';
import { loadOpencvNode, readFaceCascade } from '../../src/node/gesturesNode';

const W = 640;
const H = 480;

describe('the flag-semaphore alphabet', () => {
  it('has A–Z, numerals and cancel, each a distinct pair of directions 45° apart', () => {
    const letters = 'ABCDEFGHIJKLMNOPQRSTUVWXYZ'.split('');
    expect([...SEMAPHORE_SIGNS].sort()).toEqual([...letters, 'cancel', 'numerals'].sort());
    const pairs = new Set(SEMAPHORE.map((p) => `${p.right},${p.left}`));
    expect(pairs.size).toBe(SEMAPHORE.length);
    for (const p of SEMAPHORE) {
      expect(p.right % 45).toBe(0);
      expect(p.left % 45).toBe(0);
    }
  });

  it('holds the standard signs (as the observer sees them)', () => {
    // Rest: both flags down; R: both arms straight out; U: both raised diagonally; D: one
    // arm straight up, the other down; A: the right arm low out, the left down.
    expect(semaphorePose('rest')).toMatchObject({ right: 270, left: 270 });
    expect(semaphorePose('R')).toMatchObject({ right: 180, left: 0 });
    expect(semaphorePose('U')).toMatchObject({ right: 135, left: 45 });
    expect(semaphorePose('D')).toMatchObject({ right: 90, left: 270 });
    expect(semaphorePose('A')).toMatchObject({ right: 225, left: 270 });
    // The letters A–G are made with one arm, the other held down.
    for (const s of ['A', 'B', 'C', 'D', 'E', 'F', 'G'] as const) {
      const p = semaphorePose(s);
      expect(p.right === 270 || p.left === 270).toBe(true);
    }
  });

  it('spells text: letters, numerals until J, cancel deletes', () => {
    expect(spellSemaphore(['H', 'rest', 'E', 'L', 'rest', 'L', 'O'])).toBe('HELLO');
    expect(spellSemaphore(['numerals', 'A', 'B', 'K', 'J', 'C'])).toBe('120C');
    expect(spellSemaphore(['A', 'B', 'cancel', 'C'])).toBe('AC');
  });
});

describe('templates and reading', () => {
  let cv: Cv;
  let pipeline: GesturePipeline;
  let templates: SemaphoreTemplate[];
  beforeAll(async () => {
    ({ cv } = await loadOpencvNode());
    pipeline = new GesturePipeline(cv, loadFaceCascade(cv, readFaceCascade()), W, H, { detectEveryFrame: true });
    templates = buildSemaphoreTemplates(pipeline);
  }, 300_000);
  afterAll(() => pipeline.delete());

  const template = (s: SemaphoreSymbol) => templates.find((t) => t.symbol === s)!;

  it('renders one template per symbol, all told apart', () => {
    expect(templates.map((t) => t.symbol)).toEqual(SEMAPHORE.map((p) => p.symbol));
    let closest = { z: -1, pair: '' };
    for (let i = 0; i < templates.length; i++) {
      for (let j = i + 1; j < templates.length; j++) {
        const z = gestureSimilarity(templates[i]!.psi, templates[j]!.psi);
        if (z > closest.z) closest = { z, pair: `${templates[i]!.symbol}/${templates[j]!.symbol}` };
      }
    }
    console.log(`closest templates: ${closest.pair}, Z = ${closest.z.toFixed(3)}`);
    expect(closest.z).toBeLessThan(0.97);
    expect(templatesFromJson(templatesToJson(templates)).map((t) => Array.from(t.psi))).toEqual(templates.map((t) => Array.from(t.psi)));
  });

  it('the shipped templates are these renders (else `npm run templates` was not run after a change)', () => {
    expect([W, H]).toEqual([SHIPPED_TEMPLATE_SIZE.width, SHIPPED_TEMPLATE_SIZE.height]);
    const shipped = shippedSemaphoreTemplates();
    expect(shipped.map((t) => t.symbol)).toEqual(templates.map((t) => t.symbol));
    for (let k = 0; k < templates.length; k++) {
      const fresh = templates[k]!;
      const stored = shipped[k]!;
      for (let i = 0; i < fresh.psi.length; i++) expect(stored.psi[i], `${fresh.symbol}[${i}]`).toBeCloseTo(fresh.psi[i]!, 12);
      for (let i = 0; i < fresh.mirrored.length; i++) expect(stored.mirrored[i]).toBeCloseTo(fresh.mirrored[i]!, 12);
    }
  });

  it('a sign and its mirror image: A mirrored is G (Z* ≈ 1)', () => {
    expect(gestureAntiSimilarity(template('A').psi, template('G').psi)).toBeGreaterThan(0.99);
    expect(gestureSimilarity(template('A').psi, template('G').psi)).toBeLessThan(0.95);
  });

  it('flags a sign seen in a mirror that is no sign itself', () => {
    // H mirrored: the right arm across to the observer's right, the left low — not in the table.
    const raster = new Raster(W, H);
    raster.fill([170, 180, 170]);
    const h = semaphorePose('H');
    renderBody(raster, VITRUVIAN, { x: W / 2, y: 240, head: 56, right: 180 - h.left, left: 180 - h.right, rightCrosses: true, leftCrosses: false });
    pipeline.reset();
    const frame = pipeline.process(raster.rgba);
    expect(frame.status, frame.message).toBe('ok');
    const r = readSemaphore(frame.psi!, templates);
    expect(r).toMatchObject({ symbol: 'H', mirrored: true });
  });

  it('counts a sign once it is held, not a flicker; the same sign again needs another in between', () => {
    const rec = new SemaphoreRecogniser(templates, { holdMs: 400 });
    const frames: [SemaphoreSymbol, number][] = [['H', 600], ['E', 100], ['H', 300], ['rest', 500], ['H', 500], ['E', 500]];
    let t = 0;
    for (const [s, ms] of frames) {
      for (let k = 0; k < ms; k += 33) rec.update(template(s).psi, (t += 33));
    }
    expect(rec.events.map((e) => e.symbol)).toEqual(['H', 'H', 'E']);
    // No state (the face or an arm lost): nothing is held.
    expect(rec.update(null, t + 33)).toMatchObject({ reading: null, holding: null, event: null });
  });

  it('hysteresis keeps the held sign near the boundary with its neighbour', () => {
    const a = template('R').psi;
    const b = template('S').psi;
    const mix = (k: number) => a.map((v, i) => (1 - k) * v + k * b[i]!);
    const rec = new SemaphoreRecogniser(templates, { holdMs: 0, hysteresis: 0.05 });
    rec.update(a, 0);
    // Just past halfway to S the nearest template is S, but R is still within the margin.
    const past = mix(0.55);
    expect(readSemaphore(past, templates).symbol).toBe('S');
    expect(rec.update(past, 33).holding?.symbol).toBe('R');
    const without = new SemaphoreRecogniser(templates, { holdMs: 0, hysteresis: 0 });
    without.update(a, 0);
    expect(without.update(past, 33).holding?.symbol).toBe('S');
  });

  it('reads a reduced set of the benchmark’s renders (second body model, clutter, noise)', { timeout: 600_000 }, () => {
    const grid = sceneGrid(SEMAPHORE_SIGNS).filter((_, i) => i % 97 === 0);
    let correct = 0;
    const wrong: string[] = [];
    for (const spec of grid) {
      pipeline.reset();
      const frame = pipeline.process(renderScene(spec, W, H).raster.rgba);
      const r = frame.psi ? readSemaphore(frame.psi, templates) : null;
      if (r && r.symbol === spec.symbol && !r.mirrored) correct++;
      else wrong.push(`${spec.symbol} → ${r ? r.symbol : frame.status}`);
    }
    console.log(`${correct}/${grid.length} renders read correctly; wrong: ${wrong.join(', ') || 'none'}`);
    expect(correct / grid.length).toBeGreaterThanOrEqual(0.9);
  });
});
