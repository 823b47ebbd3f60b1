/**
 * Turns the walk's planned paths into frames (docs/synthesis.md §5): each path's frames, placed
 * on the floor where the last one ended, its rotations taken from the recording (mirrored for a
 * mirrored path), and the transition smoothed over a short window — a slerp cross-fade (the
 * default, chosen by measurement: docs/synthesis.md §5.2), inertialisation, or a cut, with the
 * standing foot locked while the pose blends. The root's place and heading come straight from the placement:
 * they are continuous by construction.
 */
import { qaxis, qmul, readQuat, writeQuat, type Quat } from '../mocap/quat';
import { ease } from '../mocap/synth/math';
import { angularStep, axisAngle, decayAt, offsetDecay, slerpInto, type OffsetDecay } from './blend';
import { Placement } from './floor';
import { footJoints, lowestJoint } from './feet';
import { legsOf, reachWithLeg, type Leg } from './legReach';
import { jointPositions } from '../mocap/kinematics';
import type { Clip } from '../mocap/types';
import type { PlannedPath } from './markov';
import { TRACK } from './paths';
import type { SynthesisModel } from './model';

/** The fastest a let-go foot (legReach.ts) is moved on top of its own motion, m/s: under the skating speed (docs/synthesis.md §5.3). */
const LET_GO_MPS = 0.4;

export type BlendMethod = 'inertial' | 'slerp' | 'cut';

export interface PlayOptions {
  blend: BlendMethod;
  /** Length of the transition window, seconds. */
  blendWindow_s: number;
}

export const DEFAULT_PLAY: Readonly<PlayOptions> = Object.freeze({ blend: 'slerp', blendWindow_s: 0.05 });

/** One synthesized frame, in the recording's joints. */
export interface SynthesisFrame {
  /** joints × 4: each joint's rotation L as a Clip holds it (the root's with the figure's heading). */
  rotations: Float64Array;
  /** Root position, metres (x, height y, z). */
  root: Float64Array;
  /** Heading of the root, radians about +y. */
  heading: number;
  /** Index of the path being played (model.paths) and the frame within it. */
  path: number;
  pathFrame: number;
  /** Inside a transition window. */
  blending: boolean;
}

export function emptyFrame(model: SynthesisModel): SynthesisFrame {
  return { rotations: new Float64Array(model.source.clip.joints.length * 4), root: new Float64Array(3), heading: 0, path: -1, pathFrame: 0, blending: false };
}

export class PathPlayer {
  readonly model: SynthesisModel;
  readonly options: PlayOptions;
  private readonly nj: number;
  private readonly window: number;
  private place: Placement | null = null;
  private plan: PlannedPath | null = null;
  private pending = false;
  /** The last two frames played, in local rotations (root without heading), and root heights. */
  private last = new Float64Array(0);
  private before = new Float64Array(0);
  private lastY = 0;
  private beforeY = 0;
  private lastX = 0;
  private lastZ = 0;
  private played = 0;
  /** The root's offset from the new path's placement at the transition (floor x, z), and its decay. */
  private rootOffset: [number, number] = [0, 0];
  private rootDecay: OffsetDecay | null = null;
  // Inertialisation: per joint the offset's axis and decay; the root height's offset.
  private axes = new Float64Array(0);
  private decays: OffsetDecay[] = [];
  private yDecay: OffsetDecay | null = null;
  private ySign = 1;
  // Cross-fade: the path being faded out, played on past its end.
  private fadeFrom: { table: Float64Array; end: number; dir: number; mirrored: boolean } | null = null;
  private local: Float64Array;
  /** The last frame as shown (rotations with the heading), for the foot lock's forward kinematics. */
  private shown: Float64Array;
  /** One-frame clip over `shown` and a root position: where the feet of a shown frame are. */
  private readonly probe: Clip;
  private readonly feet: [number[], number[]];
  /** Foot lock (docs/synthesis.md §5.2): the joint held, the side, where it stands, and how strongly it is still held. */
  private lock: { joint: number; side: number; x: number; z: number } | null = null;
  /**
   * The other foot, when both stand at a transition: held where it stands by bending its leg
   * (legReach.ts) while the new path keeps it on the floor, then let go along the ease, slowly
   * enough to add less than LET_GO_MPS to its own motion. `shift`: the bend (floor x, z) when
   * let go, null while held; `since`, `span`: frames since then and of the whole let-go; `last`:
   * the bend of the last frame shown.
   */
  private second: { joint: number; side: number; x: number; z: number; shift: [number, number] | null; since: number; span: number; last: [number, number] } | null = null;
  private readonly legs: [Leg | null, Leg | null];

  constructor(model: SynthesisModel, options: Partial<PlayOptions> = {}) {
    this.model = model;
    this.options = { ...DEFAULT_PLAY, ...options };
    this.nj = model.source.clip.joints.length;
    this.window = Math.max(1, Math.round(this.options.blendWindow_s * model.source.clip.fps));
    this.local = new Float64Array(this.nj * 4);
    this.shown = new Float64Array(this.nj * 4);
    const clip = model.source.clip;
    this.probe = { ...clip, nFrames: 1, rotations: this.shown, rootPosition: new Float64Array(3), frameNumbers: Int32Array.of(1) };
    this.feet = footJoints(clip);
    this.legs = legsOf(clip);
  }

  /** World positions (metres) of the joints of the frame in `shown` with the root at x, y, z (metres). */
  private feetOf(x: number, y: number, z: number): Float32Array {
    const s = this.model.source.clip.metresPerUnit;
    const r = this.probe.rootPosition;
    r[0] = x / s; r[1] = y / s; r[2] = z / s;
    return jointPositions(this.probe, 0);
  }

  /** Starts a planned path; it continues from the end of the previous one. */
  begin(plan: PlannedPath): void {
    const path = this.model.paths[plan.path]!;
    const prev = this.plan ? this.model.paths[this.plan.path]! : null;
    this.plan = plan;
    this.place = new Placement(path, plan.turn, plan.start);
    this.pending = this.played === 0;
    this.decays = [];
    this.yDecay = null;
    this.rootDecay = null;
    this.fadeFrom = null;
    this.lock = null;
    // A foot still held from the last transition is let go from where it is held (dropping it would pop the leg).
    if (this.second && this.played > 0) this.letGo(this.second, this.second.last);
    else this.second = null;
    if (this.played === 0 || this.options.blend === 'cut') return;
    // Foot lock: the foot the old path ends standing on stays where it stands while the blend
    // changes the pose; the root moves instead (the placement already puts the new path's foot there).
    if (prev) {
      const e = prev.track.length - TRACK;
      const side = prev.track[e + 8]! > prev.track[e + 5]! ? 1 : 0;
      // The same foot the placement kept (markov.ts followingStart); held when either path stands on it.
      if (prev.track[e + 5 + 3 * side]! > 0 && Math.max(prev.track[e + 5 + 3 * side]!, path.track[5 + 3 * side]!) > 0.5) {
        const pos = this.feetOf(this.lastX, this.lastY, this.lastZ);
        const joint = lowestJoint(pos, this.nj, 0, this.feet[side]!);
        if (joint >= 0) this.lock = { joint, side, x: pos[joint * 3]!, z: pos[joint * 3 + 2]! };
        // Both feet down on either side of the transition: the other one stays too.
        const other = 1 - side;
        const held = lowestJoint(pos, this.nj, 0, this.feet[other]!);
        if (!this.second && this.lock && held >= 0 && this.legs[other] && prev.track[e + 5 + 3 * other]! > 0.5 && path.track[5 + 3 * other]! > 0) {
          this.second = { joint: held, side: other, x: pos[held * 3]!, z: pos[held * 3 + 2]!, shift: null, since: 0, span: 0, last: [0, 0] };
        }
      }
    }
    // The placement keeps the feet where they were; the root is carried from where it was onto it.
    this.rootOffset = [this.lastX - plan.start.x, this.lastZ - plan.start.z];
    this.rootDecay = offsetDecay(Math.hypot(...this.rootOffset), 0, this.window);
    const { source } = this.model;
    const table = path.mirrored ? source.poseMirror : source.pose;
    const f0 = path.frames[0]!;
    const f1 = path.frames[Math.min(1, path.frames.length - 1)]!;
    if (this.options.blend === 'slerp') {
      if (prev) {
        this.fadeFrom = {
          table: prev.mirrored ? source.poseMirror : source.pose,
          end: prev.frames[prev.frames.length - 1]!,
          dir: prev.backward ? -1 : 1,
          mirrored: prev.mirrored,
        };
      }
      return;
    }
    // Inertialisation: the offset from the new first pose to the last played, and the velocity gap.
    const nj = this.nj;
    this.axes = new Float64Array(nj * 3);
    const hasVelocity = this.played > 1;
    for (let j = 0; j < nj; j++) {
      const o = j * 4;
      const qPrev = readQuat(this.last, o);
      const qNew = readQuat(table, (f0 * nj + j) * 4);
      const off = qmul(qPrev, [qNew[0], -qNew[1], -qNew[2], -qNew[3]] as Quat);
      const { axis, angle } = axisAngle(off);
      this.axes.set(axis, j * 3);
      let v0 = 0;
      if (hasVelocity) {
        const wPrev = angularStep(this.before, o, this.last, o);
        const wNew = angularStep(table, (f0 * nj + j) * 4, table, (f1 * nj + j) * 4);
        v0 = axis[0] * (wPrev[0] - wNew[0]) + axis[1] * (wPrev[1] - wNew[1]) + axis[2] * (wPrev[2] - wNew[2]);
      }
      this.decays.push(offsetDecay(angle, v0, this.window));
    }
    const y0 = this.lastY - this.rootHeight(f0, path.mirrored);
    const vy = hasVelocity ? (this.lastY - this.beforeY) - (this.rootHeight(f1, path.mirrored) - this.rootHeight(f0, path.mirrored)) : 0;
    this.ySign = y0 < 0 ? -1 : 1;
    this.yDecay = offsetDecay(Math.abs(y0), this.ySign * vy, this.window);
  }

  /** Root height (metres) at recording frame f of a path played as recorded or mirrored (the mirror image stands on the floor too). */
  private rootHeight(f: number, mirrored: boolean): number {
    const { source } = this.model;
    return source.state.rootY[f]! + (mirrored ? source.mirrorLift : 0);
  }

  /** Starts letting a held foot go from the bend `shift`, slowly enough that it adds less than a skating speed (the ease peaks at 1.875× its mean). */
  private letGo(h: NonNullable<PathPlayer['second']>, shift: [number, number]): void {
    if (h.shift !== null) return;
    h.shift = shift;
    h.since = 0;
    h.span = Math.max(this.window, Math.ceil((1.875 * Math.hypot(...shift) * this.model.source.clip.fps) / LET_GO_MPS));
  }

  /** Bends the second held foot's leg in the shown frame: onto its foothold while `planted`, then letting go. */
  private holdSecond(rotations: Float64Array, root: Float64Array, planted: boolean): void {
    const h = this.second!;
    const pos = this.feetOf(root[0]!, root[1]!, root[2]!);
    if (h.shift === null && !planted) this.letGo(h, [h.x - pos[h.joint * 3]!, h.z - pos[h.joint * 3 + 2]!]);
    let dx: number, dz: number;
    if (h.shift === null) {
      dx = h.x - pos[h.joint * 3]!;
      dz = h.z - pos[h.joint * 3 + 2]!;
    } else {
      h.since++;
      const w = 1 - ease(h.since / h.span);
      dx = w * h.shift[0];
      dz = w * h.shift[1];
      if (w <= 0) this.second = null;
    }
    h.last = [dx, dz];
    if (dx === 0 && dz === 0) return;
    reachWithLeg(this.model.source.clip, this.legs[h.side]!, rotations, pos, [dx, 0, dz]);
    this.shown.set(rotations);
  }

  /** Where the current path's root stands on the floor now (its placement, with what a foot lock added). */
  placed(): { x: number; z: number } | null {
    return this.place ? { x: this.place.x, z: this.place.z } : null;
  }

  /** Writes the next frame of the current path into `out`; false when the path has no frames left. */
  nextFrame(out: SynthesisFrame): boolean {
    const place = this.place;
    if (!place || !this.plan) return false;
    if (this.pending) this.pending = false;
    else if (place.done) return false;
    else place.advance();
    const k = place.k;
    const path = place.path;
    const { source } = this.model;
    const nj = this.nj;
    const src = path.frames[k]!;
    const table = path.mirrored ? source.poseMirror : source.pose;
    const local = this.local;
    let y = this.rootHeight(src, path.mirrored);
    let blending = false;
    let carry = 0;
    if (this.decays.length && k > 0) {
      for (let j = 0; j < nj; j++) {
        const d = this.decays[j]!;
        const x = decayAt(d, k);
        const qNew = readQuat(table, (src * nj + j) * 4);
        if (x === 0) { writeQuat(local, j * 4, qNew); continue; }
        blending = true;
        const h = x / 2;
        const s = Math.sin(h);
        const a = this.axes;
        writeQuat(local, j * 4, qmul([Math.cos(h), a[j * 3]! * s, a[j * 3 + 1]! * s, a[j * 3 + 2]! * s], qNew));
      }
      if (this.yDecay) y += this.ySign * decayAt(this.yDecay, k);
      if (this.rootDecay && this.rootDecay.x0 > 0) carry = decayAt(this.rootDecay, k) / this.rootDecay.x0;
    } else if (this.fadeFrom && k > 0 && k <= this.window) {
      blending = k < this.window;
      const f = this.fadeFrom;
      const c = Math.min(source.clip.nFrames - 1, Math.max(0, f.end + f.dir * k));
      const w = ease(k / this.window);
      for (let j = 0; j < nj; j++) slerpInto(f.table, (c * nj + j) * 4, table, (src * nj + j) * 4, w, local, j * 4);
      y = (1 - w) * this.rootHeight(c, f.mirrored) + w * y;
      carry = 1 - w;
    } else {
      local.set(table.subarray(src * nj * 4, (src + 1) * nj * 4));
    }
    // Keep the last two frames for the next transition's velocities.
    if (this.last.length !== local.length) { this.last = new Float64Array(local.length); this.before = new Float64Array(local.length); }
    const t = this.before;
    this.before = this.last;
    this.last = t;
    this.last.set(local);
    this.beforeY = this.lastY;
    this.lastY = y;
    this.played++;

    out.rotations.set(local);
    const r = source.root * 4;
    writeQuat(out.rotations, r, qmul(qaxis(1, place.heading), readQuat(local, r)));
    this.shown.set(out.rotations);
    out.root[0] = place.x;
    out.root[1] = y;
    out.root[2] = place.z;
    const lock = this.lock;
    if (lock && k > 0) {
      // Held while the blend changes the pose and the new path keeps that foot on the floor;
      // then the offset it needed stays in the placement (no glide back: a gliding root drags
      // both feet), and the walk plans on from where the figure really is.
      const pos = this.feetOf(place.x, y, place.z);
      const ex = lock.x - pos[lock.joint * 3]!;
      const ez = lock.z - pos[lock.joint * 3 + 2]!;
      out.root[0] += ex;
      out.root[2] += ez;
      if (!(path.track[TRACK * k + 5 + 3 * lock.side]! > 0) || !blending) {
        place.x += ex;
        place.z += ez;
        this.lock = null;
        // The lock already carried the root from where it was: nothing is left to glide off.
        this.rootOffset = [0, 0];
      }
    } else if (!lock || k === 0) {
      out.root[0] += carry * this.rootOffset[0];
      out.root[2] += carry * this.rootOffset[1];
    }
    if (this.second && k > 0) this.holdSecond(out.rotations, out.root, path.track[TRACK * k + 5 + 3 * this.second.side]! > 0);
    this.lastX = out.root[0];
    this.lastZ = out.root[2];
    out.heading = place.heading;
    out.path = this.plan.path;
    out.pathFrame = k;
    out.blending = blending;
    return true;
  }
}
