import { createRequire } from 'node:module';
import { describe, expect, it } from 'vitest';
import { CvMasker, opencvReady } from '../../src/camera/cvMask';
import { backgroundImage, figureFrame, figureMask, performancePose, type FigurePose } from '../../src/camera/figure';
import { centroid, maskMoments } from '../../src/camera/grid';
import {
  backgroundNoise, bodyMask, differenceLuminance, growShrink, keepLargestComponent, medianBackground, otsuThreshold, thresholdMask, type MaskParams,
} from '../../src/camera/image';

const W = 320;
const H = 240;

function rng(seed: number) {
  let s = seed >>> 0 || 1;
  return () => {
    s ^= s << 13; s >>>= 0; s ^= s >>> 17; s ^= s << 5; s >>>= 0;
    return s / 4294967296;
  };
}

function sum(m: Uint8Array): number {
  let s = 0;
  for (let k = 0; k < m.length; k++) s += m[k] ? 1 : 0;
  return s;
}

describe('threshold (Otsu)', () => {
  it('splits a bimodal image between its modes', () => {
    const r = rng(3);
    const n = 10000;
    const grey = new Uint8Array(n);
    for (let k = 0; k < n; k++) grey[k] = k < 7000 ? 10 + Math.floor(r() * 20) : 150 + Math.floor(r() * 40);
    const t = otsuThreshold(grey);
    expect(t).toBeGreaterThanOrEqual(29);
    expect(t).toBeLessThan(150);
    const m = thresholdMask(grey, t, n, new Uint8Array(n));
    expect(sum(m)).toBe(3000);
  });

  it('returns 0 for a flat image (nothing to split)', () => {
    expect(otsuThreshold(new Uint8Array(100).fill(77))).toBe(0);
  });
});

describe('grow / shrink', () => {
  it('fills holes narrower than the number of steps and keeps a solid outline', () => {
    const w = 60, h = 60;
    const m = new Uint8Array(w * h);
    for (let y = 10; y < 50; y++) for (let x = 10; x < 50; x++) m[y * w + x] = 1;
    // A 3-pixel hole and a 1-pixel crack.
    for (let y = 20; y < 23; y++) for (let x = 20; x < 23; x++) m[y * w + x] = 0;
    for (let y = 30; y < 45; y++) m[y * w + 35] = 0;
    const before = m.slice();
    growShrink(m, w, h, 2);
    // The holes are gone and the square is exactly the square again.
    for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) expect(m[y * w + x]).toBe(x >= 10 && x < 50 && y >= 10 && y < 50 ? 1 : 0);
    // One step is not enough for the 3-pixel hole.
    const once = before.slice();
    growShrink(once, w, h, 1);
    expect(once[21 * w + 21]).toBe(0);
    expect(once[35 * w + 35]).toBe(1);
  });

  it('leaves a body touching the frame edge intact (outside pixels are ignored)', () => {
    const w = 40, h = 30;
    const m = new Uint8Array(w * h);
    for (let y = 0; y < h; y++) for (let x = 0; x < 12; x++) m[y * w + x] = 1;
    const before = m.slice();
    growShrink(m, w, h, 3);
    expect(Array.from(m)).toEqual(Array.from(before));
  });

  it('removes nothing larger than the steps and drops isolated specks only with keep-largest', () => {
    const w = 50, h = 50;
    const m = new Uint8Array(w * h);
    for (let y = 5; y < 30; y++) for (let x = 5; x < 30; x++) m[y * w + x] = 1;
    m[45 * w + 45] = 1;
    m[40 * w + 10] = 1; m[41 * w + 11] = 1; // two diagonal pixels: one 8-connected speck
    const area = keepLargestComponent(m, w, h);
    expect(area).toBe(625);
    expect(sum(m)).toBe(625);
    expect(m[45 * w + 45]).toBe(0);
  });

  it('joins diagonal neighbours into one component (8-connectivity)', () => {
    const w = 10, h = 10;
    const m = new Uint8Array(w * h);
    for (let k = 0; k < 8; k++) m[k * w + k] = 1;
    m[9 * w + 0] = 1; m[9 * w + 1] = 1;
    expect(keepLargestComponent(m, w, h)).toBe(8);
  });
});

describe('background model and body mask', () => {
  const bg = backgroundImage(W, H);
  const pose: FigurePose = { x: 150, top: 30, height: 160, armLeft: 20, armRight: -50 };

  it('the median of frames with a moving person is the empty background', () => {
    const frames = [0, 1, 2, 3, 4].map((k) => figureFrame({ ...pose, x: 40 + 60 * k }, W, H, bg, 0));
    const med = medianBackground(frames, W, H);
    expect(Array.from(med)).toEqual(Array.from(bg));
  });

  it('recovers the drawn figure: the closed truth to 1 %, its centroid within a pixel', () => {
    const truth = figureMask(pose, W, H);
    // Grow/shrink closes gaps narrower than about 2n pixels (between the legs, at the armpits).
    const closed = growShrink(truth.slice(), W, H, 2);
    const tm = maskMoments(closed, W, H);
    const frame = figureFrame(pose, W, H, bg, 4, 9);
    const noisyBg = medianBackground([1, 2, 3, 4, 5].map((s) => figureFrame(null, W, H, bg, 4, s)), W, H);
    const { mask, threshold } = bodyMask(frame, noisyBg, W, H, { threshold: null, floor: 12, grow: 2, keepLargest: true });
    expect(threshold).toBeGreaterThanOrEqual(12);
    const mm = maskMoments(mask, W, H);
    expect(Math.abs(mm.area / tm.area - 1)).toBeLessThan(0.01);
    expect(Math.abs(mm.area / sum(truth) - 1)).toBeLessThan(0.08);
    const a = centroid(mm), b = centroid(tm);
    expect(Math.hypot(a.x - b.x, a.y - b.y)).toBeLessThan(1);
  });

  it('Otsu alone (no floor) separates the figure from sensor noise', () => {
    const frame = figureFrame(pose, W, H, bg, 4, 9);
    const { mask, threshold } = bodyMask(frame, bg, W, H, { threshold: null, floor: 0, grow: 0, keepLargest: false });
    // Noise is at most 4 per channel; the figure differs by far more.
    expect(threshold).toBeGreaterThanOrEqual(3);
    expect(threshold).toBeLessThan(60);
    expect(Math.abs(sum(mask) / sum(figureMask(pose, W, H)) - 1)).toBeLessThan(0.01);
  });

  it('an empty scene gives an empty mask thanks to the noise floor', () => {
    const frame = figureFrame(null, W, H, bg, 4, 42);
    const { mask } = bodyMask(frame, bg, W, H, { threshold: null, floor: 12, grow: 2, keepLargest: false });
    expect(sum(mask)).toBe(0);
  });

  it('measures the empty scene\'s noise and sets the automatic floor above it', () => {
    const frames = [1, 2, 3, 4, 5, 6, 7].map((s) => figureFrame(null, W, H, bg, 4, s));
    const med = medianBackground(frames, W, H);
    const { noise, floor } = backgroundNoise(frames, med, W, H);
    // ±4 per channel: luminance differences of a few levels.
    expect(noise).toBeGreaterThanOrEqual(2);
    expect(noise).toBeLessThanOrEqual(8);
    expect(floor).toBeGreaterThan(noise * 2);
    // A person in one of the frames shows as noise far above the sensor's.
    const withPerson = [...frames.slice(0, 6), figureFrame(pose, W, H, bg, 4, 8)];
    expect(backgroundNoise(withPerson, medianBackground(withPerson, W, H), W, H).noise).toBeGreaterThan(40);
  });

  it('rejects frames of the wrong size', () => {
    expect(() => differenceLuminance(new Uint8Array(10), bg, W, H, new Uint8Array(W * H))).toThrow(/frame: 10 bytes/);
  });
});

describe('opencv.js pipeline equals the TypeScript one', () => {
  it('gives the same mask and threshold bit for bit', async () => {
    const require = createRequire(import.meta.url);
    const { cv } = await opencvReady(require('@techstark/opencv-js'));
    const bg = backgroundImage(W, H);
    const perf = { width: W, height: H, fps: 30, emptyFrames: 0, symmetricFrames: 30, oneArmFrames: 30 };
    const masker = new CvMasker(cv, W, H);
    const noisyBg = medianBackground([1, 2, 3].map((s) => figureFrame(null, W, H, bg, 3, s)), W, H);
    masker.setBackground(noisyBg);
    const settings: MaskParams[] = [
      { threshold: null, floor: 10, grow: 2, keepLargest: true },
      { threshold: null, floor: 60, grow: 0, keepLargest: false },
      { threshold: 25, floor: 10, grow: 3, keepLargest: false },
      { threshold: 8, floor: 10, grow: 1, keepLargest: true },
    ];
    for (const [k, frameIndex] of [5, 33, 47, 58].entries()) {
      const p = performancePose(perf, frameIndex)!;
      const frame = figureFrame(p, W, H, bg, 5, frameIndex);
      // Clutter: a separate blob, so keep-largest has something to drop.
      for (let y = 200; y < 215; y++) for (let x = 20; x < 40; x++) frame[(y * W + x) * 4] = 0;
      const params = settings[k]!;
      const ts = bodyMask(frame, noisyBg, W, H, params);
      const ocv = masker.process(frame, params);
      expect(ocv.threshold).toBe(ts.threshold);
      let diff = 0;
      for (let q = 0; q < W * H; q++) if ((ocv.mask[q] ? 1 : 0) !== ts.mask[q]) diff++;
      expect(diff).toBe(0);
      expect(sum(ts.mask)).toBeGreaterThan(1000);
    }
    masker.delete();
  });
});
