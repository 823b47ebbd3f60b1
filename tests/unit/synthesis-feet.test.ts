/**
 * Keeping feet on the floor (docs/synthesis.md §5.2–5.3): the two-bone leg solve that holds a
 * second planted foot (checked by forward kinematics: the hip stays, the ankle goes where it is
 * sent, the foot keeps its orientation, nothing else moves), for ASF bones and for the same
 * skeleton written as BVH; and paths left out because alone they skate more than the bound.
 */
import { describe, expect, it } from 'vitest';
import { jointPositions } from '../../src/mocap/kinematics';
import { parseBvh } from '../../src/mocap/bvh';
import type { Clip } from '../../src/mocap/types';
import { footSkate, writeBvh } from '../../src/synthesis';
import { legsOf, reachable, reachWithLeg } from '../../src/synthesis/legReach';
import { pathSkate, SKATE_BOUND } from '../../src/synthesis/model';
import { material } from './synthesis-fixtures';
import { describeData } from '../dataDir';

/** One frame of a clip as a clip of its own, its rotations a copy. */
function frameOf(clip: Clip, f: number): Clip {
  const nj = clip.joints.length;
  return {
    ...clip, nFrames: 1,
    rotations: clip.rotations.slice(f * nj * 4, (f + 1) * nj * 4),
    rootPosition: clip.rootPosition.slice(3 * f, 3 * f + 3),
    frameNumbers: Int32Array.of(1),
  };
}

function checkReach(clip: Clip): void {
  const legs = legsOf(clip);
  expect(legs[0]).not.toBeNull();
  expect(legs[1]).not.toBeNull();
  const nj = clip.joints.length;
  let checked = 0;
  const dist = (p: Float32Array, i: number, j: number) => Math.hypot(p[3 * i]! - p[3 * j]!, p[3 * i + 1]! - p[3 * j + 1]!, p[3 * i + 2]! - p[3 * j + 2]!);
  for (let f = 0; f < clip.nFrames; f += 7) {
    for (const side of [0, 1] as const) {
      const leg = legs[side]!;
      const one = frameOf(clip, f);
      const before = jointPositions(one);
      const shift: [number, number, number] = [0.04, 0, -0.03];
      // Near full stretch the leg is bent short of it on purpose (reachable): exact reach is
      // checked where the leg and its target are well within it.
      const full = dist(before, leg.hip, leg.knee) + dist(before, leg.knee, leg.ankle);
      const a = leg.ankle, h = leg.hip;
      const target = Math.hypot(before[3 * a]! + shift[0] - before[3 * h]!, before[3 * a + 1]! - before[3 * h + 1]!, before[3 * a + 2]! + shift[2] - before[3 * h + 2]!);
      if (Math.max(dist(before, a, h), target) > 0.95 * full) continue;
      checked++;
      reachWithLeg(one, leg, one.rotations as Float64Array, before, shift);
      const after = jointPositions(one);
      const at = (p: Float32Array, j: number) => [p[3 * j]!, p[3 * j + 1]!, p[3 * j + 2]!];
      // The hip stays; the ankle moves by the shift.
      at(after, leg.hip).forEach((v, i) => expect(Math.abs(v - at(before, leg.hip)[i]!)).toBeLessThan(1e-5));
      at(after, leg.ankle).forEach((v, i) => expect(Math.abs(v - at(before, leg.ankle)[i]! - shift[i]!)).toBeLessThan(1e-5));
      // Everything below the ankle moves with it: the foot's orientation is kept.
      const below = new Set<number>();
      clip.joints.forEach((j, i) => { if (j.parent >= 0 && (below.has(j.parent) || leg.feet.includes(i))) below.add(i); });
      for (const j of below) {
        at(after, j).forEach((v, i) => expect(Math.abs(v - at(before, j)[i]! - (at(after, leg.ankle)[i]! - at(before, leg.ankle)[i]!))).toBeLessThan(1e-5));
      }
      // The rest of the body does not move.
      const leg3 = new Set([leg.upper, leg.lower, ...below, leg.knee, leg.ankle]);
      for (let j = 0; j < nj; j++) if (!leg3.has(j)) at(after, j).forEach((v, i) => expect(Math.abs(v - at(before, j)[i]!)).toBeLessThan(1e-5));
    }
  }
  expect(checked).toBeGreaterThan(10);
  // No shift, no change; far out of reach, a leg stretched short of straight and no NaN.
  const one = frameOf(clip, 20);
  const before = jointPositions(one);
  const rot = Float64Array.from(one.rotations);
  reachWithLeg(one, legs[0]!, one.rotations as Float64Array, before, [0, 0, 0]);
  for (let k = 0; k < rot.length; k++) expect(Math.abs(Math.abs(one.rotations[k]!) - Math.abs(rot[k]!))).toBeLessThan(1e-9);
  reachWithLeg(one, legs[0]!, one.rotations as Float64Array, before, [0, -3, 0]);
  const far = jointPositions(one);
  expect(Array.from(far).every(Number.isFinite)).toBe(true);
}

describe('the leg solve that holds a second planted foot', () => {
  const { clip } = material('walking');

  it('moves the ankle where it is sent, keeps the hip and the foot\'s orientation, and nothing else (ASF bones)', () => {
    checkReach(clip);
  });

  it('does the same on the skeleton written as BVH (joints at their offsets)', () => {
    const bvh = parseBvh(writeBvh(clip), 'walking.bvh').clip;
    expect(bvh.segmentConvention).toBe('parent');
    checkReach(bvh);
  });

  it('bends short of full stretch along a smooth curve', () => {
    const a = 0.45, b = 0.42;
    expect(reachable(0.5, a, b)).toBe(0.5);
    let last = reachable(0.8, a, b);
    for (let w = 0.801; w < 2; w += 0.001) {
      const c = reachable(w, a, b);
      expect(c).toBeLessThan(a + b);
      expect(c).toBeGreaterThanOrEqual(last);
      expect(c - last).toBeLessThan(0.0011);
      last = c;
    }
  });
});

describeData('paths that skate more than the bound alone are left out (135_09, lunge punch)', () => {
  it('keeps only paths within 1.5× the trial\'s own share, and still moves every way', () => {
    const { clip, model } = material('135_09');
    const own = footSkate(clip);
    expect(SKATE_BOUND).toBe(1.5);
    expect(model.sliding.length).toBeGreaterThan(0);
    for (const p of model.sliding) expect(pathSkate(model.source, p)).toBeGreaterThan(SKATE_BOUND * own);
    for (const p of model.paths) expect(pathSkate(model.source, p)).toBeLessThanOrEqual(SKATE_BOUND * own);
    expect(model.paths.some((p) => !p.still && p.move[1] > 0.5)).toBe(true);
    expect(model.paths.some((p) => !p.still && p.move[1] < -0.5)).toBe(true);
  });
});

describe('paths left out for skating', () => {
  it('are none of the synthesiser\'s walk, whose every step skates alike', () => {
    expect(material('walking-turns').model.sliding).toHaveLength(0);
  });
});
