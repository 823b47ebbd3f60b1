/**
 * Placing a path on the floor (docs/synthesis.md §5): each path starts where the last one ended,
 * turned so that its starting heading is the figure's (a 2D rigid transform: a rotation about
 * the vertical and a translation on the floor), and may be bent by an added turn spread evenly
 * over its frames, so the figure curves through it instead of spinning on the spot; the bend
 * turns the body about the point it stands on (the feet on the floor), so planted feet stay put.
 *
 * Headings are radians about +y; heading 0 faces +z and a positive heading turns toward +x (the
 * subject's left). A body-frame vector (x sideways, z forward) seen at heading h is, on the floor,
 * (c x + s z, −s x + c z) with c = cos h, s = sin h.
 */
import { TRACK, type SynthesisPath } from './paths';

export interface FloorPose {
  x: number;
  z: number;
  heading: number;
}

/** A body-frame vector (bx sideways, bz forward) on the floor when facing `heading`. */
export function onFloor(heading: number, bx: number, bz: number): [number, number] {
  const c = Math.cos(heading);
  const s = Math.sin(heading);
  return [c * bx + s * bz, -s * bx + c * bz];
}

/** A floor vector in the body frame of `heading` (the inverse of onFloor). */
export function inBody(heading: number, x: number, z: number): [number, number] {
  const c = Math.cos(heading);
  const s = Math.sin(heading);
  return [c * x - s * z, s * x + c * z];
}

/** Wraps an angle into (−π, π]. */
export function wrapAngle(a: number): number {
  return a - 2 * Math.PI * Math.ceil((a - Math.PI) / (2 * Math.PI));
}

/**
 * A path placed from `start` with the added turn `turn` (radians over the whole path): the root's
 * floor pose frame by frame. Frame 0 is `start` itself.
 */
export class Placement {
  readonly path: SynthesisPath;
  readonly turn: number;
  readonly start: FloorPose;
  /** Frame index within the path and the root's floor pose there. */
  k = 0;
  x: number;
  z: number;
  heading: number;
  /** Added turn so far (radians) at each frame of the path. */
  private readonly bend: Float64Array;

  constructor(path: SynthesisPath, turn: number, start: FloorPose) {
    this.path = path;
    this.turn = turn;
    this.start = start;
    this.x = start.x;
    this.z = start.z;
    this.heading = start.heading;
    this.bend = bendSchedule(path, turn);
  }

  get done(): boolean {
    return this.k >= this.path.frames.length - 1;
  }

  /** Moves to the next frame. */
  advance(): void {
    const t = this.path.track;
    const m = ++this.k;
    const o = TRACK * m;
    const bx = t[o]! - t[o - TRACK]!;
    const bz = t[o + 1]! - t[o - TRACK + 1]!;
    const before = this.bend[m - 1]!;
    const after = this.bend[m]!;
    // The step's displacement, turned by the start heading and the bend so far (at mid-step).
    const [dx, dz] = onFloor(this.start.heading + (before + after) / 2, bx, bz);
    this.x += dx;
    this.z += dz;
    this.heading = this.start.heading + t[o + 2]! + after;
    const w = t[o + 5]! + t[o + 8]!;
    if (after !== before && w > 0) {
      // The bend turns the body about the feet on the floor (weighted by how firmly): that point
      // stays, the root moves.
      const sx = (t[o + 3]! * t[o + 5]! + t[o + 6]! * t[o + 8]!) / w;
      const sz = (t[o + 4]! * t[o + 5]! + t[o + 7]! * t[o + 8]!) / w;
      const [px, pz] = onFloor(this.heading - (after - before), sx, sz);
      const [qx, qz] = onFloor(this.heading, sx, sz);
      this.x += px - qx;
      this.z += pz - qz;
    }
  }
}

/**
 * When the added turn happens along a path: while one foot stands and the other is off the
 * floor, as a person turns on the stance foot (with both feet down, turning the body would drag
 * one of them); evenly over the path when it never stands on one foot. Cumulative, per frame.
 */
export function bendSchedule(path: SynthesisPath, turn: number): Float64Array {
  const n = path.frames.length;
  const out = new Float64Array(n);
  if (turn === 0 || n < 2) return out;
  const t = path.track;
  const u = new Float64Array(n);
  let sum = 0;
  for (let k = 1; k < n; k++) {
    const l = t[TRACK * k + 5]!;
    const r = t[TRACK * k + 8]!;
    u[k] = Math.abs(l - r) * Math.max(l, r);
    sum += u[k]!;
  }
  for (let k = 1; k < n; k++) out[k] = out[k - 1]! + turn * (sum > 1e-6 ? u[k]! / sum : 1 / (n - 1));
  return out;
}

/** The floor pose at the end of `path` played from `start` with the added turn `turn`. */
export function endPose(path: SynthesisPath, turn: number, start: FloorPose): FloorPose {
  if (turn === 0) {
    const [dx, dz] = onFloor(start.heading, path.move[0], path.move[1]);
    return { x: start.x + dx, z: start.z + dz, heading: start.heading + path.turn };
  }
  const p = new Placement(path, turn, start);
  while (!p.done) p.advance();
  return { x: p.x, z: p.z, heading: p.heading };
}
