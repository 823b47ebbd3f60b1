import { describe, expect, it } from 'vitest';
import { prepareClip, speedTrack } from '../../src/similarity/prepare';
import { clipFromSynth, synthesize } from '../../src/mocap/synth';
import { distanceTileReference } from '../../src/similarity/reference';

function synthClip(name: string) {
  return clipFromSynth(synthesize(name, { duration: 2 }));
}

describe('what the page derives from a clip', () => {
  it('gives the speed track |dΨ/dt| = D(Ψ_i, Ψ_(i−1))·fps', () => {
    const p = prepareClip(synthClip('walking'), 'synth', 'walking', []);
    const N = p.nFrames;
    const J = p.state.weights.length;
    const D = new Float64Array(N - 1);
    // D(i, i−1) from the reference over the first sub-diagonal, one pair at a time
    for (let i = 1; i < N; i++) {
      const out = new Float64Array(1);
      distanceTileReference(p.state.psi, null, p.state.weights, { i0: i, i1: i + 1, j0: i - 1, j1: i }, out, null);
      D[i - 1] = out[0]!;
    }
    for (let i = 1; i < N; i++) expect(p.speed[i]).toBeCloseTo(D[i - 1]! * p.fps, 5);
    expect(p.speed[0]).toBe(p.speed[1]);
    expect(p.state.psi.length).toBe(N * J * 4);
    expect(p.positions.length).toBe(N * p.clip.joints.length * 3);
  });

  it('shows stillness as a slow track and motion as a fast one', () => {
    const still = prepareClip(synthClip('still'), 'synth', 'still', []);
    const jacks = prepareClip(synthClip('jumping-jacks'), 'synth', 'jumping-jacks', []);
    const mean = (a: Float32Array) => a.reduce((x, y) => x + y, 0) / a.length;
    expect(mean(jacks.speed)).toBeGreaterThan(10 * mean(still.speed));
  });

  it('keeps a constant state still: zero speed', () => {
    const psi = new Float32Array(5 * 2 * 4);
    for (let f = 0; f < 5; f++) { psi[f * 8] = 1; psi[f * 8 + 4] = Math.SQRT1_2; psi[f * 8 + 5] = Math.SQRT1_2; }
    const s = speedTrack(psi, Float64Array.from([0.5, 0.5]), 5, 120);
    // (float32 rounding of 1/√2 leaves ~1e-8 per frame, not more)
    for (const v of s) expect(v).toBeLessThan(1e-5);
    expect(s.length).toBe(5);
  });
});
