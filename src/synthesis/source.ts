/**
 * The recording as material for synthesis (docs/synthesis.md §2): every frame's joint rotations
 * with the heading taken out of the root, the same mirrored (W on every joint), and the root's
 * track on the floor. Paths are played from these tables, placed anywhere on the floor.
 */
import type { Clip } from '../mocap/types';
import { bodyState, type BodyState } from '../mocap/state';
import { qaxis, qmirror, qmul, readQuat, writeQuat } from '../mocap/quat';
import { jointPositions } from '../mocap/kinematics';
import { floorHeight, footholds } from './feet';
import { skatingFrames } from './measures';

export interface SynthesisSource {
  clip: Clip;
  /** Ψ, heading (unwrapped, radians about +y), root on the floor and height (metres). */
  state: BodyState;
  /** Index of the root joint in `clip.joints`. */
  root: number;
  /** nFrames × joints × 4: each joint's L, the root's without its heading (t⁻¹ · q_root). */
  pose: Float64Array;
  /** The same for W: each joint takes its twin's rotation, mirrored (w, x, −y, −z). */
  poseMirror: Float64Array;
  /** Clip joint index of each Ψ joint (state.joints order). */
  psiJoints: Int32Array;
  /** Per frame and foot (left, right): where it stands relative to the root in its heading frame (x, z; metres) and how firmly (0–1). */
  footholds: Float64Array;
  /** Height of the recording's floor (metres; docs/synthesis.md §5.3): the synthesized figure walks on it. */
  floorY: number;
  /** Per frame f ≥ 1, whether a foot skates on the step from f − 1, on the recording's floor (docs/synthesis.md §5.3). */
  skating: Uint8Array;
  /**
   * How far the mirror image's root is raised (metres; negative: lowered) so that it stands on
   * the recording's floor: a subject's legs are not twins to the millimetre, and a leg given its
   * twin's rotations reaches a little higher or lower.
   */
  mirrorLift: number;
  /** `skating` for the mirror image (W on every joint, x → −x), standing on the floor as played. */
  skatingMirror: Uint8Array;
}

export function synthesisSource(clip: Clip, state: BodyState = bodyState(clip)): SynthesisSource {
  if (state.nFrames !== clip.nFrames) throw new RangeError(`synthesis: the body state has ${state.nFrames} frames, the clip ${clip.nFrames}`);
  const nj = clip.joints.length;
  const root = clip.joints.findIndex((j) => j.parent < 0);
  if (root < 0) throw new RangeError(`${clip.name}: no root joint`);
  const pose = Float64Array.from(clip.rotations);
  for (let f = 0; f < clip.nFrames; f++) {
    const o = (f * nj + root) * 4;
    // The same heading the body state removed (its fallback for an upside-down pelvis included).
    writeQuat(pose, o, qmul(qaxis(1, -state.heading[f]!), readQuat(pose, o)));
  }
  const poseMirror = new Float64Array(pose.length);
  for (let f = 0; f < clip.nFrames; f++) {
    for (let j = 0; j < nj; j++) {
      writeQuat(poseMirror, (f * nj + j) * 4, qmirror(readQuat(pose, (f * nj + clip.joints[j]!.twin) * 4)));
    }
  }
  const byCanonical = new Map<string, number>();
  clip.joints.forEach((j, i) => { if (j.canonical && !byCanonical.has(j.canonical)) byCanonical.set(j.canonical, i); });
  const psiJoints = Int32Array.from(state.joints, (name) => byCanonical.get(name)!);
  const positions = jointPositions(clip);
  const floorY = floorHeight(clip, positions);
  const mirror = mirrorClip(clip, state, root, poseMirror);
  const mirrorPositions = jointPositions(mirror);
  const mirrorFloor = floorHeight(mirror, mirrorPositions);
  return {
    clip, state, root, pose, poseMirror, psiJoints,
    footholds: footholds(clip, state.heading, positions),
    floorY,
    skating: skatingFrames(clip, { floorY }, positions),
    mirrorLift: floorY - mirrorFloor,
    skatingMirror: skatingFrames(mirror, { floorY: mirrorFloor }, mirrorPositions),
  };
}

/** The recording's mirror image as a clip: W on every joint, the heading negated and the root's x too. */
function mirrorClip(clip: Clip, state: BodyState, root: number, poseMirror: Float64Array): Clip {
  const nj = clip.joints.length;
  const rotations = Float64Array.from(poseMirror);
  const rootPosition = Float64Array.from(clip.rootPosition);
  for (let f = 0; f < clip.nFrames; f++) {
    const o = (f * nj + root) * 4;
    writeQuat(rotations, o, qmul(qaxis(1, -state.heading[f]!), readQuat(rotations, o)));
    rootPosition[3 * f] = -rootPosition[3 * f]!;
  }
  return { ...clip, rotations, rootPosition };
}

/** Index into the clip of a 1-based file frame (AMC frame number, BVH row), or −1 outside it. */
export function clipIndex(clip: Clip, fileFrame: number): number {
  const i = fileFrame - clip.frameNumbers[0]!;
  return i >= 0 && i < clip.nFrames ? i : -1;
}
