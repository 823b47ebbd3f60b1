/**
 * Does playback pop? (docs/synthesis.md §5.3) Two measures, each compared with the recording's
 * own paths: the largest per-frame joint-angle jump (over the body state's joints, the angle
 * between a joint's rotation in one frame and the next), and foot skating — the share of frames
 * in which a foot under 5 cm high moves horizontally faster than 0.5 m/s.
 */
import type { Clip } from '../mocap/types';
import { jointPositions } from '../mocap/kinematics';
import { footJoints, floorHeight, lowestJoint } from './feet';
import type { SynthesisModel } from './model';
import { bodyState } from '../mocap/state';

/** Per frame f ≥ 1: the largest angle (degrees) any joint of Ψ turns from frame f − 1 (0 at f = 0). */
export function frameJumps(psi: Float64Array, joints: number): Float64Array {
  const n = psi.length / (joints * 4);
  const out = new Float64Array(n);
  for (let f = 1; f < n; f++) {
    let worst = 0;
    for (let k = 0; k < joints; k++) {
      const a = (f * joints + k) * 4;
      const b = a - joints * 4;
      const dot = Math.abs(psi[a]! * psi[b]! + psi[a + 1]! * psi[b + 1]! + psi[a + 2]! * psi[b + 2]! + psi[a + 3]! * psi[b + 3]!);
      worst = Math.max(worst, 2 * Math.acos(Math.min(1, dot)));
    }
    out[f] = (worst * 180) / Math.PI;
  }
  return out;
}

/**
 * The largest per-frame jump (degrees) of a synthesized clip over the frames around each
 * transition (`transitions`: the frames at which paths start).
 */
export function maxTransitionJumpDeg(clip: Clip, transitions: readonly number[]): number {
  const st = bodyState(clip);
  const jumps = frameJumps(st.psi as Float64Array, st.joints.length);
  let worst = 0;
  for (const f of transitions) for (let k = f - 1; k <= f + 1; k++) if (k > 0 && k < jumps.length) worst = Math.max(worst, jumps[k]!);
  return worst;
}

/** Clip frames f whose step from f − 1 lies inside one of the model's paths (playing order is irrelevant). */
export function pathSteps(model: SynthesisModel): number[] {
  const steps = new Set<number>();
  for (const p of model.paths) {
    const a = Math.min(p.frames[0]!, p.frames[p.frames.length - 1]!);
    const b = Math.max(p.frames[0]!, p.frames[p.frames.length - 1]!);
    for (let f = a + 1; f <= b; f++) steps.add(f);
  }
  return [...steps].sort((x, y) => x - y);
}

/**
 * The recording's own steps that a walk played, in playing order (frame f: the step from f − 1;
 * a backward play steps the same frames): foot skating measured over these in the recording is
 * what replaying that material skates by itself, before anything the synthesis adds.
 */
export function playedSteps(played: readonly { path: { frames: Int32Array } }[]): number[] {
  const steps: number[] = [];
  for (const { path } of played) {
    const fr = path.frames;
    for (let i = 1; i < fr.length; i++) steps.push(Math.max(fr[i]!, fr[i - 1]!));
  }
  return steps;
}

/** The recording's largest per-frame jump within the model's paths, degrees. */
export function sourceMaxJumpDeg(model: SynthesisModel): number {
  const s = model.source.state;
  const jumps = frameJumps(s.psi, s.joints.length);
  let worst = 0;
  for (const f of pathSteps(model)) worst = Math.max(worst, jumps[f]!);
  return worst;
}

export interface SkateOptions {
  /** Floor height (metres); default: the 1st percentile of the lowest foot point over the clip. */
  floorY?: number;
  /** A foot counts when its lowest point is below this height above the floor (metres). */
  height_m: number;
  /** … and that point moves horizontally faster than this (m/s). */
  speed_mps: number;
}

export const SKATE: Readonly<SkateOptions> = Object.freeze({ height_m: 0.05, speed_mps: 0.5 });

/**
 * Per frame f ≥ 1 (the step from f − 1), whether a foot skates: its lowest point is under the
 * height above the floor and, followed from the frame before, moves horizontally faster than
 * the speed (frame 0: never).
 */
export function skatingFrames(clip: Clip, options: Partial<SkateOptions> = {}, positions: Float32Array = jointPositions(clip)): Uint8Array {
  const o = { ...SKATE, ...options };
  const floor = o.floorY ?? floorHeight(clip, positions);
  const feet = footJoints(clip);
  const nj = clip.joints.length;
  const out = new Uint8Array(clip.nFrames);
  for (let f = 1; f < clip.nFrames; f++) {
    for (const foot of feet) {
      const low = lowestJoint(positions, nj, f, foot);
      if (low < 0 || positions[(f * nj + low) * 3 + 1]! - floor >= o.height_m) continue;
      const a = (f * nj + low) * 3;
      const b = ((f - 1) * nj + low) * 3;
      if (Math.hypot(positions[a]! - positions[b]!, positions[a + 2]! - positions[b + 2]!) * clip.fps > o.speed_mps) out[f] = 1;
    }
  }
  return out;
}

/** Share of the steps (frame f: the step from f − 1; default every frame after the first) flagged in `skating`. */
export function skatingShare(skating: Uint8Array, steps?: readonly number[]): number {
  if (!steps) {
    let n = 0;
    for (let f = 1; f < skating.length; f++) n += skating[f]!;
    return skating.length > 1 ? n / (skating.length - 1) : 0;
  }
  let n = 0;
  for (const f of steps) n += skating[f]!;
  return steps.length ? n / steps.length : 0;
}

/**
 * Foot skating: the share of the frames `steps` (default every frame after the first, the clip
 * as recorded) in which a foot skates (`skatingFrames`).
 */
export function footSkate(clip: Clip, options: Partial<SkateOptions> = {}, steps?: number[], positions: Float32Array = jointPositions(clip)): number {
  return skatingShare(skatingFrames(clip, options, positions), steps);
}
