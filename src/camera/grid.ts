/**
 * From a full-resolution mask to the fixed grid the similarity is computed on
 * (docs/camera.md §2): the mask is shifted so its centroid is at the centre, then downsampled
 * to G × G cells.
 *
 * Conventions, chosen so the identities of docs/camera.md §3 hold exactly on the grid, not
 * just nearly:
 * - Pixel (x, y) covers [x, x+1) × [y, y+1). The centroid is (Σx/A + ½, Σy/A + ½).
 * - The scale is fixed by the source size, never by the mask: a cell is c × c pixels with
 *   c = ceil(max(W, H) / G), so the body's size stays part of its image (orthographic camera,
 *   thesis §4.1) and a crouch differs from a stretch.
 * - Horizontally the window is centred on the mirror axis A = round(2·cx)/2, a whole or half
 *   pixel: cells are counted in half pixels so that flipping the grid, x → G−1−x, is exactly
 *   the mirror ρ(−x, y) about the vertical line through the centroid. A mirror-symmetric mask
 *   therefore has Z* = 1 exactly.
 * - Vertically the window's centre is the pixel boundary nearest the centroid.
 * - Rounding uses integer arithmetic on the pixel sums, so moving a mask by whole pixels moves
 *   the window by the same amount and gives the identical grid (Z is translation invariant).
 * - A cell is set when at least half of it is covered.
 */

export interface GridSpec {
  /** Cells per side, G. */
  size: number;
  /** Source pixels per cell side, c. */
  cell: number;
}

export const DEFAULT_GRID = 96;

export function gridSpecFor(width: number, height: number, size = DEFAULT_GRID): GridSpec {
  if (!Number.isInteger(size) || size < 2) throw new RangeError(`grid size must be an integer ≥ 2, not ${size}`);
  return { size, cell: Math.max(1, Math.ceil(Math.max(width, height) / size)) };
}

export interface MaskMoments {
  /** Number of mask pixels A. */
  area: number;
  /** Σx and Σy over mask pixels (pixel indices). */
  sumX: number;
  sumY: number;
  /** Bounding box, inclusive-exclusive; empty when area = 0. */
  x0: number; y0: number; x1: number; y1: number;
}

export function maskMoments(mask: Uint8Array, w: number, h: number): MaskMoments {
  let area = 0, sumX = 0, sumY = 0;
  let x0 = w, y0 = h, x1 = 0, y1 = 0;
  for (let y = 0; y < h; y++) {
    const r = y * w;
    let rowCount = 0, rowSum = 0, first = -1, last = -1;
    for (let x = 0; x < w; x++) {
      if (mask[r + x]) {
        rowCount++;
        rowSum += x;
        if (first < 0) first = x;
        last = x;
      }
    }
    if (rowCount) {
      area += rowCount;
      sumX += rowSum;
      sumY += rowCount * y;
      if (first < x0) x0 = first;
      if (last + 1 > x1) x1 = last + 1;
      if (y < y0) y0 = y;
      y1 = y + 1;
    }
  }
  if (!area) { x0 = y0 = x1 = y1 = 0; }
  return { area, sumX, sumY, x0, y0, x1, y1 };
}

/** Centroid in pixel coordinates (the centre of pixel x is x + ½); NaN for an empty mask. */
export function centroid(m: MaskMoments): { x: number; y: number } {
  if (!m.area) return { x: NaN, y: NaN };
  return { x: m.sumX / m.area + 0.5, y: m.sumY / m.area + 0.5 };
}

/** round(p / q) for integers p ≥ 0, q > 0, halves up; exact for the sizes of real frames. */
function roundRatio(p: number, q: number): number {
  return Math.floor((2 * p + q) / (2 * q));
}

export interface CentredWindow {
  /** Twice the mirror axis, in pixels: 2A = round(2·cx). */
  axis2: number;
  /** Left edge of the window in half pixels (= 2A − G·c). */
  left2: number;
  /** Top edge of the window in pixels. */
  top: number;
}

/** Where the G × G window sits on the source for a mask with these moments. */
export function centredWindow(m: MaskMoments, spec: GridSpec): CentredWindow {
  const span = spec.size * spec.cell;
  if (!m.area) return { axis2: 0, left2: -span, top: -Math.floor(span / 2) };
  // 2·cx = 2Σx/A + 1, rounded; cy = Σy/A + ½ rounded to a pixel boundary.
  const axis2 = roundRatio(2 * m.sumX, m.area) + 1;
  const yc = roundRatio(2 * m.sumY + m.area, 2 * m.area);
  return { axis2, left2: axis2 - span, top: yc - Math.floor(span / 2) };
}

export interface BodyGrid {
  /** G × G cells, 0/1, row-major (y, x). Its mirror is the same grid flipped left-right. */
  grid: Uint8Array;
  /** Σρ over the grid. */
  count: number;
  moments: MaskMoments;
  window: CentredWindow;
  spec: GridSpec;
}

/**
 * The centred, downsampled body mask ρ on the fixed grid. `mask` is 0/1 (or 0/255: any
 * non-zero byte counts). Only the mask's bounding box is visited.
 */
export function centredGrid(mask: Uint8Array, w: number, h: number, spec: GridSpec, out?: Uint8Array, moments?: MaskMoments): BodyGrid {
  const G = spec.size;
  const c = spec.cell;
  const grid = out ?? new Uint8Array(G * G);
  if (grid.length < G * G) throw new RangeError(`grid buffer holds ${grid.length}, needs ${G * G}`);
  grid.fill(0, 0, G * G);
  const m = moments ?? maskMoments(mask, w, h);
  const win = centredWindow(m, spec);
  if (!m.area) return { grid, count: 0, moments: m, window: win, spec };

  // Coverage of each cell in half-pixel units (a cell is 2c × c of them).
  const cover = new Int32Array(G * G);
  const prefix = new Int32Array(w + 1);
  const w2 = 2 * w;
  // Half-pixel prefix count of row r up to half-pixel h: 2·P[h/2] plus the odd half.
  const halfPrefix = (r: number, hp: number): number => {
    const hh = hp < 0 ? 0 : hp > w2 ? w2 : hp;
    const p = hh >> 1;
    return 2 * prefix[p]! + ((hh & 1) && mask[r + p] ? 1 : 0);
  };
  // Columns of cells touched by the bounding box.
  const gx0 = Math.max(0, Math.floor((2 * m.x0 - win.left2) / (2 * c)));
  const gx1 = Math.min(G, Math.floor((2 * m.x1 - 1 - win.left2) / (2 * c)) + 1);
  for (let y = m.y0; y < m.y1; y++) {
    const gy = Math.floor((y - win.top) / c);
    if (gy < 0 || gy >= G) continue;
    const r = y * w;
    let run = 0;
    for (let x = 0; x < w; x++) {
      prefix[x] = run;
      if (mask[r + x]) run++;
    }
    prefix[w] = run;
    if (!run) continue;
    const row = gy * G;
    for (let gx = gx0; gx < gx1; gx++) {
      const a = win.left2 + 2 * c * gx;
      cover[row + gx]! += halfPrefix(r, a + 2 * c) - halfPrefix(r, a);
    }
  }
  let count = 0;
  const half = c * c; // half of 2c·c
  for (let k = 0; k < G * G; k++) {
    if (cover[k]! >= half) { grid[k] = 1; count++; }
  }
  return { grid, count, moments: m, window: win, spec };
}

/**
 * How far below its centroid a body image reaches, in source pixels: the bottom of the lowest
 * occupied row of its centred grid (the centroid's row is the grid's middle), where the feet
 * meet the floor. NaN for an empty grid.
 */
export function feetBelowCentroid(grid: Uint8Array, spec: GridSpec): number {
  const G = spec.size;
  for (let j = G - 1; j >= 0; j--) {
    for (let i = 0; i < G; i++) if (grid[j * G + i]) return (j + 1 - G / 2) * spec.cell;
  }
  return NaN;
}

/** The mirror ρ*(x, y) = ρ(G−1−x, y) of a grid (the flip about the centred axis). */
export function mirrorGrid(grid: Uint8Array, G: number, out = new Uint8Array(G * G)): Uint8Array {
  for (let y = 0; y < G; y++) {
    const r = y * G;
    for (let x = 0; x < G; x++) out[r + x] = grid[r + G - 1 - x]!;
  }
  return out;
}

/**
 * A small colour picture of the centred body image Ĩ = I × ρ (for hovering and scrubbing):
 * T × T RGBA over the same window as the grid, each pixel the mean colour of the body pixels
 * under it, its alpha the share of the cell the body covers.
 */
export function bodyThumbnail(frame: ArrayLike<number>, mask: Uint8Array, w: number, g: BodyGrid, T: number, out = new Uint8ClampedArray(T * T * 4)): Uint8ClampedArray {
  out.fill(0);
  const m = g.moments;
  if (!m.area) return out;
  const span = g.spec.size * g.spec.cell;
  const left = Math.floor(g.window.left2 / 2);
  const top = g.window.top;
  const acc = new Float64Array(T * T * 4);
  const scale = T / span;
  for (let y = m.y0; y < m.y1; y++) {
    const ty = Math.floor((y - top) * scale);
    if (ty < 0 || ty >= T) continue;
    const r = y * w;
    for (let x = m.x0; x < m.x1; x++) {
      if (!mask[r + x]) continue;
      const tx = Math.floor((x - left) * scale);
      if (tx < 0 || tx >= T) continue;
      const k = (ty * T + tx) * 4;
      const q = (r + x) * 4;
      acc[k]! += frame[q]!; acc[k + 1]! += frame[q + 1]!; acc[k + 2]! += frame[q + 2]!; acc[k + 3]!++;
    }
  }
  const cellArea = (span / T) * (span / T);
  for (let k = 0; k < T * T * 4; k += 4) {
    const n = acc[k + 3]!;
    if (!n) continue;
    out[k] = acc[k]! / n; out[k + 1] = acc[k + 1]! / n; out[k + 2] = acc[k + 2]! / n;
    out[k + 3] = Math.min(255, Math.round((255 * n) / cellArea));
  }
  return out;
}
