/**
 * The gesture pipeline on rendered frames (docs/gestures.md §1–§6): the face found where the
 * painter put the head, the forearms found where it put them (its label mask is the ground
 * truth), Ψ of a horizontally flipped frame equal to the mirrored Ψ, label invariance through
 * real blobs, and a frame without a face.
 */
import { beforeAll, afterAll, describe, expect, it } from 'vitest';
import { GESTURE_STATE_LENGTH, gestureAntiSimilarity, gestureSimilarity, gestureState, mirrorGestureState, particleFeatures, scalesFromFace } from '../../src/gestures/particles';
import { loadFaceCascade, type FaceBox } from '../../src/gestures/faces';
import { Raster } from '../../src/gestures/paint';
import { mulberry32 } from '../../src/mocap/synth/noise';
import { GesturePipeline, type GestureFrame } from '../../src/gestures/pipeline';
import { headBox, LABEL_FACE, LABEL_LEFT_FOREARM, LABEL_RIGHT_FOREARM, renderBody, VITRUVIAN } from '../../src/gestures/vitruvian';
import type { Mat } from '../../src/camera/opencvTypes';
import type { CascadeClassifier, GesturesCv as Cv } from '../../src/gestures/opencvGestures';
import { loadOpencvNode, readFaceCascade } from '../../src/node/gesturesNode';
import { clutter, renderScene } from '../../bench/gestureScenes';

const W = 640;
const H = 480;
let cv: Cv;
let cascade: CascadeClassifier;
const pipelines: GesturePipeline[] = [];
function pipeline(options: ConstructorParameters<typeof GesturePipeline>[4] = {}): GesturePipeline {
  const p = new GesturePipeline(cv, cascade, W, H, { detectEveryFrame: true, ...options });
  pipelines.push(p);
  return p;
}

beforeAll(async () => {
  ({ cv } = await loadOpencvNode());
  cascade = loadFaceCascade(cv, readFaceCascade());
}, 120_000);
afterAll(() => {
  for (const p of pipelines) p.delete();
});

function iou(a: FaceBox, b: FaceBox): number {
  const w = Math.min(a.x + a.width, b.x + b.width) - Math.max(a.x, b.x);
  const h = Math.min(a.y + a.height, b.y + b.height) - Math.max(a.y, b.y);
  if (w <= 0 || h <= 0) return 0;
  return (w * h) / (a.width * a.height + b.width * b.height - w * h);
}

/** Centroid (y up) of the pixels the painter labelled `label`. */
function labelCentroid(labels: Uint8Array, label: number): [number, number] {
  let n = 0, sx = 0, sy = 0;
  for (let p = 0; p < labels.length; p++) {
    if (labels[p] !== label) continue;
    n++;
    sx += (p % W) + 0.5;
    sy += H - Math.floor(p / W) - 0.5;
  }
  return [sx / n, sy / n];
}

/** The frame flipped left to right. */
function flipped(rgba: Uint8ClampedArray): Uint8ClampedArray {
  const out = new Uint8ClampedArray(rgba.length);
  for (let y = 0; y < H; y++) {
    for (let x = 0; x < W; x++) {
      const p = (y * W + x) * 4;
      const q = (y * W + (W - 1 - x)) * 4;
      for (let c = 0; c < 4; c++) out[q + c] = rgba[p + c]!;
    }
  }
  return out;
}

const mirrorBox = (b: FaceBox): FaceBox => ({ ...b, x: W - b.x - b.width });

describe('the gesture pipeline on the Vitruvian model', () => {
  // Semaphore R: the signaller's right arm out to the observer's left, the left arm out to the right.
  const raster = new Raster(W, H, true);
  raster.fill([190, 195, 200]);
  const placement = { x: W / 2, y: 250, head: 60, right: 180, left: 0 } as const;
  renderBody(raster, VITRUVIAN, placement);

  it('finds the face where the head was painted and the forearms where they were painted', () => {
    const frame = pipeline().process(raster.rgba);
    expect(frame.status, frame.message).toBe('ok');
    expect(iou(frame.face!, headBox(VITRUVIAN, placement))).toBeGreaterThan(0.5);
    const truth = [labelCentroid(raster.labels!, LABEL_RIGHT_FOREARM), labelCentroid(raster.labels!, LABEL_LEFT_FOREARM)];
    const found = frame.blobs.map((b) => [b.moments.cx, b.moments.cy] as [number, number]).sort((a, b) => a[0] - b[0]);
    expect(found).toHaveLength(2);
    for (let k = 0; k < 2; k++) {
      expect(Math.hypot(found[k]![0] - truth[k]![0], found[k]![1] - truth[k]![1])).toBeLessThan(3);
    }
    // Both forearms horizontal: their major axes along x.
    for (const b of frame.blobs) expect(Math.abs(Math.sin(b.moments.theta))).toBeLessThan(0.05);
    expect(frame.psi).toHaveLength(GESTURE_STATE_LENGTH);
  });

  it('gives the same Ψ whichever blob is called 1 (to 1e-12)', () => {
    const frame = pipeline().process(raster.rgba);
    const [b1, b2] = frame.blobs as [GestureFrame['blobs'][0], GestureFrame['blobs'][0]];
    const [fx, fy] = frame.faceCentre!;
    const s = scalesFromFace(frame.face!.width);
    const a = gestureState(particleFeatures(b1.moments, b2.moments, fx, fy), s);
    const b = gestureState(particleFeatures(b2.moments, b1.moments, fx, fy), s);
    for (let i = 0; i < GESTURE_STATE_LENGTH; i++) expect(Math.abs(a[i]! - b[i]!)).toBeLessThanOrEqual(1e-12);
  });

  it('waits for a face when there is none, and says so', () => {
    const empty = new Raster(W, H);
    clutter(empty, mulberry32(3));
    const frame = pipeline().process(empty.rgba);
    expect(frame.status).toBe('no-face');
    expect(frame.message).toMatch(/no face/);
    expect(frame.psi).toBeNull();
    expect(frame.blobs).toEqual([]);
  });
});

describe('the mirror through the pipeline', () => {
  // Asymmetric letters on the second body model over clutter, with noise: the flip is exact.
  for (const symbol of ['H', 'Q', 'V'] as const) {
    it(`Ψ of the flipped frame equals the mirrored Ψ to 1e-9 (${symbol}), for both skin models`, () => {
      const scene = renderScene({ symbol, head: 56, offsetX: 0.4, offsetY: -0.3, noise: 6, tone: 1, seed: 11 }, W, H);
      for (const method of ['gaussian', 'backprojection'] as const) {
        const p = pipeline({ skin: { method } });
        const direct = p.process(scene.raster.rgba);
        expect(direct.status, direct.message).toBe('ok');
        const flip = p.process(flipped(scene.raster.rgba), mirrorBox(direct.face!));
        expect(flip.status, flip.message).toBe('ok');
        const expected = mirrorGestureState(direct.psi!);
        for (let i = 0; i < GESTURE_STATE_LENGTH; i++) expect(Math.abs(flip.psi![i]! - expected[i]!)).toBeLessThanOrEqual(1e-9);
        // Z*(A, mirror A) = 1, while the pose itself is not symmetric (Z < 1).
        expect(gestureAntiSimilarity(direct.psi!, flip.psi!)).toBeCloseTo(1, 9);
        expect(gestureSimilarity(direct.psi!, flip.psi!)).toBeLessThan(0.99);
      }
    });
  }
});

describe('skin segmentation against the painter’s labels', () => {
  it('both models find the forearms and the face and little of the clutter', () => {
    const rows: string[] = [];
    for (const tone of [0, 1]) {
      const scene = renderScene({ symbol: 'U', head: 56, offsetX: 0, offsetY: 0, noise: 6, tone, seed: 21 + tone }, W, H);
      for (const method of ['gaussian', 'backprojection'] as const) {
        const p = pipeline({ skin: { method } });
        const frame = p.process(scene.raster.rgba);
        expect(frame.status, frame.message).toBe('ok');
        const mask = p.skin.mask.data as Uint8Array;
        const labels = scene.raster.labels!;
        let arm = 0, armHit = 0, face = 0, faceHit = 0, bg = 0, bgHit = 0;
        for (let i = 0; i < mask.length; i++) {
          const l = labels[i]!;
          const hit = mask[i]! > 0;
          if (l === LABEL_RIGHT_FOREARM || l === LABEL_LEFT_FOREARM) { arm++; if (hit) armHit++; }
          else if (l === LABEL_FACE) { face++; if (hit) faceHit++; }
          else if (l === 0) { bg++; if (hit) bgHit++; }
        }
        rows.push(`${method} tone ${tone}: forearms ${(armHit / arm).toFixed(3)}, face ${(faceHit / face).toFixed(3)}, background ${(bgHit / bg).toFixed(4)}`);
        expect(armHit / arm).toBeGreaterThan(0.85);
        expect(bgHit / bg).toBeLessThan(0.02);
      }
    }
    console.log(rows.join('\n'));
  });

  it('the Gaussian is learnt from the face: its mean is the face tone’s chroma', () => {
    const raster = new Raster(W, H);
    raster.fill([60, 90, 60]);
    renderBody(raster, VITRUVIAN, { x: W / 2, y: 250, head: 60, right: 270, left: 270 });
    const p = pipeline();
    p.process(raster.rgba);
    const g = p.skin.model!;
    // (222, 170, 135): hue 24.1°, saturation 0.392 → (s cos 2πh, s sin 2πh).
    const [r, gr, b] = VITRUVIAN.colours.face;
    const s = (r - b) / r;
    const h = ((gr - b) / (r - b)) / 6;
    expect(g.mean[0]).toBeCloseTo(s * Math.cos(2 * Math.PI * h), 1);
    expect(g.mean[1]).toBeCloseTo(s * Math.sin(2 * Math.PI * h), 1);
  });
});

describe('moments of real blobs', () => {
  it('a blob’s moments agree with opencv’s own cv.moments', () => {
    const raster = new Raster(W, H);
    raster.fill([190, 195, 200]);
    renderBody(raster, VITRUVIAN, { x: W / 2, y: 250, head: 60, right: 135, left: 315 });
    const p = pipeline();
    const frame = p.process(raster.rgba);
    expect(frame.status, frame.message).toBe('ok');
    // opencv.js's own labelling and moments, as the oracle (beyond the pipeline's slice).
    const oracle = cv as unknown as Cv & {
      matFromArray(rows: number, cols: number, type: number, values: number[]): Mat;
      connectedComponents(image: Mat, labels: Mat, connectivity: number, labelType: number): number;
      moments(image: Mat, binary: boolean): { m00: number; m10: number; m01: number; mu20: number; mu02: number; mu11: number };
    };
    const cleaned = oracle.matFromArray(H, W, cv.CV_8UC1, Array.from(p.blobFinder.cleaned));
    const labels = new cv.Mat();
    oracle.connectedComponents(cleaned, labels, 8, cv.CV_32S);
    const lab = labels.data32S as Int32Array;
    for (const blob of frame.blobs) {
      // A forearm is convex: the pixel under its centroid belongs to it.
      const at = lab[Math.floor(H - blob.moments.cy) * W + Math.floor(blob.moments.cx)]!;
      expect(at).toBeGreaterThan(0);
      const one = new cv.Mat(H, W, cv.CV_8UC1, new cv.Scalar(0));
      for (let i = 0; i < lab.length; i++) if (lab[i] === at) (one.data as Uint8Array)[i] = 1;
      const m = oracle.moments(one, true);
      one.delete();
      // opencv puts pixel (col, row) at integer coordinates, rows down; here pixel centres, y up.
      expect(blob.moments.m00).toBe(m.m00);
      expect(blob.moments.cx).toBeCloseTo(m.m10 / m.m00 + 0.5, 9);
      expect(blob.moments.cy).toBeCloseTo(H - 0.5 - m.m01 / m.m00, 9);
      expect(blob.moments.mu20).toBeCloseTo(m.mu20 / m.m00, 6);
      expect(blob.moments.mu02).toBeCloseTo(m.mu02 / m.m00, 6);
      // The flipped y axis changes the sign of μ11.
      expect(blob.moments.mu11).toBeCloseTo(-m.mu11 / m.m00, 6);
    }
    labels.delete();
    cleaned.delete();
  });
});
