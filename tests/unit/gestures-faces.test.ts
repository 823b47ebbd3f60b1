/**
 * The frontal-face detector (docs/gestures.md §2) on the shared photos. How many frontal faces
 * each photo holds comes from the data's manifest, not from the detector; where the manifest
 * says more (a small face, two people side by side) the boxes are checked against it too.
 */
import { existsSync, readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { decodeImage } from '../../src/cli/imageFile';
import { loadFaceCascade, suppressNested, type FaceBox } from '../../src/gestures/faces';
import { GesturePipeline } from '../../src/gestures/pipeline';
import type { CascadeClassifier, GesturesCv as Cv } from '../../src/gestures/opencvGestures';
import { loadOpencvNode, readFaceCascade } from '../../src/node/gesturesNode';
import { dataPath } from '../dataDir';

/** From the manifest's images table: the file and its frontal faces. */
const MANIFEST_FACES: { file: string; faces: number; note: string }[] = [
  { file: 'obama.jpg', faces: 1, note: 'frontal face (official portrait)' },
  { file: 'two_people.jpg', faces: 2, note: 'two frontal faces' },
  { file: 'alex_lacamoire1.jpg', faces: 1, note: 'single frontal face, plain grey background' },
  { file: 'messi5.jpg', faces: 1, note: 'small face' },
  { file: 'lena.jpg', faces: 1, note: 'frontal face' },
];

const HAS_IMAGES = existsSync(dataPath('images'));
if (!HAS_IMAGES) console.warn(`[tests] ${dataPath('images')} not found (set PP_DATA_DIR): the face detector tests on photos are skipped`);
const describeImages = HAS_IMAGES ? describe : describe.skip;

describe('nested face boxes', () => {
  it('keeps the larger of two boxes that mostly overlap, and boxes apart', () => {
    const big: FaceBox = { x: 100, y: 100, width: 100, height: 100 };
    const inner: FaceBox = { x: 130, y: 150, width: 50, height: 50 };
    const apart: FaceBox = { x: 400, y: 100, width: 60, height: 60 };
    expect(suppressNested([inner, apart, big])).toEqual([big, apart]);
  });
});

describeImages('the face detector on the shared photos', () => {
  let cv: Cv;
  let cascade: CascadeClassifier;
  beforeAll(async () => {
    ({ cv } = await loadOpencvNode());
    cascade = loadFaceCascade(cv, readFaceCascade());
  }, 120_000);

  const read = (file: string) => decodeImage(file, new Uint8Array(readFileSync(dataPath('images', file))));

  /**
   * Faces as the pipeline finds them: the cascade, with candidates whose centre is not
   * skin-coloured dropped (the raw cascade also fires on a tie knot and on a shirt's folds).
   */
  const detect = (file: string) => {
    const img = read(file);
    const p = new GesturePipeline(cv, cascade, img.width, img.height, { detectEveryFrame: true });
    const frame = p.process(img.data);
    p.delete();
    return { ...frame, width: img.width, height: img.height };
  };

  for (const m of MANIFEST_FACES) {
    it(`finds ${m.faces} face${m.faces > 1 ? 's' : ''} in ${m.file} (${m.note})`, () => {
      const r = detect(m.file);
      console.log(`${m.file}: ${r.faces.map((b) => `[${[b.x, b.y, b.width, b.height].map(Math.round).join(', ')}]`).join(' ')}`);
      expect(r.faces).toHaveLength(m.faces);
      expect(r.face).toBe(r.faces[0]);
      for (const b of r.faces) {
        // Inside the photo, square-ish, and a face's size (not a speck, not the whole frame).
        expect(b.x).toBeGreaterThanOrEqual(0);
        expect(b.y).toBeGreaterThanOrEqual(0);
        expect(b.x + b.width).toBeLessThanOrEqual(r.width + 1);
        expect(b.y + b.height).toBeLessThanOrEqual(r.height + 1);
        expect(b.width / b.height).toBeCloseTo(1, 1);
        expect(b.height).toBeGreaterThan(0.05 * r.height);
        expect(b.height).toBeLessThan(0.8 * r.height);
      }
      if (m.file === 'messi5.jpg') expect(r.faces[0]!.height).toBeLessThan(0.15 * r.height);
      if (m.file === 'two_people.jpg') {
        // Side by side: one face in each half of the photo, the larger one used.
        const centres = r.faces.map((b) => b.x + b.width / 2).sort((a, b) => a - b);
        expect(centres[0]!).toBeLessThan(r.width / 2);
        expect(centres[1]!).toBeGreaterThan(r.width / 2);
        expect(r.faces[0]!.width * r.faces[0]!.height).toBeGreaterThanOrEqual(r.faces[1]!.width * r.faces[1]!.height);
      }
    });
  }

  it('tracks the face in a search window on the next frame, where the full detection put it', () => {
    const img = read('lena.jpg');
    const p = new GesturePipeline(cv, cascade, img.width, img.height);
    const first = p.process(img.data);
    const second = p.process(img.data);
    p.delete();
    expect(first.tracked).toBe(false);
    expect(second.tracked).toBe(true);
    const a = first.face!;
    const b = second.face!;
    expect(Math.abs(a.x + a.width / 2 - (b.x + b.width / 2))).toBeLessThan(0.1 * a.width);
    expect(Math.abs(a.y + a.height / 2 - (b.y + b.height / 2))).toBeLessThan(0.1 * a.height);
    expect(b.width / a.width).toBeGreaterThan(0.8);
    expect(b.width / a.width).toBeLessThan(1.25);
  });
});
