/**
 * Ψ, D and D* against the independently computed reference vectors in shared/data/vectors.
 */
import { expect, it } from 'vitest';
import { parseAsf } from '../../src/mocap/asf';
import { parseAmc } from '../../src/mocap/amc';
import { clipFromAmc } from '../../src/mocap/clip';
import { parseBvh } from '../../src/mocap/bvh';
import { bodyState, mirrorState, selectFrames, type BodyState } from '../../src/mocap/state';
import { distanceTileReference } from '../../src/similarity/reference';
import { angleOfDistance, AUTO_THETA_PAIRS, autoSensitivity, medianUpper } from '../../src/similarity/sensitivity';
import { describeData, listData, readData } from '../dataDir';

interface Vectors {
  source: string;
  selection: string;
  joints: string[];
  N: number;
  medianD_upper: number;
  psi: Record<string, number[][]>;
  pairs: Array<{ i: number; j: number; D: number; Dstar: number }>;
}

/** Reproduces each file's frame selection from its own description. */
function stateFor(v: Vectors): BodyState {
  const m = /^cmu\/asf\/(\S+) \+ cmu\/amc\/(\S+)$/.exec(v.source);
  if (m) {
    const sk = parseAsf(readData('cmu', 'asf', m[1]!), m[1]!);
    const s = bodyState(clipFromAmc(sk, parseAmc(readData('cmu', 'amc', m[2]!), sk, m[2]!)));
    if (v.selection === 'all frames') return s;
    const step = /every (\d+)(?:st|nd|rd|th) frame from frame 1/.exec(v.selection);
    if (step) return selectFrames(s, 0, s.nFrames, Number(step[1]));
  }
  const b = /^cmu\/bvh\/(\S+)$/.exec(v.source);
  const rows = /MOTION rows (\d+)\.\.(\d+)/.exec(v.selection);
  if (b && rows) return bodyState(parseBvh(readData('cmu', 'bvh', b[1]!), b[1]!, { from: Number(rows[1]), to: Number(rows[2]) }).clip);
  throw new Error(`unknown selection in vectors: ${v.source} / ${v.selection}`);
}

describeData('reference vectors', () => {
  const files = listData('.json', 'vectors');
  it('are present', () => expect(files.length).toBeGreaterThanOrEqual(4));
  it.each(files)('%s: Ψ to 1e-9, D and D* to 1e-6, median D', (f) => {
    const v = JSON.parse(readData('vectors', f)) as Vectors;
    const s = stateFor(v);
    expect(s.joints).toEqual(v.joints);
    expect(s.nFrames).toBe(v.N);
    const J = s.joints.length;
    for (const [frame, qs] of Object.entries(v.psi)) {
      qs.forEach((q, k) => q.forEach((c, comp) => {
        expect(Math.abs(s.psi[(Number(frame) * J + k) * 4 + comp]! - c)).toBeLessThan(1e-9);
      }));
    }
    const psi = Float32Array.from(s.psi);
    const mir = Float32Array.from(mirrorState(s.psi, s.twin));
    for (const p of v.pairs) {
      const d = new Float32Array(1);
      const ds = new Float32Array(1);
      distanceTileReference(psi, mir, s.weights, { i0: p.i, i1: p.i + 1, j0: p.j, j1: p.j + 1 }, d, ds);
      expect(Math.abs(d[0]! - p.D)).toBeLessThan(1e-6);
      expect(Math.abs(ds[0]! - p.Dstar)).toBeLessThan(1e-6);
    }
    const D = new Float64Array(s.nFrames * s.nFrames);
    distanceTileReference(s.psi, null, s.weights, { i0: 0, i1: s.nFrames, j0: 0, j1: s.nFrames }, D, null);
    expect(Math.abs(medianUpper(D, s.nFrames) - v.medianD_upper)).toBeLessThan(1e-9);
    // Beyond AUTO_THETA_PAIRS pairs the median is read from a sample of them (the branch long
    // clips take): it stays within a fraction of a percent of the exact median.
    const pairs = (s.nFrames * (s.nFrames - 1)) / 2;
    expect(pairs).toBeGreaterThan(AUTO_THETA_PAIRS);
    const sampled = medianUpper(D, s.nFrames, AUTO_THETA_PAIRS);
    expect(Math.abs(sampled / v.medianD_upper - 1)).toBeLessThan(0.005);
    // and the automatic θ½ it gives is the exact median's angle to a twentieth of a degree.
    const auto = autoSensitivity(D, s.nFrames);
    expect(auto.medianD).toBe(sampled);
    expect(Math.abs(auto.thetaHalf - angleOfDistance(v.medianD_upper))).toBeLessThan(0.05);
  });
});
