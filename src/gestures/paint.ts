/**
 * A small anti-aliased painter into an RGBA buffer (pixel coordinates, rows down), used to
 * render the Vitruvian model and synthetic scenes (docs/gestures.md §7). Coverage comes from
 * an approximate signed distance: cov = clamp(½ − d, 0, 1). Alongside the colours it can keep a
 * label per pixel (the shape that covers most of it), the ground truth of a rendered scene.
 */

export type Rgb = readonly [number, number, number];

export class Raster {
  readonly width: number;
  readonly height: number;
  readonly rgba: Uint8ClampedArray;
  /** Per pixel, the label of the last shape covering at least half of it (0: none). */
  readonly labels: Uint8Array | null;

  constructor(width: number, height: number, withLabels = false) {
    if (!(Number.isInteger(width) && Number.isInteger(height) && width > 0 && height > 0)) {
      throw new RangeError(`paint: bad raster size ${width}×${height}`);
    }
    this.width = width;
    this.height = height;
    this.rgba = new Uint8ClampedArray(width * height * 4);
    this.labels = withLabels ? new Uint8Array(width * height) : null;
  }

  fill(rgb: Rgb): void {
    const d = this.rgba;
    for (let p = 0; p < d.length; p += 4) {
      d[p] = rgb[0];
      d[p + 1] = rgb[1];
      d[p + 2] = rgb[2];
      d[p + 3] = 255;
    }
    this.labels?.fill(0);
  }

  /**
   * Paints a shape given by its signed distance (pixels, negative inside) over the box
   * [x0, x1) × [y0, y1), blending its colour by coverage.
   */
  shape(x0: number, y0: number, x1: number, y1: number, distance: (x: number, y: number) => number, colour: Rgb | ((x: number, y: number) => Rgb), label = 0): void {
    const xa = Math.max(0, Math.floor(x0) - 1);
    const ya = Math.max(0, Math.floor(y0) - 1);
    const xb = Math.min(this.width, Math.ceil(x1) + 1);
    const yb = Math.min(this.height, Math.ceil(y1) + 1);
    const d = this.rgba;
    const lab = this.labels;
    for (let y = ya; y < yb; y++) {
      for (let x = xa; x < xb; x++) {
        const cov = 0.5 - distance(x + 0.5, y + 0.5);
        if (cov <= 0) continue;
        const k = cov >= 1 ? 1 : cov;
        const p = (y * this.width + x) * 4;
        const rgb = typeof colour === 'function' ? colour(x + 0.5, y + 0.5) : colour;
        d[p] = d[p]! + (rgb[0] - d[p]!) * k;
        d[p + 1] = d[p + 1]! + (rgb[1] - d[p + 1]!) * k;
        d[p + 2] = d[p + 2]! + (rgb[2] - d[p + 2]!) * k;
        if (lab && k >= 0.5) lab[y * this.width + x] = label;
      }
    }
  }

  /** A filled ellipse centred at (cx, cy) with semi-axes rx (along angle) and ry, angle in radians (rows down: positive turns clockwise on screen). */
  ellipse(cx: number, cy: number, rx: number, ry: number, angle: number, rgb: Rgb | ((x: number, y: number) => Rgb), label = 0): void {
    const c = Math.cos(angle);
    const s = Math.sin(angle);
    const ex = Math.sqrt(rx * rx * c * c + ry * ry * s * s);
    const ey = Math.sqrt(rx * rx * s * s + ry * ry * c * c);
    this.shape(cx - ex, cy - ey, cx + ex, cy + ey, (x, y) => ellipseDistance(x - cx, y - cy, c, s, rx, ry), rgb, label);
  }

  /** A segment from (ax, ay) to (bx, by) thickened to radius r (round ends). */
  capsule(ax: number, ay: number, bx: number, by: number, r: number, rgb: Rgb, label = 0): void {
    const dx = bx - ax;
    const dy = by - ay;
    const len2 = dx * dx + dy * dy;
    this.shape(Math.min(ax, bx) - r, Math.min(ay, by) - r, Math.max(ax, bx) + r, Math.max(ay, by) + r, (x, y) => {
      let t = len2 > 0 ? ((x - ax) * dx + (y - ay) * dy) / len2 : 0;
      t = t < 0 ? 0 : t > 1 ? 1 : t;
      return Math.hypot(x - ax - t * dx, y - ay - t * dy) - r;
    }, rgb, label);
  }

  /** A convex polygon (vertices in either winding order). */
  polygon(points: readonly (readonly [number, number])[], rgb: Rgb, label = 0): void {
    const n = points.length;
    let area = 0;
    for (let i = 0; i < n; i++) {
      const [x0, y0] = points[i]!;
      const [x1, y1] = points[(i + 1) % n]!;
      area += x0 * y1 - x1 * y0;
    }
    const sign = area > 0 ? 1 : -1;
    // Outward unit normals and offsets of the edges: d = max over edges of n·p − o.
    const edges = points.map((p, i) => {
      const q = points[(i + 1) % n]!;
      const ex = q[0] - p[0];
      const ey = q[1] - p[1];
      const len = Math.hypot(ex, ey) || 1;
      const nx = (sign * ey) / len;
      const ny = (-sign * ex) / len;
      return [nx, ny, nx * p[0] + ny * p[1]] as const;
    });
    const xs = points.map((p) => p[0]);
    const ys = points.map((p) => p[1]);
    this.shape(Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys), (x, y) => {
      let d = -Infinity;
      for (const [nx, ny, o] of edges) d = Math.max(d, nx * x + ny * y - o);
      return d;
    }, rgb, label);
  }

  /** Adds zero-mean Gaussian noise of standard deviation sigma (0–255 units) to every channel. */
  addNoise(sigma: number, random: () => number): void {
    if (sigma <= 0) return;
    const d = this.rgba;
    for (let p = 0; p < d.length; p++) {
      if ((p & 3) === 3) continue;
      d[p] = d[p]! + sigma * gaussian(random);
    }
  }
}

/** Approximate signed distance to an ellipse (first order in the implicit function). */
function ellipseDistance(dx: number, dy: number, c: number, s: number, rx: number, ry: number): number {
  const u = dx * c + dy * s;
  const v = -dx * s + dy * c;
  const f = Math.sqrt((u * u) / (rx * rx) + (v * v) / (ry * ry));
  if (f === 0) return -Math.min(rx, ry);
  const gx = u / (rx * rx);
  const gy = v / (ry * ry);
  const g = Math.sqrt(gx * gx + gy * gy) / f;
  return (f - 1) / g;
}

/** A standard normal deviate (Box–Muller). */
export function gaussian(random: () => number): number {
  const u = Math.max(random(), 1e-12);
  return Math.sqrt(-2 * Math.log(u)) * Math.cos(2 * Math.PI * random());
}
