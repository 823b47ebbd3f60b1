/**
 * Frontal faces with opencv's Haar cascade (docs/gestures.md §2). A full detection runs on a
 * reduced copy of the frame, scaled so that the smallest face sought just fills the cascade's
 * 24-pixel window; between full detections the face is tracked in a search window around its
 * last box, resampled so the face is small there too. The larger of several faces is used.
 */
import type { GestureMat, CascadeClassifier, RectVector, GesturesCv as Cv } from './opencvGestures';

/** A face box in pixels of the frame, top-left origin, rows down (opencv's convention). */
export interface FaceBox {
  x: number;
  y: number;
  width: number;
  height: number;
}

export interface FaceDetectorOptions {
  /** The smallest face sought, as a fraction of the frame's height. */
  minFace: number;
  /** The largest face sought, as a fraction of the frame's height. */
  maxFace: number;
  /** Scale step between the cascade's window sizes. */
  scaleFactor: number;
  /** Overlapping raw detections needed to accept a face (opencv's minNeighbors). */
  minNeighbors: number;
  /** Frames between full detections while a face is tracked (1: detect every frame). */
  redetectEvery: number;
  /** The tracked face is resampled to about this many pixels in its search window. */
  trackFaceSize: number;
  /** The search window spans this many face sizes around the last box's centre. */
  searchSpan: number;
}

export const FACE_DEFAULTS: FaceDetectorOptions = {
  minFace: 0.05,
  maxFace: 0.9,
  scaleFactor: 1.1,
  minNeighbors: 4,
  redetectEvery: 10,
  trackFaceSize: 36,
  searchSpan: 2.2,
};

/** The cascade's window: a face must be at least this many pixels where it is searched. */
const CASCADE_WINDOW = 24;

export interface FaceReading {
  /** Every face of the last full detection (or the tracked one), largest first. */
  faces: FaceBox[];
  /** The face used: the largest; null when there is none. */
  face: FaceBox | null;
  /** True when this frame's face came from the search window rather than a full detection. */
  tracked: boolean;
}

const CASCADE_FILE = 'haarcascade_frontalface_default.xml';

/**
 * A CascadeClassifier from the cascade's bytes, written into opencv's virtual file system
 * (the file is written once per module instance and reused; one that does not load is removed).
 */
export function loadFaceCascade(cv: Cv, xml: Uint8Array): CascadeClassifier {
  let exists: boolean;
  try {
    exists = !!cv.FS.analyzePath(`/${CASCADE_FILE}`).exists;
  } catch {
    exists = false;
  }
  if (!exists) cv.FS_createDataFile('/', CASCADE_FILE, xml, true, false, false);
  const classifier = new cv.CascadeClassifier();
  let loaded: boolean;
  try {
    loaded = classifier.load(CASCADE_FILE);
  } catch {
    // opencv.js throws a C++ exception (a bare number) on XML it cannot parse.
    loaded = false;
  }
  if (!loaded) {
    classifier.delete();
    // A bad file must not stay in the way of a good one loaded later.
    try { cv.FS.unlink(`/${CASCADE_FILE}`); } catch { /* not written, or already gone */ }
    throw new Error('faces: the Haar cascade did not load (not a cascade XML file?)');
  }
  return classifier;
}

function area(b: FaceBox): number {
  return b.width * b.height;
}

/** Drops boxes that mostly lie inside a larger one (a face found twice, or a chin found as a face). */
export function suppressNested(boxes: FaceBox[]): FaceBox[] {
  const sorted = [...boxes].sort((a, b) => area(b) - area(a));
  const kept: FaceBox[] = [];
  for (const b of sorted) {
    const inside = kept.some((k) => {
      const w = Math.min(k.x + k.width, b.x + b.width) - Math.max(k.x, b.x);
      const h = Math.min(k.y + k.height, b.y + b.height) - Math.max(k.y, b.y);
      return w > 0 && h > 0 && (w * h) / area(b) > 0.4;
    });
    if (!inside) kept.push(b);
  }
  return kept;
}

export class FaceDetector {
  readonly options: FaceDetectorOptions;
  private readonly cv: Cv;
  private readonly classifier: CascadeClassifier;
  private readonly small: GestureMat;
  private readonly rects: RectVector;
  private last: FaceBox | null = null;
  private lastFaces: FaceBox[] = [];
  private sinceDetection = 0;

  constructor(cv: Cv, classifier: CascadeClassifier, options: Partial<FaceDetectorOptions> = {}) {
    this.cv = cv;
    this.classifier = classifier;
    this.options = { ...FACE_DEFAULTS, ...options };
    this.small = new cv.Mat();
    this.rects = new cv.RectVector();
  }

  /** Forget the tracked face: the next frame runs a full detection. */
  reset(): void {
    this.last = null;
    this.lastFaces = [];
    this.sinceDetection = 0;
  }

  /**
   * A full detection on a grey frame (CV_8UC1 Mat). `accept` can veto candidates (the pipeline
   * drops boxes whose centre is not skin-coloured: clutter that looks like a face in grey).
   */
  detect(grey: GestureMat, accept?: (b: FaceBox) => boolean): FaceReading {
    const o = this.options;
    const height = grey.rows as number;
    const width = grey.cols as number;
    const minPx = Math.max(CASCADE_WINDOW, o.minFace * height);
    const scale = Math.min(1, (CASCADE_WINDOW + 2) / minPx);
    const faces = this.run(grey, 0, 0, width, height, scale, minPx, o.maxFace * height, accept);
    this.lastFaces = faces;
    this.last = faces[0] ?? null;
    this.sinceDetection = 0;
    return { faces, face: this.last, tracked: false };
  }

  /**
   * Per frame: a full detection every `redetectEvery` frames or when the face was lost, else
   * a search around the last face at sizes within 0.75–1.33 of it.
   */
  track(grey: GestureMat, accept?: (b: FaceBox) => boolean): FaceReading {
    const o = this.options;
    if (!this.last || this.sinceDetection + 1 >= o.redetectEvery) return this.detect(grey, accept);
    this.sinceDetection++;
    const b = this.last;
    const size = Math.max(b.width, b.height);
    const span = size * o.searchSpan;
    const cx = b.x + b.width / 2;
    const cy = b.y + b.height / 2;
    const x0 = Math.max(0, Math.floor(cx - span / 2));
    const y0 = Math.max(0, Math.floor(cy - span / 2));
    const x1 = Math.min(grey.cols as number, Math.ceil(cx + span / 2));
    const y1 = Math.min(grey.rows as number, Math.ceil(cy + span / 2));
    const scale = Math.min(1, o.trackFaceSize / size);
    const found = x1 - x0 > CASCADE_WINDOW && y1 - y0 > CASCADE_WINDOW
      ? this.run(grey, x0, y0, x1 - x0, y1 - y0, scale, size * 0.75, size * 1.33, accept)
      : [];
    if (found.length === 0) return this.detect(grey, accept);
    this.last = found[0]!;
    // The other faces of the last full detection are still reported, the tracked one in place of its old box.
    this.lastFaces = [this.last, ...this.lastFaces.slice(1)];
    return { faces: this.lastFaces, face: this.last, tracked: true };
  }

  /**
   * Runs the cascade on a region resampled by `scale`; boxes come back in frame pixels, vetoed
   * ones dropped before nested ones (a vetoed large box must not hide the face inside it),
   * largest first.
   */
  private run(grey: GestureMat, x0: number, y0: number, w: number, h: number, scale: number, minPx: number, maxPx: number, accept?: (b: FaceBox) => boolean): FaceBox[] {
    const cv = this.cv;
    const roi = grey.roi(new cv.Rect(x0, y0, w, h));
    const sw = Math.max(1, Math.round(w * scale));
    const sh = Math.max(1, Math.round(h * scale));
    try {
      if (scale < 1) cv.resize(roi, this.small, new cv.Size(sw, sh), 0, 0, cv.INTER_AREA);
      else roi.copyTo(this.small);
      const min = Math.max(CASCADE_WINDOW, Math.floor(minPx * scale));
      const max = Math.max(min + 1, Math.ceil(maxPx * scale));
      this.classifier.detectMultiScale(this.small, this.rects, this.options.scaleFactor, this.options.minNeighbors, 0, new cv.Size(min, min), new cv.Size(max, max));
      const boxes: FaceBox[] = [];
      const sx = w / sw;
      const sy = h / sh;
      for (let i = 0; i < this.rects.size(); i++) {
        const r = this.rects.get(i);
        boxes.push({ x: x0 + r.x * sx, y: y0 + r.y * sy, width: r.width * sx, height: r.height * sy });
      }
      return suppressNested(accept ? boxes.filter(accept) : boxes);
    } finally {
      roi.delete();
    }
  }

  delete(): void {
    this.small.delete();
    this.rects.delete();
  }
}
