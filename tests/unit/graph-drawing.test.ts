/**
 * The motion graph's drawing (docs/motion-graphs.md §6.10): on every real CMU trial (and the
 * synthetic gallery), no two state circles overlap and no label meets another label or a
 * state, while symmetric states stay on the axis and mirror pairs stay mirror images. Graphs
 * are built as the bench builds them: the trial's Ψ, full D and D*, analysed (every second
 * frame of a 120 fps take; the analysis reads the plot at 60 fps).
 */
import { expect, it } from 'vitest';
import { loadSynth, loadTrial, matricesInput, REAL_TRIALS } from '../../bench/graphData';
import { drawingOverlaps, layoutGraph, type GraphDrawing } from '../../src/graph/drawing';
import { racemise, readMotion, type MotionGraph } from '../../src/graph/index';
import { SYNTH_MOTION_NAMES } from '../../src/mocap/synth';
import { DATA_DIR, describeData, listData } from '../dataDir';
import { describe } from 'vitest';

/** The thesis's layout rules, checked on the drawing. */
function expectThesisRules(g: MotionGraph, d: GraphDrawing, what: string): void {
  const at = new Map(d.nodes.map((n) => [n.node.id, n]));
  expect(d.nodes.length, `${what}: every state drawn`).toBe(g.nodes.length);
  for (const n of d.nodes) {
    if (n.node.symmetric) expect(n.x, `${what}: symmetric ${n.node.name} on the axis`).toBeCloseTo(d.axisX, 6);
    const m = n.node.mirrorOf ? at.get(n.node.mirrorOf) : undefined;
    if (!m || n.node.symmetric || m.node.symmetric) continue;
    expect(n.x - d.axisX, `${what}: ${n.node.name} opposite its mirror ${m.node.name}`).toBeCloseTo(d.axisX - m.x, 6);
    expect(n.y, `${what}: ${n.node.name} at its mirror's height`).toBeCloseTo(m.y, 6);
    if (n.node.name.endsWith('*')) expect(n.x, `${what}: the starred mirror on the right`).toBeGreaterThan(d.axisX);
  }
  // The box holds everything drawn.
  const [x0, y0, w, h] = d.viewBox;
  const inside = (x: number, y: number) => x >= x0 && x <= x0 + w && y >= y0 && y <= y0 + h;
  for (const n of d.nodes) expect(inside(n.x - n.r, n.y - n.r) && inside(n.x + n.r, n.y + n.r), `${what}: ${n.node.name} in the box`).toBe(true);
  for (const e of d.edges) expect(inside(e.label.x, e.label.y) && inside(e.label.x + e.label.w, e.label.y + e.label.h), `${what}: label ${e.edge.name} in the box`).toBe(true);
}

function expectClean(g: MotionGraph, what: string): GraphDrawing {
  const d = layoutGraph(g);
  expect(drawingOverlaps(d), `${what}: overlaps`).toEqual([]);
  expectThesisRules(g, d, what);
  // Every path label near its own curve (its box within a few label heights of it), not
  // parked far away. Measured to the box, so a long name is not held against its width; in
  // the most crowded drawing (14_20 racemised, 24 states) the nearest free spot is 82 px out.
  for (const e of d.edges) {
    const b = e.label;
    const toBox = (x: number, y: number) => Math.hypot(Math.max(b.x - x, 0, x - (b.x + b.w)), Math.max(b.y - y, 0, y - (b.y + b.h)));
    const near = Math.min(...e.samples.map(([x, y]) => toBox(x, y)));
    expect(near, `${what}: label ${e.edge.name} beside its path`).toBeLessThan(90);
  }
  return d;
}

describe('drawing geometry', () => {
  it('finds the overlaps it is asked about', () => {
    const node = (id: string, x: number, symmetric = false) => ({ id, name: id, symmetric, mirrorOf: null, frames: [1], dwell: [[1, 1]] as [number, number][], x, y: 0, score: 1 });
    // Two states at the same composite-basis point are pulled apart, not drawn on top of each other.
    const g: MotionGraph = { nodes: [node('X', 0, true), node('Y', 0, true), node('B', -0.5), node('C', -0.5)], edges: [] };
    const d = layoutGraph(g);
    expect(drawingOverlaps(d)).toEqual([]);
    const [X, Y] = d.nodes;
    expect(X!.x).toBe(Y!.x);
    expect(Math.abs(X!.y - Y!.y)).toBeGreaterThanOrEqual(X!.r + Y!.r);
    // And the checker itself reports a forced overlap.
    const forced: GraphDrawing = { ...d, nodes: d.nodes.map((n) => ({ ...n, x: 100, y: 100, label: { ...n.label, x: 95, y: 95 } })) };
    expect(drawingOverlaps(forced).length).toBeGreaterThan(3);
  });

  it.each(SYNTH_MOTION_NAMES)('gallery %s: no overlaps, racemised too', (name) => {
    const m = loadSynth(name, {}, 2);
    const g = readMotion(matricesInput(m)).graph;
    expectClean(g, name);
    expectClean(racemise(g), `${name} racemised`);
  });
});

describeData('the motion graph drawn for every real CMU trial', () => {
  const present = new Set(listData('.amc', 'cmu', 'amc').map((f) => f.replace(/\.amc$/, '')));
  const trials = REAL_TRIALS.filter((t) => present.has(t));
  it('has the trials of the data folder', () => { expect(trials.length).toBe(present.size); });
  it.each(trials)('%s: no two states or labels meet; the thesis\'s rules hold', (trial) => {
    const m = loadTrial(DATA_DIR, trial, 2);
    const g = readMotion(matricesInput(m)).graph;
    const d = expectClean(g, trial);
    expectClean(racemise(g), `${trial} racemised`);
    expect(d.nodes.length).toBe(g.nodes.length);
  });
});
