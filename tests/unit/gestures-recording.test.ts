/**
 * The recording of gesture states (docs/gestures.md §16): its rolling window holds the same Z
 * and Z* as the cosines computed directly (gestureSimilarity, gestureAntiSimilarity), whatever
 * the window and after scrubbing; the mirror of a state has Z*_ii = 1 with it; the motion
 * graph's input is D = 1 − Z of the states, frames 1-based and sampled when long.
 */
import { describe, expect, it } from 'vitest';
import { GestureRecording } from '../../src/gestures/recording';
import { gestureAntiSimilarity, gestureSimilarity, mirrorGestureState } from '../../src/gestures/particles';
import { mulberry32 } from '../../src/mocap/synth/noise';

function states(n: number, seed = 3): Float64Array[] {
  const random = mulberry32(seed);
  return Array.from({ length: n }, () => Float64Array.from({ length: 15 }, () => random() * 2 - 1));
}

describe('the gesture recording', () => {
  it('keeps Z and Z* of the window as the direct cosines', () => {
    const psi = states(40);
    const rec = new GestureRecording({ window: 12 });
    psi.forEach((p, f) => rec.append(p, f / 10));
    expect(rec.length).toBe(40);
    expect(rec.fps()).toBeCloseTo(10, 9);
    const check = () => {
      const v = rec.windowView();
      for (let j = Math.max(0, v.end - v.window + 1); j <= v.end; j++) {
        for (let i = Math.max(0, j - v.window + 1); i <= j; i++) {
          const w = rec.windowPair(i, j)!;
          expect(w.z).toBeCloseTo(gestureSimilarity(psi[j]!, psi[i]!), 6);
          expect(w.zStar).toBeCloseTo(gestureAntiSimilarity(psi[j]!, psi[i]!), 6);
        }
      }
    };
    check();
    rec.showUpTo(20);
    expect(rec.windowView().end).toBe(20);
    check();
    rec.setWindow(30);
    check();
    expect(rec.windowPair(0, 35)).toBeNull();
    expect(() => rec.append(new Float64Array(14), 5)).toThrow(/15 numbers/);
  });

  it('a state and its mirror: Z*_ii = 1, and the graph input is 1 − Z, 1 − Z*', () => {
    const [a] = states(1, 8);
    const rec = new GestureRecording();
    rec.append(a!, 0);
    rec.append(mirrorGestureState(a!), 0.1);
    const p = rec.pair(0, 1);
    expect(p.zStar).toBeCloseTo(1, 12);
    expect(p.z).toBeCloseTo(gestureSimilarity(a!, mirrorGestureState(a!)), 12);
    for (const [k, p2] of states(8, 9).entries()) rec.append(p2, 0.2 + k / 10);
    const input = rec.graphInput();
    expect(input.n).toBe(10);
    expect(input.D[0 * 10 + 1]).toBeCloseTo(1 - p.z, 6);
    expect(input.Dstar[0 * 10 + 1]).toBeCloseTo(1 - p.zStar, 6);
    expect(input.D[3 * 10 + 3]).toBeCloseTo(0, 6);
    const sampled = rec.graphInput(4);
    expect(sampled.n).toBe(4);
    expect(sampled.D[1 * 4 + 2]).toBeCloseTo(1 - rec.pair(3, 6).z, 6);
  });
});
