/**
 * Automatic θ½ (docs/conventions.md §4.2): the grid of frames it is
 * read on, the sample of pairs its median takes on a long clip, and the clamp. Its median against the exact one is in vectors.test.ts (reference
 * vectors) and cli.test.ts (a 4653-frame clip, all 10.8 million pairs).
 */
import { describe, expect, it } from 'vitest';
import {
  AUTO_THETA_FRAMES, AUTO_THETA_PAIRS, autoSensitivity, autoThetaHalf, autoThetaRequest, betaFromThetaHalf, distanceOfAngle, medianUpper, THETA_HALF_MAX, THETA_HALF_MIN,
} from '../../src/similarity/sensitivity';
import { tileShape } from '../../src/similarity/tile';

describe('automatic θ½', () => {
  it('reads every frame of a short clip, and the finest stride leaving at most 512 frames of a long one', () => {
    expect(autoThetaRequest(300)).toEqual({ i0: 0, i1: 300, j0: 0, j1: 300, step: 1 });
    expect(autoThetaRequest(512).step).toBe(1);
    for (const n of [513, 1316, 4653, 5202, 10_000, 123_457]) {
      const req = autoThetaRequest(n);
      const { rows, cols } = tileShape(req);
      expect([req.i0, req.i1, req.j0, req.j1]).toEqual([0, n, 0, n]);
      expect(rows).toBe(cols);
      expect(rows, `n = ${n}`).toBeLessThanOrEqual(AUTO_THETA_FRAMES);
      // One step finer would read more than 512 frames.
      expect(Math.ceil(n / (req.step! - 1)), `n = ${n}`).toBeGreaterThan(AUTO_THETA_FRAMES);
    }
  });
  it('is the angle of the median, clamped to [5°, 45°]', () => {
    expect(autoThetaHalf(distanceOfAngle(20))).toBeCloseTo(20, 9);
    expect(autoThetaHalf(distanceOfAngle(44.9))).toBeCloseTo(44.9, 9);
    expect(autoThetaHalf(distanceOfAngle(45.1))).toBe(THETA_HALF_MAX);
    expect(autoThetaHalf(distanceOfAngle(120))).toBe(45);
    expect(autoThetaHalf(distanceOfAngle(4.9))).toBe(THETA_HALF_MIN);
    expect(autoThetaHalf(0)).toBe(5);
    expect(autoThetaHalf(Number.NaN)).toBe(5);
    // θ½ is where Z = ½.
    expect(Math.exp(-betaFromThetaHalf(20) * distanceOfAngle(20))).toBeCloseTo(0.5, 12);
  });

  it('on a long clip\'s grid reads a sample of the pairs, not all of them, and its median is still the median', () => {
    /**
     * A grid whose every cell is known without storing it (values spread evenly over [0, 1):
     * the exact median of its upper triangle is ½). The proxy counts the cells read and refuses
     * to give more than the sample may take, so a pass over every pair fails at once.
     */
    const grid = (n: number, limit: number) => {
      let reads = 0;
      const cell = (k: number) => {
        const i = Math.floor(k / n), j = k % n;
        return ((i * 7919 + j * 104_729) % 1000) / 1000;
      };
      const D = new Proxy(new Float64Array(0), {
        get: (target, key) => {
          if (typeof key === 'string' && /^\d+$/.test(key)) {
            if (++reads > limit) throw new Error(`read ${reads} cells, the sample takes at most ${limit}`);
            return cell(Number(key));
          }
          return Reflect.get(target, key);
        },
      }) as Float64Array;
      return { D, reads: () => reads };
    };
    // The grid automatic θ½ reads on a long clip: 512 × 512 frames, 130,816 pairs i < j.
    expect((AUTO_THETA_FRAMES * (AUTO_THETA_FRAMES - 1)) / 2).toBeGreaterThan(AUTO_THETA_PAIRS);
    const g = grid(AUTO_THETA_FRAMES, AUTO_THETA_PAIRS);
    const auto = autoSensitivity(g.D, AUTO_THETA_FRAMES);
    expect(g.reads()).toBeGreaterThan(0.9 * AUTO_THETA_PAIRS);
    expect(g.reads()).toBeLessThanOrEqual(AUTO_THETA_PAIRS);
    expect(auto.medianD).toBeGreaterThan(0.48);
    expect(auto.medianD).toBeLessThan(0.52);
    // A 20,000-frame matrix (2 × 10⁸ pairs) with the default sample.
    const big = grid(20_000, 400_000);
    const m = medianUpper(big.D, 20_000);
    expect(big.reads()).toBeLessThanOrEqual(400_000);
    expect(Math.abs(m - 0.5)).toBeLessThan(0.01);
    // And a short one is read whole: every pair once.
    const small = grid(100, 4950);
    medianUpper(small.D, 100);
    expect(small.reads()).toBe(4950);
  });
});
