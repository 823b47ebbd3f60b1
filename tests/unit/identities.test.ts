/**
 * The identities of docs/conventions.md §4.1 on real CMU trials.
 */
import { expect, it } from 'vitest';
import { parseAsf } from '../../src/mocap/asf';
import { parseAmc } from '../../src/mocap/amc';
import { clipFromAmc } from '../../src/mocap/clip';
import { bodyState, mirrorState, selectFrames, type BodyState } from '../../src/mocap/state';
import { mirrorClip, moveClipOnFloor } from '../../src/mocap/transform';
import { jointPositions } from '../../src/mocap/kinematics';
import { distanceTileReference } from '../../src/similarity/reference';
import type { Clip } from '../../src/mocap/types';
import { describeData, readData } from '../dataDir';

function loadClip(asf: string, amc: string): Clip {
  const sk = parseAsf(readData('cmu', 'asf', asf), asf);
  return clipFromAmc(sk, parseAmc(readData('cmu', 'amc', amc), sk, amc));
}

function matrices(s: BodyState): { D: Float64Array; Ds: Float64Array; n: number } {
  const n = s.nFrames;
  const D = new Float64Array(n * n);
  const Ds = new Float64Array(n * n);
  distanceTileReference(s.psi, mirrorState(s.psi, s.twin), s.weights, { i0: 0, i1: n, j0: 0, j1: n }, D, Ds);
  return { D, Ds, n };
}

function maxDiff(a: ArrayLike<number>, b: ArrayLike<number>): number {
  let m = 0;
  for (let k = 0; k < a.length; k++) m = Math.max(m, Math.abs(a[k]! - b[k]!));
  return m;
}

describeData('identities of D and D* on real trials (docs/conventions.md §4.1)', () => {
  const trials: Array<[string, string]> = [['07.asf', '07_03.amc'], ['135.asf', '135_04.amc'], ['01.asf', '01_01.amc']];
  it.each(trials)('%s + %s: D_aa = 0, D and D* symmetric', (asf, amc) => {
    const full = bodyState(loadClip(asf, amc));
    const s = selectFrames(full, 0, full.nFrames, Math.max(1, Math.floor(full.nFrames / 300)));
    const { D, Ds, n } = matrices(s);
    let diag = 0;
    let asym = 0;
    let asymStar = 0;
    let min = Infinity;
    for (let i = 0; i < n; i++) {
      diag = Math.max(diag, Math.abs(D[i * n + i]!));
      for (let j = i + 1; j < n; j++) {
        asym = Math.max(asym, Math.abs(D[i * n + j]! - D[j * n + i]!));
        asymStar = Math.max(asymStar, Math.abs(Ds[i * n + j]! - Ds[j * n + i]!));
        min = Math.min(min, D[i * n + j]!, Ds[i * n + j]!);
      }
    }
    expect(diag).toBeLessThan(1e-12);
    expect(asym).toBeLessThan(1e-12);
    expect(asymStar).toBeLessThan(1e-12);
    expect(min).toBeGreaterThanOrEqual(0);
  });

  it('turning the clip about the vertical axis or moving it on the floor changes nothing', () => {
    const clip = loadClip('07.asf', '07_03.amc');
    const a = bodyState(clip);
    for (const [yaw, dx, dz] of [[0.7, 0, 0], [Math.PI, 3, -2], [-2.5, 0.4, 10]] as const) {
      const moved = moveClipOnFloor(clip, yaw, dx / clip.metresPerUnit, dz / clip.metresPerUnit);
      const b = bodyState(moved);
      expect(maxDiff(a.psi, b.psi)).toBeLessThan(1e-12);
      // ...but the extrinsic tracks do move, and the figure moves with them
      expect(Math.abs(b.heading[0]! - a.heading[0]! - yaw) % (2 * Math.PI)).toBeLessThan(1e-9);
      const pa = jointPositions(clip, 50);
      const pb = jointPositions(moved, 50);
      expect(maxDiff(pa, pb)).toBeGreaterThan(0.1);
    }
  });

  it('mirroring a whole clip leaves Z and Z* unchanged, and W W = identity', () => {
    const clip = loadClip('135.asf', '135_04.amc');
    const s = bodyState(clip);
    const small = selectFrames(s, 0, s.nFrames, 6);
    const m = selectFrames(bodyState(mirrorClip(clip)), 0, s.nFrames, 6);
    // the mirrored clip's Ψ is W Ψ of the original
    expect(maxDiff(m.psi, mirrorState(small.psi, small.twin))).toBeLessThan(1e-12);
    expect(maxDiff(mirrorState(mirrorState(small.psi, small.twin), small.twin), small.psi)).toBe(0);
    const A = matrices(small);
    const B = matrices(m);
    expect(maxDiff(A.D, B.D)).toBeLessThan(1e-12);
    expect(maxDiff(A.Ds, B.Ds)).toBeLessThan(1e-12);
    // and the mirror is not trivial: the clip itself is not symmetric
    expect(maxDiff(small.psi, m.psi)).toBeGreaterThan(0.05);
  });

  it('D*_aa = 0 exactly for a symmetric pose, and only then', () => {
    const s = selectFrames(bodyState(loadClip('07.asf', '07_03.amc')), 0, 1);
    const J = s.joints.length;
    const W = mirrorState(s.psi, s.twin);
    const selfMirror = (psi: Float64Array) => {
      const d = new Float64Array(1);
      const ds = new Float64Array(1);
      distanceTileReference(psi, mirrorState(psi, s.twin), s.weights, { i0: 0, i1: 1, j0: 0, j1: 1 }, d, ds);
      return ds[0]!;
    };
    expect(selfMirror(s.psi)).toBeGreaterThan(1e-3); // a walking pose is asymmetric
    // Make it symmetric: axial joints lose y, z; right joints copy the mirrored left.
    const sym = Float64Array.from(s.psi);
    for (let k = 0; k < J; k++) {
      const t = s.twin[k]!;
      if (t === k) { sym[k * 4 + 2] = 0; sym[k * 4 + 3] = 0; }
      else if (s.side[k] === 'right') for (let c = 0; c < 4; c++) sym[k * 4 + c] = W[k * 4 + c]!;
    }
    for (let k = 0; k < J; k++) {
      const n = Math.hypot(sym[k * 4]!, sym[k * 4 + 1]!, sym[k * 4 + 2]!, sym[k * 4 + 3]!);
      for (let c = 0; c < 4; c++) sym[k * 4 + c]! /= n;
    }
    expect(selfMirror(sym)).toBeLessThan(1e-15);
  });
});

describeData('a chosen body model', () => {
  it('weights select what D measures, and a model must be closed under the mirror', () => {
    const clip = loadClip('07.asf', '07_03.amc');
    const legs = bodyState(clip, { joints: ['root', 'lfemur', 'rfemur', 'ltibia', 'rtibia'], weights: [0, 1, 1, 1, 1] });
    const arms = bodyState(clip, { joints: ['lhumerus', 'rhumerus', 'lradius', 'rradius'] });
    expect(legs.joints).toHaveLength(5);
    expect(Array.from(legs.weights)).toEqual([0, 0.25, 0.25, 0.25, 0.25]);
    expect(arms.twin[0]).toBe(1);
    const a = selectFrames(legs, 0, 200, 10);
    const b = selectFrames(arms, 0, 200, 10);
    const A = matrices(a);
    const B = matrices(b);
    // the legs' and arms' pictures differ, and the legs-only distance ignores the root
    expect(maxDiff(A.D, B.D)).toBeGreaterThan(1e-3);
    const noRoot = bodyState(clip, { joints: ['lfemur', 'rfemur', 'ltibia', 'rtibia'] });
    expect(maxDiff(A.D, matrices(selectFrames(noRoot, 0, 200, 10)).D)).toBeLessThan(1e-12);
    expect(() => bodyState(clip, { joints: ['root', 'lfemur'] })).toThrow(/mirror twin "rfemur" is not/);
  });
});
