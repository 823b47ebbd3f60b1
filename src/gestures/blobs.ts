/**
 * From a skin mask to the two forearm particles (docs/gestures.md §3–§4): clean-up by opening
 * then closing (square kernels sized from the face: opencv.js runs them about ten times faster
 * than elliptical ones, and the semaphore bench reads the same), the head (face box and neck) cut out,
 * connected components, and the two largest remaining components as the forearms. Their
 * moments are taken with y pointing up: pixel (col, row) has centre (col + ½, H − row − ½).
 */
import type { GestureMat, GesturesCv as Cv } from './opencvGestures';
import type { FaceBox } from './faces';
import { blobMoments, shiftSums, type BlobMoments, type BlobSums } from './particles';

export interface BlobOptions {
  /** Opening radius (removes specks) per face width. */
  openRadius: number;
  /** Closing radius (fills holes) per face width. */
  closeRadius: number;
  /** The smallest forearm, as a fraction of the face box's area. */
  minArea: number;
  /** A forearm's centroid lies within this many face widths of the face centre (an arm's reach). */
  maxReach: number;
}

export const BLOB_DEFAULTS: BlobOptions = { openRadius: 1 / 30, closeRadius: 1 / 18, minArea: 0.06, maxReach: 4.5 };

/** One forearm particle. */
export interface ArmBlob {
  /** Pixels in the component. */
  area: number;
  /** Moments in the y-up frame (pixel units). */
  moments: BlobMoments;
  /** Bounding box in pixels, rows down. */
  box: { x: number; y: number; width: number; height: number };
}

/**
 * Is the pixel centre (px, py) (rows down) in the head region of a face box: an ellipse a
 * little larger than the box (ears, chin) and the neck below it. Symmetric about the box's
 * vertical midline, so that a mirrored frame cuts the mirrored pixels.
 */
export function inHeadRegion(px: number, py: number, face: FaceBox): boolean {
  const cx = face.x + face.width / 2;
  const cy = face.y + face.height * 0.55;
  const u = (px - cx) / (0.62 * face.width);
  const v = (py - cy) / (0.72 * face.height);
  if (u * u + v * v <= 1) return true;
  return Math.abs(px - cx) <= 0.22 * face.width && py >= cy && py <= face.y + face.height * 1.4;
}

export class BlobFinder {
  readonly width: number;
  readonly height: number;
  readonly options: BlobOptions;
  private readonly cv: Cv;
  private readonly work: GestureMat;
  private readonly labels: GestureMat;
  private readonly stats: GestureMat;
  private readonly centroids: GestureMat;

  constructor(cv: Cv, width: number, height: number, options: Partial<BlobOptions> = {}) {
    this.cv = cv;
    this.width = width;
    this.height = height;
    this.options = { ...BLOB_DEFAULTS, ...options };
    this.work = new cv.Mat(height, width, cv.CV_8UC1);
    this.labels = new cv.Mat();
    this.stats = new cv.Mat();
    this.centroids = new cv.Mat();
  }

  /** The cleaned mask of the last find() (0/255, head cut out); a view, valid until the next call. */
  get cleaned(): Uint8Array {
    return this.work.data as Uint8Array;
  }

  /**
   * Up to two forearm blobs (largest first) in a 0/255 skin mask (CV_8UC1 Mat). The head
   * regions of `face` and of every other face found are cut out (another person's face is no
   * forearm either); kernel sizes and the smallest area follow `face`.
   */
  find(mask: GestureMat, face: FaceBox, otherFaces: readonly FaceBox[] = []): ArmBlob[] {
    const cv = this.cv;
    const o = this.options;
    const morph = (src: GestureMat, op: number, r: number) => {
      const k = cv.getStructuringElement(cv.MORPH_RECT, new cv.Size(2 * r + 1, 2 * r + 1));
      cv.morphologyEx(src, this.work, op, k, new cv.Point(-1, -1), 1, cv.BORDER_CONSTANT, cv.morphologyDefaultBorderValue());
      k.delete();
    };
    const size = face.width;
    morph(mask, cv.MORPH_OPEN, Math.max(1, Math.round(o.openRadius * size)));
    morph(this.work, cv.MORPH_CLOSE, Math.max(1, Math.round(o.closeRadius * size)));

    const W = this.width;
    const H = this.height;
    const data = this.work.data as Uint8Array;
    for (const f of [face, ...otherFaces]) {
      const ry0 = Math.max(0, Math.floor(f.y - 0.2 * f.height));
      const ry1 = Math.min(H, Math.ceil(f.y + 1.45 * f.height));
      const rx0 = Math.max(0, Math.floor(f.x - 0.15 * f.width));
      const rx1 = Math.min(W, Math.ceil(f.x + 1.15 * f.width));
      for (let y = ry0; y < ry1; y++) {
        for (let x = rx0; x < rx1; x++) if (data[y * W + x] && inHeadRegion(x + 0.5, y + 0.5, f)) data[y * W + x] = 0;
      }
    }

    const n = cv.connectedComponentsWithStats(this.work, this.labels, this.stats, this.centroids, 8, cv.CV_32S) as number;
    const st = this.stats.data32S as Int32Array;
    const minArea = o.minArea * face.width * face.height;
    const ct = this.centroids.data64F as Float64Array;
    const centre = (f: FaceBox): [number, number] => [f.x + f.width / 2, f.y + f.height / 2];
    const [fx, fy] = centre(face);
    const others = otherFaces.map(centre);
    const candidates: number[] = [];
    for (let l = 1; l < n; l++) {
      if (st[l * 5 + 4]! < minArea) continue;
      // Within reach of this face, and nearer to it than to anyone else's.
      const d = Math.hypot(ct[2 * l]! - fx, ct[2 * l + 1]! - fy);
      if (d > o.maxReach * face.width) continue;
      if (others.some(([ox, oy]) => Math.hypot(ct[2 * l]! - ox, ct[2 * l + 1]! - oy) < d)) continue;
      candidates.push(l);
    }
    // Largest first; equal areas by label so the choice is deterministic.
    candidates.sort((a, b) => st[b * 5 + 4]! - st[a * 5 + 4]! || a - b);
    const chosen = candidates.slice(0, 2);
    const lab = this.labels.data32S as Int32Array;
    return chosen.map((l) => {
      const bx = st[l * 5]!;
      const by = st[l * 5 + 1]!;
      const bw = st[l * 5 + 2]!;
      const bh = st[l * 5 + 3]!;
      // Sums about the box's corner (small numbers), then moved to the frame origin.
      const s: BlobSums = { m00: 0, m10: 0, m01: 0, m20: 0, m11: 0, m02: 0 };
      for (let y = by; y < by + bh; y++) {
        const v = by + bh - y - 0.5; // y up, from the box's bottom edge
        for (let x = bx; x < bx + bw; x++) {
          if (lab[y * W + x] !== l) continue;
          const u = x - bx + 0.5;
          s.m00++;
          s.m10 += u;
          s.m01 += v;
          s.m20 += u * u;
          s.m11 += u * v;
          s.m02 += v * v;
        }
      }
      return {
        area: s.m00,
        moments: blobMoments(shiftSums(s, bx, H - by - bh)),
        box: { x: bx, y: by, width: bw, height: bh },
      };
    });
  }

  delete(): void {
    for (const m of [this.work, this.labels, this.stats, this.centroids]) m.delete();
  }
}
