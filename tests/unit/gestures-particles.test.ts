/**
 * The moment particles and the pose state Ψ of docs/conventions.md §7 and docs/gestures.md
 * §4–§6, on numbers alone: the moments of shapes whose moments are known in closed form, label
 * invariance, the mirror, and the similarities' identities.
 */
import { describe, expect, it } from 'vitest';
import {
  blobEllipse,
  blobMoments,
  gestureAntiSimilarity,
  gestureSimilarity,
  gestureState,
  GESTURE_STATE_LENGTH,
  mirrorFeatures,
  mirrorGestureState,
  momentsFromCovariance,
  scalesFromFace,
  shiftSums,
  swapBlobLabels,
  type BlobSums,
  type ParticleFeatures,
} from '../../src/gestures/particles';
import { mulberry32 } from '../../src/mocap/synth/noise';

/** Sums of a rasterised filled ellipse (pixel centres inside), y up. */
function ellipseSums(cx: number, cy: number, A: number, B: number, theta: number): BlobSums {
  const s: BlobSums = { m00: 0, m10: 0, m01: 0, m20: 0, m11: 0, m02: 0 };
  const c = Math.cos(theta);
  const n = Math.sin(theta);
  const r = Math.ceil(Math.max(A, B)) + 1;
  for (let y = Math.floor(cy - r); y <= cy + r; y++) {
    for (let x = Math.floor(cx - r); x <= cx + r; x++) {
      const px = x + 0.5;
      const py = y + 0.5;
      const u = (px - cx) * c + (py - cy) * n;
      const v = -(px - cx) * n + (py - cy) * c;
      if ((u * u) / (A * A) + (v * v) / (B * B) > 1) continue;
      s.m00++;
      s.m10 += px;
      s.m01 += py;
      s.m20 += px * px;
      s.m11 += px * py;
      s.m02 += py * py;
    }
  }
  return s;
}

function randomFeatures(random: () => number, size = 100): ParticleFeatures {
  const v = (k: number): [number, number] => [(random() - 0.5) * k, (random() - 0.5) * k];
  return { c1: v(size * size * 0.1), c2: v(size * size * 0.1), alpha: v(size * 6), eta: v(size * 6) };
}

const FACE = 100;
const SCALES = scalesFromFace(FACE);

describe('one particle', () => {
  it('a filled ellipse of semi-axes A, B at angle θ has λ± = A²/4, B²/4 and orientation θ', () => {
    for (const [A, B, theta] of [[60, 15, 0.4], [40, 25, -1.1], [80, 10, Math.PI / 2 - 0.05]] as const) {
      const m = blobMoments(ellipseSums(300.3, 211.7, A, B, theta));
      // Counting pixel centres moves a thin tilted ellipse's centroid by a fraction of a pixel.
      expect(Math.abs(m.cx - 300.3)).toBeLessThan(0.3);
      expect(Math.abs(m.cy - 211.7)).toBeLessThan(0.3);
      expect(m.lambdaPlus / ((A * A) / 4)).toBeCloseTo(1, 2);
      expect(m.lambdaMinus / ((B * B) / 4)).toBeCloseTo(1, 1);
      const dTheta = Math.abs(((m.theta - theta + Math.PI / 2) % Math.PI + Math.PI) % Math.PI - Math.PI / 2);
      expect(dTheta).toBeLessThan(0.01);
      // c⃗ = (Δλ/2)(cos 2θ, sin 2θ).
      const half = (m.lambdaPlus - m.lambdaMinus) / 2;
      expect(m.cx2).toBeCloseTo(half * Math.cos(2 * m.theta), 6);
      expect(m.cy2).toBeCloseTo(half * Math.sin(2 * m.theta), 6);
      const e = blobEllipse(m);
      expect(e.major / A).toBeCloseTo(1, 2);
      expect(e.minor / B).toBeCloseTo(1, 1);
    }
  });

  it('sums about a nearby origin, moved to the frame origin, give the same moments', () => {
    const direct = ellipseSums(400, 300, 50, 12, 0.7);
    const local = ellipseSums(400 - 350, 300 - 260, 50, 12, 0.7);
    const moved = blobMoments(shiftSums(local, 350, 260));
    const m = blobMoments(direct);
    for (const k of ['cx', 'cy', 'mu20', 'mu11', 'mu02', 'theta'] as const) expect(moved[k]).toBeCloseTo(m[k], 8);
  });

  it('a round blob has no orientation: c⃗ = 0 and ζ̂ = (1, 0, 0)', () => {
    const m = momentsFromCovariance(100, 0, 0, 30, 0, 30);
    expect([m.cx2, m.cy2]).toEqual([0, 0]);
    const psi = gestureState({ c1: [0, 0], c2: [0, 0], alpha: [150, 0], eta: [0, -200] }, SCALES);
    expect(psi[6]).toBe(2); // ζ₊'s first component: 1 + 1
  });

  it('refuses a blob without mass', () => {
    expect(() => blobMoments({ m00: 0, m10: 0, m01: 0, m20: 0, m11: 0, m02: 0 })).toThrow(/positive mass/);
  });
});

describe('the pose state Ψ', () => {
  const random = mulberry32(7);
  const samples = Array.from({ length: 200 }, () => randomFeatures(random, FACE));

  it('has 15 numbers, with û and ν̃ unit vectors', () => {
    for (const f of samples) {
      const psi = gestureState(f, SCALES);
      expect(psi.length).toBe(GESTURE_STATE_LENGTH);
      expect(Math.hypot(psi[0]!, psi[1]!, psi[2]!)).toBeCloseTo(1, 12);
      expect(Math.hypot(psi[3]!, psi[4]!, psi[5]!)).toBeCloseTo(1, 12);
    }
  });

  it('does not change when the blob labels are swapped (to 1e-12)', () => {
    let largest = 0;
    for (const f of samples) {
      const a = gestureState(f, SCALES);
      const b = gestureState(swapBlobLabels(f), SCALES);
      for (let i = 0; i < GESTURE_STATE_LENGTH; i++) largest = Math.max(largest, Math.abs(a[i]! - b[i]!));
    }
    expect(largest).toBeLessThanOrEqual(1e-12);
  });

  it('the raw features do depend on the labels (the invariance is Ψ’s, not the input’s)', () => {
    const f = samples[0]!;
    const s = swapBlobLabels(f);
    expect(s.alpha).toEqual([-f.alpha[0], -f.alpha[1]]);
    expect(s.c1).toEqual(f.c2);
  });

  it('the mirror of Ψ is the Ψ of the mirrored features', () => {
    for (const f of samples) {
      const viaState = mirrorGestureState(gestureState(f, SCALES));
      const viaFeatures = gestureState(mirrorFeatures(f), SCALES);
      for (let i = 0; i < GESTURE_STATE_LENGTH; i++) expect(viaState[i]).toBeCloseTo(viaFeatures[i]!, 12);
    }
  });

  it('Z_AA = 1, Z*(A, mirror A) = 1, Z and Z* are symmetric', () => {
    for (let k = 0; k + 1 < samples.length; k += 2) {
      const a = gestureState(samples[k]!, SCALES);
      const b = gestureState(samples[k + 1]!, SCALES);
      const aStar = gestureState(mirrorFeatures(samples[k]!), SCALES);
      expect(gestureSimilarity(a, a)).toBeCloseTo(1, 12);
      expect(gestureAntiSimilarity(a, aStar)).toBeCloseTo(1, 12);
      expect(gestureSimilarity(a, b)).toBeCloseTo(gestureSimilarity(b, a), 14);
      expect(gestureAntiSimilarity(a, b)).toBeCloseTo(gestureAntiSimilarity(b, a), 12);
    }
  });

  it('a left–right symmetric pose is its own mirror image (Z* = Z = 1 with itself)', () => {
    // Arms held symmetrically about the face's vertical: r₂ = mirror of r₁, c⃗₂ = mirror of c⃗₁.
    const f: ParticleFeatures = { c1: [-300, 420], c2: [-300, -420], alpha: [180, 0], eta: [0, -60] };
    const psi = gestureState(f, SCALES);
    expect(gestureAntiSimilarity(psi, psi)).toBeCloseTo(1, 12);
  });

  it('does not change with the distance to the camera: features and face scaled together', () => {
    for (const f of samples.slice(0, 20)) {
      const k = 0.37;
      const near: ParticleFeatures = {
        c1: [f.c1[0] * k * k, f.c1[1] * k * k],
        c2: [f.c2[0] * k * k, f.c2[1] * k * k],
        alpha: [f.alpha[0] * k, f.alpha[1] * k],
        eta: [f.eta[0] * k, f.eta[1] * k],
      };
      const a = gestureState(f, SCALES);
      const b = gestureState(near, scalesFromFace(FACE * k));
      for (let i = 0; i < GESTURE_STATE_LENGTH; i++) expect(b[i]).toBeCloseTo(a[i]!, 12);
    }
  });

  it('tells different poses apart: arms up and arms down are far (Z well below 1)', () => {
    const up: ParticleFeatures = { c1: [-500, 600], c2: [-500, -600], alpha: [200, 0], eta: [0, 150] };
    const down: ParticleFeatures = { c1: [-500, 600], c2: [-500, -600], alpha: [120, 0], eta: [0, -250] };
    expect(gestureSimilarity(gestureState(up, SCALES), gestureState(down, SCALES))).toBeLessThan(0.9);
  });
});
