/**
 * Motion graphs on real CMU trials (docs/motion-graphs.md §10; skipped without the data folder).
 * Walking → anti-phase cycle with the gait period; the calibration pose 135_08 → stillness;
 * the subject-135 karate trials → graphs with mirror pairs A / A*. Trials are subsampled
 * (the analysis reads the plot at 60 fps; the long kata at 30 fps) to keep the run short.
 */
import { expect, it } from 'vitest';
import { loadTrialState } from '../../bench/graphData';
import { DATA_DIR, describeData } from '../dataDir';
import { analyseTrial } from './graph-fixtures';

/**
 * An independent gait period: the autocorrelation peak of the left hip's rotation angle
 * (signed by its flexion axis) between 0.6 and 2 s — one leg's swing, nothing of D or Z.
 */
function hipPeriod(trial: string): number {
  const s = loadTrialState(DATA_DIR, trial);
  const J = s.joints.length;
  const k = s.joints.indexOf('lfemur');
  const a = new Float64Array(s.nFrames);
  for (let f = 0; f < s.nFrames; f++) {
    const o = (f * J + k) * 4;
    a[f] = 2 * Math.acos(Math.min(1, s.psi[o]!)) * Math.sign(s.psi[o + 1]!);
  }
  const mean = a.reduce((x, y) => x + y, 0) / a.length;
  for (let f = 0; f < a.length; f++) a[f] = a[f]! - mean;
  let best = -Infinity;
  let lag = 0;
  for (let L = Math.round(0.6 * s.fps); L <= Math.min(2 * s.fps, a.length / 2); L++) {
    let num = 0;
    let den = 0;
    for (let i = 0; i + L < a.length; i++) { num += a[i]! * a[i + L]!; den += a[i]! * a[i]!; }
    if (num / den > best) { best = num / den; lag = L; }
  }
  return lag / s.fps;
}

describeData('motion graphs on real CMU trials', () => {
  it.each(['02_01', '05_01', '07_03', '16_15'])('walking %s → anti-phase cycle, gait period 0.9–1.3 s, states A and A*', (trial) => {
    const { r } = analyseTrial(trial, 2);
    expect(r.classification.labels[0]).toBe('anti-phase-cycle');
    const P = r.classification.period_s!;
    expect(P).toBeGreaterThan(0.9);
    expect(P).toBeLessThan(1.3);
    expect(Math.abs(P - hipPeriod(trial)) / P).toBeLessThan(0.08);
    const pair = r.graph.nodes.filter((x) => x.mirrorOf);
    expect(pair.length).toBeGreaterThanOrEqual(2);
    expect(r.graph.edges.some((e) => e.name === 'aa*')).toBe(true);
    expect(r.graph.edges.some((e) => e.name === '(aa*)*')).toBe(true);
  });

  // 07_05 is CMU's "slow walk": its gait cycle is about 1.56 s (the hip alone says the same),
  // longer than the 0.9–1.3 s of ordinary walking.
  it('slow walk 07_05 → anti-phase cycle with the period of its hip swing', () => {
    const { r } = analyseTrial('07_05', 2);
    expect(r.classification.labels[0]).toBe('anti-phase-cycle');
    const P = r.classification.period_s!;
    expect(Math.abs(P - hipPeriod('07_05')) / P).toBeLessThan(0.08);
  });

  it('calibration pose 135_08 → stillness, one symmetric state', () => {
    const { r, nFrames } = analyseTrial('135_08', 2);
    expect(r.classification.labels).toEqual(['stillness']);
    expect(r.classification.period_s).toBeNull();
    const still = r.motifs.filter((m) => m.label === 'stillness');
    expect(still.reduce((s, m) => s + m.to - m.from + 1, 0)).toBeGreaterThan(0.9 * nFrames);
    expect(r.graph.nodes).toHaveLength(1);
    expect(r.graph.edges).toHaveLength(0);
  });

  it.each(['135_02', '135_03', '135_04', '135_05', '135_07', '135_09', '135_10'])('karate %s → a graph with mirror pairs A / A*', (trial) => {
    const { r } = analyseTrial(trial, 4);
    const byId = new Map(r.graph.nodes.map((x) => [x.id, x]));
    const paired = r.graph.nodes.filter((x) => x.mirrorOf);
    expect(paired.length).toBeGreaterThanOrEqual(2);
    for (const x of paired) {
      const y = byId.get(x.mirrorOf!)!;
      expect(y.mirrorOf).toBe(x.id);
      expect(x.symmetric || y.symmetric).toBe(false);
      // A and A* are named as a pair and drawn on opposite sides of the symmetry axis.
      expect(y.name.replace('*', '')).toBe(x.name.replace('*', ''));
      expect(Math.sign(x.x)).toBe(-Math.sign(y.x));
    }
    // Every state and path knows its frames.
    for (const x of r.graph.nodes) expect(x.frames.length).toBeGreaterThan(0);
    for (const e of r.graph.edges) expect(e.spans.length).toBeGreaterThan(0);
  });
});
