/**
 * Body masks from video frames (docs/camera.md §1, thesis §4.2.1), plain TypeScript. This is
 * the reference for the opencv.js pipeline in the vision worker (src/camera/cvMask.ts) and the
 * fallback when opencv.js is unavailable (Node, CLI). Masks are 0/1 bytes, row-major.
 *
 * The arithmetic copies OpenCV's where OpenCV defines it (luminance weights, Otsu's loop,
 * morphology borders) so the two pipelines give the same mask bit for bit.
 */

export type Pixels = Uint8Array | Uint8ClampedArray;

/** Throws when a buffer cannot hold width × height pixels of `channels` bytes. */
export function checkImage(what: string, data: ArrayLike<number>, width: number, height: number, channels: number): void {
  if (!Number.isInteger(width) || !Number.isInteger(height) || width <= 0 || height <= 0) {
    throw new RangeError(`${what}: bad size ${width}×${height}`);
  }
  if (data.length < width * height * channels) {
    throw new RangeError(`${what}: ${data.length} bytes for ${width}×${height}×${channels}`);
  }
}

// OpenCV's RGB → grey fixed point (imgproc color.hpp: R2Y 4899, G2Y 9617, B2Y 1868, shift 14).
const R2Y = 4899;
const G2Y = 9617;
const B2Y = 1868;
const HALF = 1 << 13;

/**
 * |I − I0| per colour channel, then its magnitude as luminance (thesis: "flatten the image in
 * colour space and convert to a greyscale determined by the luminance"). RGBA in, grey out.
 */
export function differenceLuminance(frame: Pixels, background: Pixels, width: number, height: number, out: Uint8Array): Uint8Array {
  checkImage('frame', frame, width, height, 4);
  checkImage('background', background, width, height, 4);
  const n = width * height;
  for (let p = 0, q = 0; p < n; p++, q += 4) {
    const dr = Math.abs(frame[q]! - background[q]!);
    const dg = Math.abs(frame[q + 1]! - background[q + 1]!);
    const db = Math.abs(frame[q + 2]! - background[q + 2]!);
    out[p] = (dr * R2Y + dg * G2Y + db * B2Y + HALF) >> 14;
  }
  return out;
}

/** 256-bin histogram of a grey image. */
export function histogram(grey: Uint8Array, n = grey.length): Float64Array {
  const h = new Float64Array(256);
  for (let p = 0; p < n; p++) h[grey[p]!]!++;
  return h;
}

const FLT_EPSILON = 1.1920928955078125e-7;

/**
 * Otsu's threshold, the same loop as OpenCV's getThreshVal_Otsu_8u so that `grey > t`
 * matches cv.threshold(…, THRESH_OTSU). Returns t in 0..255.
 */
export function otsuThreshold(grey: Uint8Array, n = grey.length): number {
  const h = histogram(grey, n);
  const scale = 1 / n;
  let mu = 0;
  for (let i = 0; i < 256; i++) mu += i * h[i]!;
  mu *= scale;
  let mu1 = 0;
  let q1 = 0;
  let maxSigma = 0;
  let maxVal = 0;
  for (let i = 0; i < 256; i++) {
    const pi = h[i]! * scale;
    mu1 *= q1;
    q1 += pi;
    const q2 = 1 - q1;
    if (Math.min(q1, q2) < FLT_EPSILON || Math.max(q1, q2) > 1 - FLT_EPSILON) continue;
    mu1 = (mu1 + i * pi) / q1;
    const mu2 = (mu - q1 * mu1) / q2;
    const sigma = q1 * q2 * (mu1 - mu2) * (mu1 - mu2);
    if (sigma > maxSigma) {
      maxSigma = sigma;
      maxVal = i;
    }
  }
  return maxVal;
}

/** mask = grey > t (OpenCV THRESH_BINARY), as 0/1. */
export function thresholdMask(grey: Uint8Array, t: number, n: number, out: Uint8Array): Uint8Array {
  for (let p = 0; p < n; p++) out[p] = grey[p]! > t ? 1 : 0;
  return out;
}

/**
 * One 3×3 dilation (grow) or erosion (shrink) of a 0/1 mask. Pixels outside the image are
 * ignored, as OpenCV's default morphology border does, so a body touching the frame edge
 * is neither eaten nor grown from outside. Separable: a 3×3 square is a 3-row of a 3-column.
 */
function morph3(src: Uint8Array, dst: Uint8Array, tmp: Uint8Array, w: number, h: number, grow: boolean): void {
  // Horizontal pass into tmp.
  for (let y = 0; y < h; y++) {
    const r = y * w;
    for (let x = 0; x < w; x++) {
      let v = src[r + x]!;
      if (grow) {
        if (x > 0 && src[r + x - 1]) v = 1;
        if (x + 1 < w && src[r + x + 1]) v = 1;
      } else {
        if (x > 0 && !src[r + x - 1]) v = 0;
        if (x + 1 < w && !src[r + x + 1]) v = 0;
      }
      tmp[r + x] = v;
    }
  }
  // Vertical pass into dst.
  for (let y = 0; y < h; y++) {
    const r = y * w;
    for (let x = 0; x < w; x++) {
      let v = tmp[r + x]!;
      if (grow) {
        if (y > 0 && tmp[r - w + x]) v = 1;
        if (y + 1 < h && tmp[r + w + x]) v = 1;
      } else {
        if (y > 0 && !tmp[r - w + x]) v = 0;
        if (y + 1 < h && !tmp[r + w + x]) v = 0;
      }
      dst[r + x] = v;
    }
  }
}

/**
 * n grow steps then n shrink steps (the thesis's "annealing"): fills holes and gaps narrower
 * than about 2n pixels while keeping the outline. In place; returns the mask.
 */
export function growShrink(mask: Uint8Array, w: number, h: number, n: number): Uint8Array {
  if (n <= 0) return mask;
  const tmp = new Uint8Array(w * h);
  const other = new Uint8Array(w * h);
  let a: Uint8Array = mask;
  let b: Uint8Array = other;
  for (let k = 0; k < n; k++) {
    morph3(a, b, tmp, w, h, true);
    [a, b] = [b, a];
  }
  for (let k = 0; k < n; k++) {
    morph3(a, b, tmp, w, h, false);
    [a, b] = [b, a];
  }
  if (a !== mask) mask.set(a);
  return mask;
}

/**
 * Keeps only the largest 8-connected component (ties: the one met first in raster order).
 * In place; returns its area (0 for an empty mask).
 */
export function keepLargestComponent(mask: Uint8Array, w: number, h: number): number {
  const n = w * h;
  const labels = new Int32Array(n);
  const parent: number[] = [0];
  const find = (x: number): number => {
    while (parent[x] !== x) {
      parent[x] = parent[parent[x]!]!;
      x = parent[x]!;
    }
    return x;
  };
  const union = (a: number, b: number): number => {
    const ra = find(a);
    const rb = find(b);
    if (ra === rb) return ra;
    // The smaller label wins so a component's root is its first label in raster order.
    if (ra < rb) { parent[rb] = ra; return ra; }
    parent[ra] = rb;
    return rb;
  };
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      const p = y * w + x;
      if (!mask[p]) continue;
      let l = 0;
      // Already-visited 8-neighbours: W, NW, N, NE.
      const take = (q: number): void => {
        const lq = labels[q]!;
        if (lq) l = l ? union(l, lq) : find(lq);
      };
      if (x > 0) take(p - 1);
      if (y > 0) {
        if (x > 0) take(p - w - 1);
        take(p - w);
        if (x + 1 < w) take(p - w + 1);
      }
      if (!l) {
        l = parent.length;
        parent.push(l);
      }
      labels[p] = l;
    }
  }
  if (parent.length === 1) return 0;
  const area = new Int32Array(parent.length);
  for (let p = 0; p < n; p++) {
    const l = labels[p]!;
    if (l) {
      const r = find(l);
      labels[p] = r;
      area[r]!++;
    }
  }
  let best = 0;
  for (let l = 1; l < area.length; l++) if (area[l]! > area[best]!) best = l;
  for (let p = 0; p < n; p++) mask[p] = labels[p] === best ? 1 : 0;
  return area[best]!;
}

/**
 * Per-pixel, per-channel median of a few frames: the background I0 when the scene is empty
 * in most of them (a person who moves is an outlier at every pixel they pass). Even counts
 * take the lower median so the result is always one of the observed values.
 */
export function medianBackground(frames: readonly Pixels[], width: number, height: number): Uint8ClampedArray {
  if (frames.length === 0) throw new RangeError('medianBackground: no frames');
  for (const f of frames) checkImage('background frame', f, width, height, 4);
  const n = width * height * 4;
  const out = new Uint8ClampedArray(n);
  const k = frames.length;
  const v = new Uint8Array(k);
  const mid = (k - 1) >> 1;
  for (let q = 0; q < n; q++) {
    if ((q & 3) === 3) { out[q] = 255; continue; }
    for (let f = 0; f < k; f++) v[f] = frames[f]![q]!;
    // Insertion sort: k is small (a second of frames at most).
    for (let a = 1; a < k; a++) {
      const x = v[a]!;
      let b = a - 1;
      while (b >= 0 && v[b]! > x) { v[b + 1] = v[b]!; b--; }
      v[b + 1] = x;
    }
    out[q] = v[mid]!;
  }
  return out;
}

/** Settings of the mask pipeline a user can change. */
export interface MaskParams {
  /** Luminance threshold 0..255 on |I − I0|; null = automatic (Otsu, not below `floor`). */
  threshold: number | null;
  /** Lowest automatic threshold: keeps sensor noise out of an empty scene's mask. */
  floor: number;
  /** Grow steps, then as many shrink steps. */
  grow: number;
  keepLargest: boolean;
}

export const DEFAULT_MASK_PARAMS: MaskParams = { threshold: null, floor: 16, grow: 2, keepLargest: true };

/** The threshold the pipeline uses: the user's, or Otsu's raised to the floor. */
export function chooseThreshold(grey: Uint8Array, n: number, params: MaskParams): number {
  if (params.threshold !== null) return params.threshold;
  return Math.max(params.floor, otsuThreshold(grey, n));
}

export interface MaskResult {
  /** 0/1 per pixel. */
  mask: Uint8Array;
  /** The luminance threshold used. */
  threshold: number;
}

/** The whole mask pipeline (docs/camera.md §1) in plain TypeScript: difference, threshold, grow/shrink, largest part. */
export function bodyMask(frame: Pixels, background: Pixels, width: number, height: number, params: MaskParams = DEFAULT_MASK_PARAMS): MaskResult {
  const n = width * height;
  const grey = differenceLuminance(frame, background, width, height, new Uint8Array(n));
  const threshold = chooseThreshold(grey, n, params);
  const mask = thresholdMask(grey, threshold, n, new Uint8Array(n));
  growShrink(mask, width, height, params.grow);
  if (params.keepLargest) keepLargestComponent(mask, width, height);
  return { mask, threshold };
}

/**
 * How far the empty scene's frames stray from their median: the 99.5th percentile of
 * |I − I0| luminance over the background frames, and the automatic threshold floor derived
 * from it (twice that, plus a margin), so an empty scene thresholds to an empty mask.
 */
export function backgroundNoise(frames: readonly Pixels[], background: Pixels, width: number, height: number): { noise: number; floor: number } {
  const n = width * height;
  const grey = new Uint8Array(n);
  const h = new Float64Array(256);
  for (const f of frames) {
    differenceLuminance(f, background, width, height, grey);
    for (let p = 0; p < n; p++) h[grey[p]!]!++;
  }
  const total = frames.length * n;
  let noise = 0;
  if (total) {
    let acc = 0;
    for (let v = 0; v < 256; v++) {
      acc += h[v]!;
      if (acc >= 0.995 * total) { noise = v; break; }
    }
  }
  return { noise, floor: Math.max(DEFAULT_MASK_PARAMS.floor, Math.min(80, 2 * noise + 6)) };
}
