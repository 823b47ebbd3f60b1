/**
 * The synthetic gallery (docs/motion-graphs.md §10): each motion gets its intended label and graph
 * shape across noise levels and periods. Truths come from the synthesiser's construction
 * (meta.period_s, meta.expected), not from earlier runs of the analysis.
 */
import { describe, expect, it } from 'vitest';
import { MOTIF_LABELS } from '../../src/graph/types';
import { SYNTH_MOTIONS, type SynthMotionName } from '../../src/mocap/synth';
import { analyseSynth, joinedThroughSymmetric, loops, node } from './graph-fixtures';

/** Clean, noisy and fast, moderately noisy and slow. */
const VARIANTS = [
  { noise: 0, periodScale: 1 },
  { noise: 1, periodScale: 0.75 },
  { noise: 0.5, periodScale: 1.3 },
];

function variants(name: SynthMotionName) {
  const info = SYNTH_MOTIONS.find((m) => m.name === name)!;
  return VARIANTS.map((v) => ({ ...v, period: +(info.defaultPeriod * v.periodScale).toFixed(3) }));
}

const cases = (name: SynthMotionName) => variants(name).map((v) => [`noise ${v.noise}°, period ${v.period} s`, v] as const);

function expectPeriod(found: number | null, truth: number) {
  expect(found).not.toBeNull();
  expect(Math.abs(found! - truth) / truth).toBeLessThan(0.05);
}

describe('synthetic gallery: label and graph shape', () => {
  it.each(cases('still'))('still (%s) → stillness, one symmetric state', (_, v) => {
    const { r, n } = analyseSynth('still', { noise: v.noise });
    expect(r.classification.labels[0]).toBe('stillness');
    expect(r.classification.period_s).toBeNull();
    const still = r.motifs.filter((m) => m.label === 'stillness');
    expect(still.reduce((s, m) => s + m.to - m.from + 1, 0)).toBeGreaterThan(0.9 * n);
    expect(r.graph.nodes).toHaveLength(1);
    expect(r.graph.nodes[0]!.symmetric).toBe(true);
    expect(r.graph.edges).toHaveLength(0);
  });

  it.each(cases('jumping-jacks'))('jumping jacks (%s) → symmetric palindrome: two symmetric states, one reversible edge', (_, v) => {
    const { r, synth } = analyseSynth('jumping-jacks', { noise: v.noise, period: v.period });
    expect(r.classification.labels[0]).toBe('symmetric-palindrome');
    expectPeriod(r.classification.period_s, synth.meta.period_s);
    const g = r.graph;
    expect(g.nodes).toHaveLength(2);
    expect(g.nodes.every((x) => x.symmetric && x.name.includes('\u0305'))).toBe(true);
    expect(g.edges).toHaveLength(1);
    const e = g.edges[0]!;
    expect(e.reversible).toBe(true);
    expect(e.symmetric).toBe(true);
    expect(new Set([e.from, e.to])).toEqual(new Set(g.nodes.map((x) => x.id)));
    // Both directions traversed, once per half jack.
    expect(e.spans.some((s) => s.backward)).toBe(true);
    expect(e.spans.some((s) => !s.backward)).toBe(true);
    // The states are the turning points the synthesiser built (top and bottom of each jack).
    const turns = synth.meta.expected.palindromeFrames.map((f) => f + 1);
    const visits = g.nodes.flatMap((x) => x.frames);
    const tol = 0.06 * synth.meta.period_s * synth.fps;
    const matched = turns.filter((t) => visits.some((f) => Math.abs(f - t) <= tol));
    expect(matched.length).toBeGreaterThanOrEqual(turns.length - 2);
  });

  for (const name of ['walking', 'walking-in-place', 'walking-turns'] as const) {
    it.each(cases(name))(`${name} (%s) → anti-phase cycle: A and A* joined by aa* and (aa*)*`, (_, v) => {
      const { r, synth } = analyseSynth(name, { noise: v.noise, period: v.period });
      expect(r.classification.labels[0]).toBe('anti-phase-cycle');
      expect(r.classification.labels).not.toContain('anti-palindrome');
      expectPeriod(r.classification.period_s, synth.meta.period_s);
      const g = r.graph;
      expect(g.nodes).toHaveLength(2);
      const [A, B] = g.nodes as [typeof g.nodes[0], typeof g.nodes[0]];
      expect(A.symmetric || B.symmetric).toBe(false);
      expect(A.mirrorOf).toBe(B.id);
      expect(B.mirrorOf).toBe(A.id);
      expect([A.name, B.name]).toEqual(['A', 'A*']);
      expect(g.edges).toHaveLength(2);
      const ab = g.edges.find((e) => e.from === A.id && e.to === B.id)!;
      const ba = g.edges.find((e) => e.from === B.id && e.to === A.id)!;
      expect(ab).toBeDefined();
      expect(ba).toBeDefined();
      expect(ab.reversible || ba.reversible).toBe(false);
      expect(ab.mirrorOf).toBe(ba.id);
      expect([ab.name, ba.name]).toEqual(['aa*', '(aa*)*']);
      // Half a period between a state and its mirror.
      const halves = [...A.frames, ...B.frames].sort((x, y) => x - y);
      const gaps = halves.slice(1).map((f, k) => f - halves[k]!);
      const half = synth.meta.expected.halfPeriodFrames!;
      for (const gap of gaps) expect(Math.abs(gap - half) / half).toBeLessThan(0.2);
    });
  }

  it.each(cases('jogging-in-place'))('jogging in place (%s) → anti-palindrome: X̄ between A and A*, ax and (ax)*', (_, v) => {
    const { r, synth } = analyseSynth('jogging-in-place', { noise: v.noise, period: v.period });
    expect(r.classification.labels[0]).toBe('anti-palindrome');
    expectPeriod(r.classification.period_s, synth.meta.period_s);
    const g = r.graph;
    const X = g.nodes.filter((x) => x.symmetric);
    const asym = g.nodes.filter((x) => !x.symmetric);
    expect(X).toHaveLength(1);
    expect(asym).toHaveLength(2);
    expect(asym[0]!.mirrorOf).toBe(asym[1]!.id);
    const toX = g.edges.filter((e) => e.reversible && (e.from === X[0]!.id || e.to === X[0]!.id));
    expect(toX).toHaveLength(2);
    expect(toX[0]!.mirrorOf).toBe(toX[1]!.id);
    expect(toX.map((e) => e.name).some((nm) => /^\(.*\)\*$/.test(nm))).toBe(true);
  });

  it.each(cases('limping'))('limping (%s) → asymmetric cycle: one state with a loop', (_, v) => {
    const { r, synth } = analyseSynth('limping', { noise: v.noise, period: v.period });
    expect(r.classification.labels[0]).toBe('asymmetric-cycle');
    expect(r.classification.labels).not.toContain('anti-phase-cycle');
    expectPeriod(r.classification.period_s, synth.meta.period_s);
    expect(r.graph.nodes).toHaveLength(1);
    expect(r.graph.nodes[0]!.symmetric).toBe(false);
    expect(r.graph.edges).toHaveLength(1);
    expect(loops(r.graph, r.graph.nodes[0]!.id)).toHaveLength(1);
    expect(r.graph.edges[0]!.name).toBe('aa');
  });

  it.each(cases('butterfly'))('butterfly (%s) → symmetric cycle: one symmetric state with a symmetric loop', (_, v) => {
    const { r, synth } = analyseSynth('butterfly', { noise: v.noise, period: v.period });
    expect(r.classification.labels[0]).toBe('symmetric-cycle');
    expectPeriod(r.classification.period_s, synth.meta.period_s);
    expect(r.graph.nodes).toHaveLength(1);
    expect(r.graph.nodes[0]!.symmetric).toBe(true);
    expect(r.graph.edges).toHaveLength(1);
    expect(r.graph.edges[0]!.symmetric).toBe(true);
    expect(r.graph.edges[0]!.from).toBe(r.graph.edges[0]!.to);
  });

  it.each(cases('arm-wave'))('arm wave (%s) → asymmetric palindrome: two states, one reversible edge', (_, v) => {
    const { r, synth } = analyseSynth('arm-wave', { noise: v.noise, period: v.period });
    expect(r.classification.labels[0]).toBe('asymmetric-palindrome');
    expectPeriod(r.classification.period_s, synth.meta.period_s);
    expect(r.graph.nodes).toHaveLength(2);
    expect(r.graph.nodes.every((x) => !x.symmetric)).toBe(true);
    expect(r.graph.edges).toHaveLength(1);
    expect(r.graph.edges[0]!.reversible).toBe(true);
  });

  it.each(cases('side-kicks'))('side kicks (%s) → A and A* each with a loop, joined through a symmetric state', (_, v) => {
    const { r, synth } = analyseSynth('side-kicks', { noise: v.noise, period: v.period });
    const g = r.graph;
    const pairs = g.nodes.filter((x) => !x.symmetric && x.mirrorOf);
    const withLoop = pairs.filter((x) => loops(g, x.id).length > 0);
    const A = withLoop.find((x) => withLoop.some((y) => y.id === x.mirrorOf));
    expect(A).toBeDefined();
    const As = node(g, A!.mirrorOf!);
    // The kicks on the right are the kicks on the left mirrored: (aa)*.
    const loopA = loops(g, A!.id);
    const loopAs = loops(g, As.id);
    expect(loopA.some((e) => loopAs.some((f) => e.mirrorOf === f.id))).toBe(true);
    expect(joinedThroughSymmetric(g, A!.id, As.id)).toBe(true);
    // The motifs of thesis 3.5.6: repeated kicks on each side, the anti-palindromic turn.
    const seg = (label: string) => synth.meta.expected.segments.find((s) => s.label === label)!;
    const inside = (label: string, s: { label: string; from: number; to: number }) =>
      s.from - 1 < seg(label).to && s.to - 1 > seg(label).from;
    expect(r.motifs.some((m) => m.label === 'path-repetition' && inside('kicks-left', m))).toBe(true);
    expect(r.motifs.some((m) => m.label === 'path-repetition' && inside('kicks-right', m))).toBe(true);
    const turn = synth.meta.expected.antiPalindromeFrames[0]! + 1;
    expect(r.motifs.some((m) => m.label === 'anti-palindrome' && m.from <= turn && m.to >= turn)).toBe(true);
  });
});

describe('motif list contract', () => {
  it('labels are the twelve names, spans inside the clip, frames 1-based', () => {
    for (const name of ['side-kicks', 'jogging-in-place'] as const) {
      const { r, n } = analyseSynth(name);
      expect(r.motifs.length).toBeGreaterThan(0);
      for (const m of r.motifs) {
        expect(MOTIF_LABELS).toContain(m.label);
        expect(m.from).toBeGreaterThanOrEqual(1);
        expect(m.to).toBeLessThanOrEqual(n);
        expect(m.to).toBeGreaterThanOrEqual(m.from);
      }
      for (const e of r.graph.edges) for (const s of e.spans) expect(s.to).toBeGreaterThan(s.from);
    }
  });
});
