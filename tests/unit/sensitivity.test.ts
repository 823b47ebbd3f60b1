/**
 * Automatic θ½ (docs/conventions.md §4.2): the grid of frames it is
 * read on, and the clamp. Its median against the exact one is in vectors.test.ts (reference
 * vectors) and cli.test.ts (a 4653-frame clip, all 10.8 million pairs).
 */
import { describe, expect, it } from 'vitest';
import {
  AUTO_THETA_FRAMES, autoThetaHalf, autoThetaRequest, betaFromThetaHalf, distanceOfAngle, THETA_HALF_MAX, THETA_HALF_MIN,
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
});
