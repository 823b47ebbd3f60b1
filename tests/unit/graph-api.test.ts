/**
 * analyzeMotion's contract: input checks, thresholds, frame numbering, invariances, and the
 * exports (racemisation, DOT, GraphML, CSV, node-link JSON).
 */
import { describe, expect, it } from 'vitest';
import { loadSynth } from '../../bench/graphData';
import { notationRuns } from '../../src/views/graphView';
import {
  DEFAULT_THRESHOLDS, analyzeMotion, motifsToCsv, racemise,
  resolveThresholds, toDot, toGraphML, toNodeLink, MOTIF_LABELS,
} from '../../src/graph/index';
import { angleOfDistance, distanceOfAngle } from '../../src/similarity/sensitivity';

const synth = (name: string, params = {}) => loadSynth(name, params, 2);

/** The same clip played backwards: row/column i ↦ n − 1 − i. */
function reversed(D: Float32Array, n: number): Float32Array {
  const R = new Float32Array(n * n);
  for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) R[i * n + j] = D[(n - 1 - i) * n + (n - 1 - j)]!;
  return R;
}

describe('analyzeMotion input and thresholds', () => {
  it('rejects inconsistent input with a message naming the field', () => {
    const D = new Float32Array(9);
    expect(() => analyzeMotion({ D, Dstar: new Float32Array(8), n: 3, fps: 120 })).toThrow(/Dstar.*9/);
    expect(() => analyzeMotion({ D, Dstar: D, n: 4, fps: 120 })).toThrow(/D must be.*16/);
    expect(() => analyzeMotion({ D, Dstar: D, n: 3, fps: 0 })).toThrow(/fps/);
    expect(() => analyzeMotion({ D, Dstar: D, n: 0, fps: 120 })).toThrow(/n must/);
  });

  it('thresholds are angles in degrees with defaults; nonsense is refused', () => {
    expect(Object.isFrozen(DEFAULT_THRESHOLDS)).toBe(true);
    for (const k of ['thetaHalf', 'thetaS', 'clusterTolerance', 'stillnessAngle'] as const) {
      expect(DEFAULT_THRESHOLDS[k]).toBeGreaterThan(0);
      expect(DEFAULT_THRESHOLDS[k]).toBeLessThan(90);
    }
    expect(angleOfDistance(distanceOfAngle(13))).toBeCloseTo(13, 9);
    expect(distanceOfAngle(DEFAULT_THRESHOLDS.thetaS)).toBeCloseTo(1 - Math.cos((DEFAULT_THRESHOLDS.thetaS * Math.PI) / 360), 12);
    expect(() => resolveThresholds({ thetaS: -1 })).toThrow(/thetaS/);
    expect(() => resolveThresholds({ minStillness: Number.NaN })).toThrow(/minStillness/);
    expect(resolveThresholds({ thetaHalf: 20 }).thetaHalf).toBe(20);
  });

  it('a tiny clip gives an empty but well-formed answer', () => {
    const a = analyzeMotion({ D: new Float32Array([0]), Dstar: new Float32Array([0]), n: 1, fps: 120 });
    expect(a.graph).toEqual({ nodes: [], edges: [] });
    expect(a.classification.symmetricFraction).toBe(1);
  });

  it('changing a threshold changes the reading: θ_s, cluster tolerance', () => {
    const jj = synth('jumping-jacks');
    const base = analyzeMotion({ D: jj.D, Dstar: jj.Dstar, n: jj.n, fps: jj.fps });
    expect(base.classification.labels[0]).toBe('symmetric-palindrome');
    // With θ_s far below the synthesiser's noise no pose counts as symmetric any more.
    const strict = analyzeMotion({ D: jj.D, Dstar: jj.Dstar, n: jj.n, fps: jj.fps }, { thetaS: 0.05 });
    expect(strict.classification.symmetricFraction).toBeLessThan(0.2);
    expect(strict.classification.labels[0]).toBe('asymmetric-palindrome');
    expect(strict.graph.nodes.some((x) => x.symmetric)).toBe(false);

    const walk = synth('walking');
    const two = analyzeMotion({ D: walk.D, Dstar: walk.Dstar, n: walk.n, fps: walk.fps });
    expect(two.graph.nodes).toHaveLength(2);
    // A tolerance wider than the distance between A and A* merges them into one state.
    const one = analyzeMotion({ D: walk.D, Dstar: walk.Dstar, n: walk.n, fps: walk.fps }, { clusterTolerance: 60 });
    expect(one.graph.nodes.length).toBeLessThan(2);
  });
});

describe('frames and invariances', () => {
  it('frames are frameOffset + row · frameStep', () => {
    const w = synth('walking');
    const a = analyzeMotion({ D: w.D, Dstar: w.Dstar, n: w.n, fps: w.fps, frameStep: 2 });
    const b = analyzeMotion({ D: w.D, Dstar: w.Dstar, n: w.n, fps: w.fps, frameStep: 2, frameOffset: 101 });
    expect(b.motifs.map((m) => [m.from - 100, m.to - 100])).toEqual(a.motifs.map((m) => [m.from, m.to]));
    expect(b.graph.nodes.map((x) => x.frames.map((f) => f - 100))).toEqual(a.graph.nodes.map((x) => x.frames));
    const last = 1 + (w.n - 1) * 2;
    for (const m of a.motifs) expect(m.to).toBeLessThanOrEqual(last);
  });

  it.each([['walking', 'anti-phase-cycle'], ['jumping-jacks', 'symmetric-palindrome'], ['limping', 'asymmetric-cycle']])(
    '%s played backwards keeps its label and period', (name, label) => {
      const m = synth(name);
      const fwd = analyzeMotion({ D: m.D, Dstar: m.Dstar, n: m.n, fps: m.fps });
      const bwd = analyzeMotion({ D: reversed(m.D, m.n), Dstar: reversed(m.Dstar, m.n), n: m.n, fps: m.fps });
      expect(fwd.classification.labels[0]).toBe(label);
      expect(bwd.classification.labels[0]).toBe(label);
      expect(bwd.classification.period_s!).toBeCloseTo(fwd.classification.period_s!, 1);
      expect(bwd.graph.nodes.length).toBe(fwd.graph.nodes.length);
    });
});

describe('path displacement (the path feature, docs/motion-graphs.md §6.8)', () => {
  it('walking paths carry the root displacement, forward in the body frame; marching in place does not move', () => {
    const w = synth('walking');
    const a = analyzeMotion({ D: w.D, Dstar: w.Dstar, n: w.n, fps: w.fps, frameStep: 2, rootXZ: w.state.rootXZ, heading: w.state.heading });
    const speed = w.synth.meta.expected.speed_mps;
    expect(speed).toBeGreaterThan(0.5);
    for (const e of a.graph.edges) {
      for (const s of e.spans) {
        const [x, z] = s.move!;
        const expected = (speed * (s.to - s.from)) / w.synth.fps;
        expect(Math.abs(Math.hypot(x, z) - expected) / expected).toBeLessThan(0.25);
        expect(Math.abs(x)).toBeLessThan(0.3 * Math.abs(z));
      }
    }
    const m = synth('walking-in-place');
    const b = analyzeMotion({ D: m.D, Dstar: m.Dstar, n: m.n, fps: m.fps, frameStep: 2, rootXZ: m.state.rootXZ, heading: m.state.heading });
    for (const e of b.graph.edges) for (const s of e.spans) expect(Math.hypot(...s.move!)).toBeLessThan(0.1);
    expect(() => analyzeMotion({ D: m.D, Dstar: m.Dstar, n: m.n, fps: m.fps, rootXZ: new Float64Array(2), heading: m.state.heading })).toThrow(/rootXZ/);
  });
});

describe('racemisation and exports', () => {
  it('racemise adds the missing mirrors, dotted, and leaves a racemic graph alone', () => {
    const limp = synth('limping');
    const g = analyzeMotion({ D: limp.D, Dstar: limp.Dstar, n: limp.n, fps: limp.fps }).graph;
    expect(g.nodes).toHaveLength(1);
    const rg = racemise(g);
    expect(rg.nodes).toHaveLength(2);
    const [A, As] = rg.nodes as [typeof rg.nodes[0], typeof rg.nodes[0]];
    expect(As.inferred).toBe(true);
    expect(As.name).toBe(A.name + '*');
    expect(As.mirrorOf).toBe(A.id);
    expect(A.mirrorOf).toBe(As.id);
    expect(As.x).toBe(-A.x);
    expect(rg.edges).toHaveLength(2);
    const mirrored = rg.edges.find((e) => e.inferred)!;
    expect(mirrored.name).toBe('(aa)*');
    expect([mirrored.from, mirrored.to]).toEqual([As.id, As.id]);
    // The input graph is not changed.
    expect(g.nodes).toHaveLength(1);
    expect(g.nodes[0]!.mirrorOf).toBeNull();

    const walk = synth('walking');
    const wg = analyzeMotion({ D: walk.D, Dstar: walk.Dstar, n: walk.n, fps: walk.fps }).graph;
    const rw = racemise(wg);
    expect(rw.nodes.length).toBe(wg.nodes.length);
    expect(rw.edges.length).toBe(wg.edges.length);
    const jj = synth('jumping-jacks');
    const jg = analyzeMotion({ D: jj.D, Dstar: jj.Dstar, n: jj.n, fps: jj.fps }).graph;
    expect(racemise(jg).nodes.length).toBe(jg.nodes.length);
  });

  it('DOT, GraphML, node-link JSON and CSV carry every state, path and motif', () => {
    const jog = synth('jogging-in-place');
    const a = analyzeMotion({ D: jog.D, Dstar: jog.Dstar, n: jog.n, fps: jog.fps });
    const g = racemise(a.graph);
    const dot = toDot(g);
    expect(dot.startsWith('digraph')).toBe(true);
    for (const nd of g.nodes) expect(dot).toContain(`"${nd.id}" [label="${nd.name}"`);
    expect((dot.match(/->/g) ?? []).length).toBe(g.edges.length);
    expect((dot.match(/dir=both/g) ?? []).length).toBe(g.edges.filter((e) => e.reversible).length);
    expect(dot).toContain('shape=doublecircle');

    const xml = toGraphML(g);
    expect(xml.startsWith('<?xml')).toBe(true);
    expect((xml.match(/<node /g) ?? []).length).toBe(g.nodes.length);
    expect((xml.match(/<edge /g) ?? []).length).toBe(g.edges.length);
    expect((xml.match(/<data key="e_reversible">true<\/data>/g) ?? []).length).toBe(g.edges.filter((e) => e.reversible).length);
    // Balanced tags: every opened element is closed.
    for (const tag of ['graphml', 'graph', 'node', 'edge', 'data']) {
      const open = (xml.match(new RegExp(`<${tag}[ >]`, 'g')) ?? []).length;
      const close = (xml.match(new RegExp(`</${tag}>`, 'g')) ?? []).length;
      expect(close).toBe(open);
    }

    const nl = toNodeLink(g);
    expect(JSON.parse(JSON.stringify(nl)).links).toHaveLength(g.edges.length);
    expect(nl.links.every((l) => typeof (l as { source: unknown }).source === 'string')).toBe(true);

    const csv = motifsToCsv(a.motifs).trim().split('\n');
    expect(csv[0]).toBe('label,from,to,period_s,score');
    expect(csv).toHaveLength(a.motifs.length + 1);
    for (const row of csv.slice(1)) {
      const [label, from, to, , score] = row.split(',');
      expect(MOTIF_LABELS).toContain(label);
      expect(Number(to)).toBeGreaterThanOrEqual(Number(from));
      expect(Number(score)).toBeGreaterThan(0);
      expect(Number(score)).toBeLessThanOrEqual(1);
    }
  });

  it('GraphML escapes markup in names', () => {
    const xml = toGraphML({ nodes: [{ id: 'a<b', name: 'A&"B"', symmetric: false, mirrorOf: null, frames: [1], dwell: [[1, 1]], x: 0, y: 0, score: 1 }], edges: [] });
    expect(xml).toContain('id="a&lt;b"');
    expect(xml).toContain('A&amp;&quot;B&quot;');
  });
});

describe('notation', () => {
  it('names use the thesis notation: overbars on symmetric states and paths, * and subscripts', () => {
    const jj = synth('jumping-jacks');
    const g = analyzeMotion({ D: jj.D, Dstar: jj.Dstar, n: jj.n, fps: jj.fps }).graph;
    const e = g.edges[0]!;
    // The view draws the overbar over every letter of a symmetric path's name.
    expect(notationRuns(e.name)).toEqual([{ text: e.name.replace(/\u0305/g, ''), bar: true }]);
    expect(notationRuns('(ab\u0305)*₂')).toEqual([{ text: '(a', bar: false }, { text: 'b', bar: true }, { text: ')*₂', bar: false }]);
  });
});
