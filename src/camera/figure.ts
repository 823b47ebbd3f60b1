/**
 * A synthetic performer: a front-facing figure (head, trunk, legs, two arms) drawn on a static
 * background. Tests, the bench and the end-to-end fake webcam use it because its mask, area
 * and centroid are known exactly, and because equal arm angles give an exactly
 * mirror-symmetric mask (the pose a Z*_ii = 1 must detect).
 */

export interface FigurePose {
  /** Body axis, in pixels (an integer or half-integer keeps a symmetric pose exactly symmetric). */
  x: number;
  /** Top of the head, in pixels. */
  top: number;
  /** Height of the figure in pixels (head to feet). */
  height: number;
  /** Arm angles in degrees above horizontal (−90 = hanging down), for the arm on the image's left and right. */
  armLeft: number;
  armRight: number;
}

interface Shape {
  (u: number, v: number): boolean;
}

/** Distance test to a segment of half-width r. */
function capsule(ax: number, ay: number, bx: number, by: number, r: number): Shape {
  const dx = bx - ax, dy = by - ay;
  const len2 = dx * dx + dy * dy;
  return (u, v) => {
    let t = len2 ? ((u - ax) * dx + (v - ay) * dy) / len2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    const ex = u - (ax + t * dx), ey = v - (ay + t * dy);
    return ex * ex + ey * ey <= r * r;
  };
}

export type FigurePart = 0 | 1 | 2 | 3 | 4; // none, head, trunk, legs, arm

/**
 * Which part of the figure covers the pixel centre (x + ½, y + ½): 0 none, 1 head, 2 trunk,
 * 3 legs, 4 arms. Symmetric parts are tested on |u| so equal arm angles mirror exactly.
 */
export function figurePartAt(pose: FigurePose, x: number, y: number): FigurePart {
  const s = pose.height / 300;
  const u = x + 0.5 - pose.x;
  const v = y + 0.5 - pose.top;
  const au = Math.abs(u);
  // Head: a disc.
  const hr = 22 * s;
  if (au * au + (v - hr) * (v - hr) <= hr * hr) return 1;
  // Trunk: neck to hips.
  if (v >= 2 * hr - 2 * s && v < 170 * s && au < 30 * s) return 2;
  // Legs: two columns with a gap.
  if (v >= 165 * s && v < 300 * s && au >= 4 * s && au < 26 * s) return 3;
  // Arms from the shoulders; the arm on the image's right is tested in (u, v), the left in (−u, v).
  const arm = u >= 0 ? pose.armRight : pose.armLeft;
  const a = (arm * Math.PI) / 180;
  const L = 105 * s;
  const sx = 28 * s, sy = 58 * s;
  if (capsuleTest(au, v, sx, sy, sx + L * Math.cos(a), sy - L * Math.sin(a), 9 * s)) return 4;
  return 0;
}

function capsuleTest(u: number, v: number, ax: number, ay: number, bx: number, by: number, r: number): boolean {
  return capsule(ax, ay, bx, by, r)(u, v);
}

/** The figure's 0/1 mask. */
export function figureMask(pose: FigurePose, width: number, height: number, out = new Uint8Array(width * height)): Uint8Array {
  const s = pose.height / 300;
  // Only the box that can hold the figure is visited.
  const x0 = Math.max(0, Math.floor(pose.x - 150 * s)), x1 = Math.min(width, Math.ceil(pose.x + 150 * s));
  const y0 = Math.max(0, Math.floor(pose.top - 110 * s)), y1 = Math.min(height, Math.ceil(pose.top + 301 * s));
  out.fill(0);
  for (let y = y0; y < y1; y++) {
    for (let x = x0; x < x1; x++) if (figurePartAt(pose, x, y)) out[y * width + x] = 1;
  }
  return out;
}

/** A deterministic, static, mildly textured background (RGBA). */
export function backgroundImage(width: number, height: number): Uint8ClampedArray {
  const out = new Uint8ClampedArray(width * height * 4);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const q = (y * width + x) * 4;
      // A wall lit from the left with a floor below and a few panels: texture the figure crosses.
      const floor = y > height * 0.82;
      const panel = !floor && ((Math.floor(x / (width / 8)) + Math.floor(y / (height / 6))) % 2 === 0);
      const light = 1 - 0.25 * (x / width);
      const base = floor ? [150, 140, 120] : panel ? [205, 200, 190] : [190, 192, 198];
      out[q] = base[0]! * light;
      out[q + 1] = base[1]! * light;
      out[q + 2] = base[2]! * light;
      out[q + 3] = 255;
    }
  }
  return out;
}

const PART_COLOUR: Record<Exclude<FigurePart, 0>, [number, number, number]> = {
  1: [120, 80, 60],  // head (dark hair/skin)
  2: [30, 50, 120],  // shirt
  3: [40, 40, 50],   // trousers
  4: [30, 50, 120],  // sleeves
};

/**
 * A camera frame: the figure drawn over the background, plus sensor noise of ±`noise` grey
 * levels from a seeded generator (deterministic per `seed`).
 */
export function figureFrame(pose: FigurePose | null, width: number, height: number, background: Uint8ClampedArray, noise = 3, seed = 1): Uint8ClampedArray {
  const out = new Uint8ClampedArray(background);
  if (pose) {
    const s = pose.height / 300;
    const x0 = Math.max(0, Math.floor(pose.x - 150 * s)), x1 = Math.min(width, Math.ceil(pose.x + 150 * s));
    const y0 = Math.max(0, Math.floor(pose.top - 110 * s)), y1 = Math.min(height, Math.ceil(pose.top + 301 * s));
    for (let y = y0; y < y1; y++) {
      for (let x = x0; x < x1; x++) {
        const part = figurePartAt(pose, x, y);
        if (!part) continue;
        const c = PART_COLOUR[part];
        const q = (y * width + x) * 4;
        out[q] = c[0]; out[q + 1] = c[1]; out[q + 2] = c[2];
      }
    }
  }
  if (noise > 0) {
    let state = (seed * 2654435761) >>> 0 || 1;
    for (let q = 0; q < out.length; q += 4) {
      state ^= state << 13; state >>>= 0;
      state ^= state >>> 17;
      state ^= state << 5; state >>>= 0;
      const n = (state % (2 * noise + 1)) - noise;
      out[q] = out[q]! + n; out[q + 1] = out[q + 1]! + n; out[q + 2] = out[q + 2]! + n;
    }
  }
  return out;
}

/**
 * The test performance: empty scene, then both arms raised and lowered together while the
 * figure sways sideways, then one arm only (the other hanging). Returns the pose at frame k,
 * null while the scene is empty.
 */
export interface Performance {
  width: number;
  height: number;
  fps: number;
  emptyFrames: number;
  symmetricFrames: number;
  oneArmFrames: number;
  /**
   * Walking toward and away from the camera as well: how far the feet's row rises and falls in
   * the picture (a share of its height; a 6 s period, starting away from the camera), as a
   * distant camera looking down on a flat floor sees it: its height in the picture is
   * proportional to its feet's distance below the horizon, which lies two picture heights above
   * the picture, so the figure shrinks only a little as it goes (3 % for a rise of 8 %).
   * 0 or absent: it stays at one distance.
   */
  depth?: number;
}

/** The horizon of the performer's floor, as a share of the picture's height from the top (above it). */
const HORIZON = -2;

export function performancePose(p: Performance, k: number): FigurePose | null {
  if (k < p.emptyFrames) return null;
  const t = (k - p.emptyFrames) / p.fps;
  let figH = Math.round(p.height * 0.66);
  // Sway of ±12 % of the width with a 4 s period; whole pixels keep symmetric poses exact.
  const x = Math.round(p.width / 2 + p.width * 0.12 * Math.sin((2 * Math.PI * t) / 4));
  let top = Math.round(p.height * 0.12);
  if (p.depth) {
    const feet0 = top + figH;
    const feet = Math.round(feet0 - p.depth * p.height * Math.sin((2 * Math.PI * t) / 6));
    figH = Math.round((figH * (feet - HORIZON * p.height)) / (feet0 - HORIZON * p.height));
    top = feet - figH;
  }
  if (k < p.emptyFrames + p.symmetricFrames) {
    // Both arms together: −60° … +60°, 2 s period.
    const a = 60 * Math.sin((2 * Math.PI * t) / 2);
    return { x, top, height: figH, armLeft: a, armRight: a };
  }
  const t1 = (k - p.emptyFrames - p.symmetricFrames) / p.fps;
  // One arm up and waving between 20° and 80°; the other hangs at −70°.
  return { x, top, height: figH, armLeft: -70, armRight: 50 + 30 * Math.sin((2 * Math.PI * t1) / 1.5) };
}
