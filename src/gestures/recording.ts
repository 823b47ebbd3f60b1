/**
 * A recording of gesture states and its Z/Z* plot (docs/gestures.md §16), pure: the live page
 * appends each frame's Ψ (frames with a state only) and its time; the recording keeps them all,
 * and the rolling window of Z and Z* (cosines, docs/gestures.md §6) in the same ring layout the
 * camera's body images use (src/camera/raster.ts), so the camera's live triangle draws it.
 * Appending frame f computes one row: Z_fj and Z*_fj for the j of the window before it.
 */
import { windowPairOf, type WindowView } from '../camera/raster';
import { bodyImageInput } from '../camera/graph';
import type { MotionInput } from '../graph';
import { GESTURE_STATE_LENGTH, gestureSimilarity, mirrorGestureState } from './particles';

const L = GESTURE_STATE_LENGTH;

/**
 * Z levels that play the roles of the mocap thresholds for gesture states (docs/gestures.md
 * §16). On the rendered HELLO footage the states of one held sign have Z ≥ 0.965 with each
 * other and those of different signs Z ≤ 0.77; the closest two signs of the alphabet have
 * Z = 0.92. So "proximate" and "one cluster" are 0.94, "still" 0.96, symmetric Z*_ii ≥ 0.95.
 */
export const GESTURE_GRAPH_LEVELS = Object.freeze({ proximity: 0.94, symmetric: 0.95, stillness: 0.96, cluster: 0.94 });
export const GESTURE_WINDOW_MAX = 900;
/** Frames a recording's motion graph is read on at most; longer recordings are sampled evenly. */
export const GESTURE_GRAPH_FRAMES = 900;

export class GestureRecording {
  readonly maxFrames: number;
  private states = new Float64Array(0);
  /** Ψ* of each frame, kept so that every Z* is one cosine. */
  private mirrored = new Float64Array(0);
  private times: number[] = [];
  private win: number;
  private ringZ: Float32Array;
  private ringZs: Float32Array;
  private ringEnd = -1;

  constructor(opts: { window?: number; maxFrames?: number } = {}) {
    this.maxFrames = opts.maxFrames ?? 18_000;
    this.win = clampWindow(opts.window ?? 150);
    this.ringZ = new Float32Array(this.win * this.win);
    this.ringZs = new Float32Array(this.win * this.win);
  }

  get length(): number { return this.times.length; }
  get window(): number { return this.win; }
  get full(): boolean { return this.times.length >= this.maxFrames; }

  reset(): void {
    this.times = [];
    this.ringEnd = -1;
    this.ringZ.fill(0);
    this.ringZs.fill(0);
  }

  /** Ψ of frame f (a view). */
  state(f: number): Float64Array {
    if (!(f >= 0 && f < this.times.length)) throw new RangeError(`gesture recording: no frame ${f} (have ${this.times.length})`);
    return this.states.subarray(f * L, f * L + L);
  }

  /** Seconds since the recording's first frame. */
  time(f: number): number {
    const t = this.times[f];
    if (t === undefined) throw new RangeError(`gesture recording: no frame ${f} (have ${this.times.length})`);
    return t - this.times[0]!;
  }

  /** Appends a frame's Ψ (15 numbers) at `seconds`; returns its index. */
  append(psi: ArrayLike<number>, seconds: number): number {
    if (psi.length !== L) throw new RangeError(`gesture recording: a state has ${L} numbers, not ${psi.length}`);
    if (this.full) throw new RangeError(`gesture recording: full (${this.maxFrames} frames)`);
    const f = this.times.length;
    if ((f + 1) * L > this.states.length) {
      const grow = (a: Float64Array) => { const b = new Float64Array(Math.max(64, 2 * (f + 1)) * L); b.set(a); return b; };
      this.states = grow(this.states);
      this.mirrored = grow(this.mirrored);
    }
    for (let i = 0; i < L; i++) this.states[f * L + i] = psi[i]!;
    mirrorGestureState(psi, this.mirrored.subarray(f * L, f * L + L));
    this.times.push(seconds);
    if (this.ringEnd === f - 1) this.pushRow(f);
    return f;
  }

  /** Z and Z* of frames i and j: cos(Ψ_i, Ψ_j) and cos(Ψ_i, Ψ_j*). */
  pair(i: number, j: number): { z: number; zStar: number } {
    const a = this.state(i);
    this.state(j);
    return { z: gestureSimilarity(a, this.states.subarray(j * L, j * L + L)), zStar: gestureSimilarity(a, this.mirrored.subarray(j * L, j * L + L)) };
  }

  private pushRow(f: number): void {
    const W = this.win;
    const r = (f % W) * W;
    for (let j = Math.max(0, f - W + 1); j <= f; j++) {
      const p = this.pair(f, j);
      this.ringZ[r + (j % W)] = p.z;
      this.ringZs[r + (j % W)] = p.zStar;
    }
    this.ringEnd = f;
  }

  /** The window shows frames up to `end`; recomputes its square when it moved. */
  showUpTo(end: number): void {
    const e = Math.max(-1, Math.min(this.times.length - 1, Math.floor(end)));
    if (e === this.ringEnd) return;
    const W = this.win;
    this.ringEnd = -1;
    for (let f = Math.max(0, e - W + 1); f <= e; f++) this.pushRow(f);
    this.ringEnd = e;
  }

  setWindow(frames: number): void {
    const W = clampWindow(frames);
    if (W === this.win) return;
    this.win = W;
    this.ringZ = new Float32Array(W * W);
    this.ringZs = new Float32Array(W * W);
    const e = this.ringEnd;
    this.ringEnd = -2;
    this.showUpTo(e);
  }

  /** The ring and its geometry, for the camera's live raster (src/camera/raster.ts). */
  windowView(): WindowView {
    return { ringZ: this.ringZ, ringZs: this.ringZs, window: this.win, end: this.ringEnd };
  }

  /** Z and Z* of frames i, j inside the shown window; null outside it. */
  windowPair(i: number, j: number): { z: number; zStar: number } | null {
    return windowPairOf(this.windowView(), i, j);
  }

  /** Frames a second so far (from the frame times). */
  fps(): number {
    const n = this.times.length;
    if (n < 2) return 30;
    const dt = this.times[n - 1]! - this.times[0]!;
    return dt > 0 ? (n - 1) / dt : 30;
  }

  /**
   * The motion graph's input (src/graph): D = 1 − Z, D* = 1 − Z* of every frame, or of every
   * k-th when the recording is longer than `maxFrames`; frames 1-based as everywhere in src/graph.
   */
  graphInput(maxFrames = GESTURE_GRAPH_FRAMES): MotionInput {
    const n0 = this.times.length;
    const step = Math.max(1, Math.ceil(n0 / maxFrames));
    const n = Math.ceil(n0 / step);
    const z = new Float32Array(n * n), zs = new Float32Array(n * n);
    for (let a = 0; a < n; a++) {
      for (let b = 0; b < n; b++) {
        const p = this.pair(a * step, b * step);
        z[a * n + b] = p.z;
        zs[a * n + b] = p.zStar;
      }
    }
    return bodyImageInput(z, zs, n, this.fps() / step, step);
  }
}

function clampWindow(n: number): number {
  return Math.max(10, Math.min(GESTURE_WINDOW_MAX, Math.round(n)));
}
