/**
 * The body-mask pipeline (docs/camera.md §1) on opencv.js, for the vision worker. No DOM: the
 * opencv module is passed in (the worker loads it lazily; Node tests load the same package).
 * It must give the same mask as src/camera/image.ts's bodyMask, bit for bit (tested).
 *
 * Mats are allocated once per frame size and reused: allocating 640×480 Mats per frame costs
 * more than the image operations themselves.
 */
import type { MaskParams } from './image';
import type { Mat, OpenCv, OpenCvLoading, Point, Scalar } from './opencvTypes';

export interface CvMaskResult {
  /** 0/255 per pixel; a view into a reused Mat: copy it before the next call. */
  mask: Uint8Array;
  threshold: number;
}

export class CvMasker {
  readonly width: number;
  readonly height: number;
  private readonly cv: OpenCv;
  private readonly frame: Mat;
  private readonly background: Mat;
  private readonly diff: Mat;
  private readonly grey: Mat;
  private readonly mask: Mat;
  private readonly labels: Mat;
  private readonly stats: Mat;
  private readonly centroids: Mat;
  private readonly kernel: Mat;
  private readonly anchor: Point;
  private readonly borderValue: Scalar;
  private hasBackground = false;

  constructor(cv: OpenCv, width: number, height: number) {
    this.cv = cv;
    this.width = width;
    this.height = height;
    this.frame = new cv.Mat(height, width, cv.CV_8UC4);
    this.background = new cv.Mat(height, width, cv.CV_8UC4);
    this.diff = new cv.Mat(height, width, cv.CV_8UC4);
    this.grey = new cv.Mat(height, width, cv.CV_8UC1);
    this.mask = new cv.Mat(height, width, cv.CV_8UC1);
    this.labels = new cv.Mat();
    this.stats = new cv.Mat();
    this.centroids = new cv.Mat();
    this.kernel = cv.Mat.ones(3, 3, cv.CV_8U);
    this.anchor = new cv.Point(-1, -1);
    // OpenCV's default morphology border ignores pixels outside the image (as image.ts does).
    this.borderValue = cv.morphologyDefaultBorderValue();
  }

  setBackground(rgba: ArrayLike<number>): void {
    this.check(rgba);
    this.background.data.set(rgba);
    this.hasBackground = true;
  }

  get ready(): boolean {
    return this.hasBackground;
  }

  /** |I − I0| → luminance; the grey difference stays in `greyData` until the next call. */
  difference(rgba: ArrayLike<number>): Uint8Array {
    const cv = this.cv;
    if (!this.hasBackground) throw new Error('vision: no background yet (capture one first)');
    this.check(rgba);
    this.frame.data.set(rgba);
    cv.absdiff(this.frame, this.background, this.diff);
    cv.cvtColor(this.diff, this.grey, cv.COLOR_RGBA2GRAY);
    return this.grey.data;
  }

  process(rgba: ArrayLike<number>, params: MaskParams): CvMaskResult {
    const cv = this.cv;
    this.difference(rgba);
    let threshold: number;
    if (params.threshold === null) {
      threshold = cv.threshold(this.grey, this.mask, 0, 255, cv.THRESH_BINARY | cv.THRESH_OTSU);
      if (threshold < params.floor) {
        threshold = params.floor;
        cv.threshold(this.grey, this.mask, threshold, 255, cv.THRESH_BINARY);
      }
    } else {
      threshold = params.threshold;
      cv.threshold(this.grey, this.mask, threshold, 255, cv.THRESH_BINARY);
    }
    if (params.grow > 0) {
      cv.dilate(this.mask, this.mask, this.kernel, this.anchor, params.grow, cv.BORDER_CONSTANT, this.borderValue);
      cv.erode(this.mask, this.mask, this.kernel, this.anchor, params.grow, cv.BORDER_CONSTANT, this.borderValue);
    }
    const data = this.mask.data;
    if (params.keepLargest) {
      const n = cv.connectedComponentsWithStats(this.mask, this.labels, this.stats, this.centroids, 8, cv.CV_32S);
      const st = this.stats.data32S;
      let best = 0;
      let bestArea = 0;
      for (let l = 1; l < n; l++) {
        const a = st[l * 5 + 4]!; // CC_STAT_AREA
        if (a > bestArea) { bestArea = a; best = l; }
      }
      const lab = this.labels.data32S;
      for (let p = 0, e = this.width * this.height; p < e; p++) data[p] = best && lab[p] === best ? 255 : 0;
    }
    return { mask: data, threshold };
  }

  private check(rgba: ArrayLike<number>): void {
    if (rgba.length !== this.width * this.height * 4) {
      throw new RangeError(`vision: frame has ${rgba.length} bytes, ${this.width}×${this.height} RGBA needs ${this.width * this.height * 4}`);
    }
  }

  delete(): void {
    for (const m of [this.frame, this.background, this.diff, this.grey, this.mask, this.labels, this.stats, this.centroids, this.kernel]) m.delete();
  }
}

/**
 * Waits for an opencv.js module object to finish initialising. Its `then()` returns the
 * module itself (docs/camera.md §8), so it must never be awaited or returned from an async function:
 * the result is wrapped as { cv }.
 */
export function opencvReady(mod: unknown): Promise<{ cv: OpenCv }> {
  return new Promise((resolve, reject) => {
    const m = moduleObject(mod);
    if (!m) { reject(new Error('vision: opencv.js did not load')); return; }
    if (isReady(m)) { resolve({ cv: m }); return; }
    const loading = m as OpenCvLoading;
    const prev = loading.onRuntimeInitialized;
    loading.onRuntimeInitialized = () => {
      if (typeof prev === 'function') prev();
      if (isReady(m)) resolve({ cv: m });
      else reject(new Error('vision: opencv.js initialised without its Mat class'));
    };
  });
}

/** The module object itself, or its `default` when it came wrapped as a CommonJS namespace. */
function moduleObject(mod: unknown): object | null {
  if (!mod || (typeof mod !== 'object' && typeof mod !== 'function')) return null;
  const inner: unknown = (mod as { default?: unknown }).default;
  if (!isReady(mod) && inner && typeof inner === 'object') return inner;
  return mod;
}

function isReady(m: object): m is OpenCv {
  return typeof (m as { Mat?: unknown }).Mat === 'function';
}
