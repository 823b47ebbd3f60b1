/**
 * Skin pixels, learnt from the centre of the detected face (docs/gestures.md §3). Two models:
 *
 * - `gaussian`: a Gaussian in the chroma plane (s cos 2πh, s sin 2πh) (hue is periodic, so the
 *   plane rather than (h, s)); its mean and covariance from the face centre, refitted once
 *   without the pixels beyond 3σ (eyes, nostrils, beard). A pixel is skin when its Mahalanobis
 *   distance is within the threshold and the skin class beats a broad outlier class fitted to
 *   the whole frame (Bayes with equal priors).
 * - `backprojection`: opencv's calcBackProject through a smoothed hue–saturation histogram of
 *   the face centre, thresholded.
 *
 * Both ignore dark pixels, whose hue is noise. The frame is converted once (RGBA → RGB → HSV:
 * opencv.js has no RGBA2HSV); hue spans 0–255 (HSV_FULL).
 */
import type { GestureMat, GesturesCv as Cv } from './opencvGestures';
import type { FaceBox } from './faces';

export type SkinMethod = 'gaussian' | 'backprojection';

export interface SkinOptions {
  method: SkinMethod;
  /** Largest Mahalanobis distance (in σ) of a skin colour from the face's mean. */
  maxMahalanobis: number;
  /** Smallest value V (0–1) for which hue means anything. */
  minValue: number;
  /** A floor on the skin Gaussian's standard deviation in the chroma plane (a flat synthetic face has none). */
  minSigma: number;
  /** Broadening of the outlier class: its covariance gets this σ² added. */
  outlierSigma: number;
  /** Histogram bins per axis (hue, saturation) for back-projection. */
  histogramBins: number;
  /** Back-projected value (fraction of the histogram's peak) from which a pixel is skin. */
  backprojectionThreshold: number;
  /**
   * Side (odd, pixels) of the Gaussian blur before the colour conversion, at opencv's own σ for
   * that side (1.1 for 5): pixel noise scatters hue and saturation, most of all on dark skin.
   * opencv's fixed-point path for its own σ is about 7× faster than a chosen σ. 0 or 1: none.
   */
  blurSize: number;
}

export const SKIN_DEFAULTS: SkinOptions = {
  method: 'gaussian',
  maxMahalanobis: 3,
  minValue: 0.18,
  minSigma: 0.025,
  outlierSigma: 0.15,
  histogramBins: 32,
  backprojectionThreshold: 0.08,
  blurSize: 5,
};

/** A pixel rectangle [x0, x1) × [y0, y1). */
export interface PixelRect {
  x0: number;
  y0: number;
  x1: number;
  y1: number;
}

/**
 * The face box's centre, where the skin model is learnt: the middle 40 % across, 45–78 % down
 * (cheeks, nose, upper lip; below the eyes). Pixel centres inside the closed interval, so a
 * mirrored box gives exactly the mirrored pixels.
 */
export function faceCentre(box: FaceBox, width: number, height: number): PixelRect {
  const lo = (v: number) => Math.ceil(v - 0.5);
  const hi = (v: number) => Math.floor(v - 0.5) + 1;
  return {
    x0: Math.max(0, lo(box.x + 0.3 * box.width)),
    x1: Math.min(width, hi(box.x + 0.7 * box.width)),
    y0: Math.max(0, lo(box.y + 0.45 * box.height)),
    y1: Math.min(height, hi(box.y + 0.78 * box.height)),
  };
}

/** The fitted Gaussian, for display and tests. */
export interface SkinGaussian {
  mean: [number, number];
  /** Covariance [[xx, xy], [xy, yy]] with the floor added. */
  covariance: [number, number, number];
  /** Pixels used in the final fit. */
  samples: number;
}

/** Chroma-plane coordinates of every (H, S) byte pair, computed once. */
let chromaTable: Float64Array | null = null;
function chroma(): Float64Array {
  if (chromaTable) return chromaTable;
  const t = new Float64Array(256 * 256 * 2);
  for (let h = 0; h < 256; h++) {
    const a = (2 * Math.PI * h) / 256;
    const c = Math.cos(a);
    const s = Math.sin(a);
    for (let sat = 0; sat < 256; sat++) {
      const k = (h * 256 + sat) * 2;
      t[k] = (sat / 255) * c;
      t[k + 1] = (sat / 255) * s;
    }
  }
  chromaTable = t;
  return t;
}

interface Gauss2 {
  mx: number;
  my: number;
  /** Inverse covariance. */
  ixx: number;
  ixy: number;
  iyy: number;
  /** ln det Σ. */
  logDet: number;
}

function gaussOf(mx: number, my: number, xx: number, xy: number, yy: number): Gauss2 {
  const det = xx * yy - xy * xy;
  return { mx, my, ixx: yy / det, ixy: -xy / det, iyy: xx / det, logDet: Math.log(det) };
}

function mahalanobis2(g: Gauss2, x: number, y: number): number {
  const dx = x - g.mx;
  const dy = y - g.my;
  return g.ixx * dx * dx + 2 * g.ixy * dx * dy + g.iyy * dy * dy;
}

export class SkinSegmenter {
  readonly width: number;
  readonly height: number;
  readonly options: SkinOptions;
  private readonly cv: Cv;
  private readonly rgba: GestureMat;
  private readonly rgb: GestureMat;
  private readonly smooth: GestureMat;
  readonly hsv: GestureMat;
  /** 0/255 skin mask (CV_8UC1), rewritten by segment(). */
  readonly mask: GestureMat;
  private readonly backprojection: GestureMat;
  private readonly hist: GestureMat;
  private readonly regionMask: GestureMat;
  /** Per (H, S) byte pair: 1 when skin under the current model. */
  private readonly lut = new Uint8Array(256 * 256);
  private gaussian: SkinGaussian | null = null;

  constructor(cv: Cv, width: number, height: number, options: Partial<SkinOptions> = {}) {
    this.cv = cv;
    this.width = width;
    this.height = height;
    this.options = { ...SKIN_DEFAULTS, ...options };
    this.rgba = new cv.Mat(height, width, cv.CV_8UC4);
    this.rgb = new cv.Mat(height, width, cv.CV_8UC3);
    this.smooth = new cv.Mat(height, width, cv.CV_8UC3);
    this.hsv = new cv.Mat(height, width, cv.CV_8UC3);
    this.mask = new cv.Mat(height, width, cv.CV_8UC1);
    this.backprojection = new cv.Mat(height, width, cv.CV_8UC1);
    this.hist = new cv.Mat();
    this.regionMask = new cv.Mat(height, width, cv.CV_8UC1);
  }

  /** Converts a frame (RGBA bytes, rows down) to HSV for fit() and segment(). */
  setFrame(rgba: ArrayLike<number>): void {
    if (rgba.length !== this.width * this.height * 4) {
      throw new RangeError(`skin: frame has ${rgba.length} bytes, ${this.width}×${this.height} RGBA needs ${this.width * this.height * 4}`);
    }
    const cv = this.cv;
    (this.rgba.data as Uint8Array).set(rgba);
    cv.cvtColor(this.rgba, this.rgb, cv.COLOR_RGBA2RGB);
    const k = this.options.blurSize;
    if (k > 1) {
      if (k % 2 !== 1) throw new RangeError(`skin: the blur's side must be odd, got ${k}`);
      // A symmetric kernel and mirrored borders keep the result exactly mirror-equivariant.
      cv.GaussianBlur(this.rgb, this.smooth, new cv.Size(k, k), 0, 0, cv.BORDER_REFLECT_101);
      cv.cvtColor(this.smooth, this.hsv, cv.COLOR_RGB2HSV_FULL);
    } else {
      cv.cvtColor(this.rgb, this.hsv, cv.COLOR_RGB2HSV_FULL);
    }
  }

  /** The frame as RGB (CV_8UC3), valid until the next setFrame(). */
  get rgbMat(): GestureMat {
    return this.rgb;
  }

  /**
   * Could this region be skin at all: its mean chroma has a hue between red-magenta and yellow
   * (−35° to 70°) and a moderate saturation (0.08–0.75)? Every skin tone under ordinary light
   * passes; a clutter patch the face detector mistook for a face mostly does not.
   */
  skinLike(region: PixelRect): boolean {
    const s = this.regionSamples(region);
    if (s.n < 20) return false;
    const mx = s.sx / s.n;
    const my = s.sy / s.n;
    const sat = Math.hypot(mx, my);
    const hue = (Math.atan2(my, mx) * 180) / Math.PI;
    return sat >= 0.08 && sat <= 0.75 && hue >= -35 && hue <= 70;
  }

  /** The last Gaussian fitted (null before a fit, or with back-projection). */
  get model(): SkinGaussian | null {
    return this.gaussian;
  }

  /**
   * Learns skin from the pixels of a region (the face centre). False when it holds too few
   * bright pixels to learn from.
   */
  fit(region: PixelRect): boolean {
    return this.options.method === 'gaussian' ? this.fitGaussian(region) : this.fitHistogram(region);
  }

  /** Classifies every pixel into `mask` (0/255) under the last fit, and returns the mask's bytes. */
  segment(): Uint8Array {
    const cv = this.cv;
    const hsv = this.hsv.data as Uint8Array;
    const out = this.mask.data as Uint8Array;
    const vMin = Math.round(this.options.minValue * 255);
    if (this.options.method === 'gaussian') {
      const lut = this.lut;
      for (let p = 0, q = 0, n = this.width * this.height; p < n; p++, q += 3) {
        out[p] = hsv[q + 2]! >= vMin && lut[hsv[q]! * 256 + hsv[q + 1]!] ? 255 : 0;
      }
    } else {
      const ranges = [0, 256, 0, 256];
      const planes = new cv.MatVector();
      planes.push_back(this.hsv);
      cv.calcBackProject(planes, [0, 1], this.hist, this.backprojection, ranges, 1);
      planes.delete();
      const bp = this.backprojection.data as Uint8Array;
      const t = Math.max(1, Math.round(this.options.backprojectionThreshold * 255));
      for (let p = 0, q = 0, n = this.width * this.height; p < n; p++, q += 3) {
        out[p] = hsv[q + 2]! >= vMin && bp[p]! >= t ? 255 : 0;
      }
    }
    return out;
  }

  private regionSamples(region: PixelRect, keep?: (x: number, y: number) => boolean): { sx: number; sy: number; sxx: number; sxy: number; syy: number; n: number } {
    const hsv = this.hsv.data as Uint8Array;
    const t = chroma();
    const vMin = Math.round(this.options.minValue * 255);
    let sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, n = 0;
    for (let y = region.y0; y < region.y1; y++) {
      for (let x = region.x0; x < region.x1; x++) {
        const q = (y * this.width + x) * 3;
        if (hsv[q + 2]! < vMin) continue;
        const k = (hsv[q]! * 256 + hsv[q + 1]!) * 2;
        const u = t[k]!;
        const v = t[k + 1]!;
        if (keep && !keep(u, v)) continue;
        sx += u; sy += v; sxx += u * u; sxy += u * v; syy += v * v; n++;
      }
    }
    return { sx, sy, sxx, sxy, syy, n };
  }

  private fitGaussian(region: PixelRect): boolean {
    const o = this.options;
    const floor = o.minSigma * o.minSigma;
    const gaussFrom = (s: ReturnType<SkinSegmenter['regionSamples']>): Gauss2 & { cov: [number, number, number] } => {
      const mx = s.sx / s.n;
      const my = s.sy / s.n;
      const xx = Math.max(0, s.sxx / s.n - mx * mx) + floor;
      const xy = s.sxy / s.n - mx * my;
      const yy = Math.max(0, s.syy / s.n - my * my) + floor;
      return { ...gaussOf(mx, my, xx, xy, yy), cov: [xx, xy, yy] };
    };
    const first = this.regionSamples(region);
    if (first.n < 20) return false;
    let g = gaussFrom(first);
    const second = this.regionSamples(region, (u, v) => mahalanobis2(g, u, v) <= 9);
    if (second.n >= 20) g = gaussFrom(second);
    this.gaussian = { mean: [g.mx, g.my], covariance: g.cov, samples: second.n >= 20 ? second.n : first.n };

    // The outlier class: the chroma of the whole frame, broadened. Every 4th row, whole rows:
    // a subsample that a horizontal flip maps onto itself, so the mirrored frame learns the
    // same model (docs/gestures.md §3).
    const hsv = this.hsv.data as Uint8Array;
    const t = chroma();
    const vMin = Math.round(o.minValue * 255);
    let sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, n = 0;
    for (let y = 1; y < this.height; y += 4) {
      for (let x = 0; x < this.width; x++) {
        const q = (y * this.width + x) * 3;
        if (hsv[q + 2]! < vMin) continue;
        const k = (hsv[q]! * 256 + hsv[q + 1]!) * 2;
        const u = t[k]!;
        const v = t[k + 1]!;
        sx += u; sy += v; sxx += u * u; sxy += u * v; syy += v * v; n++;
      }
    }
    const b = o.outlierSigma * o.outlierSigma;
    const omx = n ? sx / n : 0;
    const omy = n ? sy / n : 0;
    const out = n
      ? gaussOf(omx, omy, Math.max(0, sxx / n - omx * omx) + b, sxy / n - omx * omy, Math.max(0, syy / n - omy * omy) + b)
      : gaussOf(0, 0, b + 0.25, 0, b + 0.25);

    // Decide once per (H, S) byte pair: within the threshold, and skin more likely than outlier.
    const d2max = o.maxMahalanobis * o.maxMahalanobis;
    for (let i = 0; i < 65536; i++) {
      const u = t[2 * i]!;
      const v = t[2 * i + 1]!;
      const ds = mahalanobis2(g, u, v);
      this.lut[i] = ds <= d2max && ds + g.logDet < mahalanobis2(out, u, v) + out.logDet ? 1 : 0;
    }
    return true;
  }

  private fitHistogram(region: PixelRect): boolean {
    const cv = this.cv;
    const o = this.options;
    const rm = this.regionMask.data as Uint8Array;
    rm.fill(0);
    const hsv = this.hsv.data as Uint8Array;
    const vMin = Math.round(o.minValue * 255);
    let n = 0;
    for (let y = region.y0; y < region.y1; y++) {
      for (let x = region.x0; x < region.x1; x++) {
        const p = y * this.width + x;
        if (hsv[p * 3 + 2]! < vMin) continue;
        rm[p] = 255;
        n++;
      }
    }
    if (n < 20) return false;
    this.gaussian = null;
    const planes = new cv.MatVector();
    planes.push_back(this.hsv);
    cv.calcHist(planes, [0, 1], this.regionMask, this.hist, [o.histogramBins, o.histogramBins], [0, 256, 0, 256], false);
    planes.delete();
    // Smooth over neighbouring bins so that a skin tone a little off the face's still counts.
    cv.GaussianBlur(this.hist, this.hist, new cv.Size(3, 3), 0.8, 0.8, cv.BORDER_REPLICATE);
    cv.normalize(this.hist, this.hist, 0, 255, cv.NORM_MINMAX);
    return true;
  }

  delete(): void {
    for (const m of [this.rgba, this.rgb, this.smooth, this.hsv, this.mask, this.backprojection, this.hist, this.regionMask]) m.delete();
  }
}
