/**
 * Whole-clip transforms used to check invariances and to racemise motions: the mirror of a
 * clip across the sagittal plane, and a rigid motion on the floor (yaw + translation).
 */
import type { Clip } from './types';
import { qaxis, qmirror, qmul, readQuat, writeQuat } from './quat';

/** The clip's mirror image, x → −x, with every left joint's motion given to its right twin. */
export function mirrorClip(clip: Clip): Clip {
  const nj = clip.joints.length;
  const rotations = new Float64Array(clip.rotations.length);
  for (let f = 0; f < clip.nFrames; f++) {
    for (let j = 0; j < nj; j++) {
      const src = (f * nj + clip.joints[j]!.twin) * 4;
      writeQuat(rotations, (f * nj + j) * 4, qmirror(readQuat(clip.rotations, src)));
    }
  }
  const rootPosition = Float64Array.from(clip.rootPosition, (v, k) => (k % 3 === 0 ? -v : v));
  const joints = clip.joints.map((j) => {
    const s = clip.joints[j.twin]!.segment;
    return { ...j, segment: [-s[0], s[1], s[2]] as [number, number, number] };
  });
  return { ...clip, name: `${clip.name} (mirrored)`, joints, rotations, rootPosition };
}

/** The clip turned by `yaw` radians about the vertical axis and moved by (dx, dz) on the floor. */
export function moveClipOnFloor(clip: Clip, yaw: number, dx: number, dz: number): Clip {
  const nj = clip.joints.length;
  const rotations = Float64Array.from(clip.rotations);
  const r = qaxis(1, yaw);
  const c = Math.cos(yaw);
  const s = Math.sin(yaw);
  const rootPosition = new Float64Array(clip.rootPosition.length);
  const root = clip.joints.findIndex((j) => j.parent < 0);
  for (let f = 0; f < clip.nFrames; f++) {
    const o = (f * nj + root) * 4;
    writeQuat(rotations, o, qmul(r, readQuat(clip.rotations, o)));
    const x = clip.rootPosition[f * 3]!;
    const z = clip.rootPosition[f * 3 + 2]!;
    // rotation about +y: x' = c x + s z, z' = −s x + c z
    rootPosition[f * 3] = c * x + s * z + dx;
    rootPosition[f * 3 + 1] = clip.rootPosition[f * 3 + 1]!;
    rootPosition[f * 3 + 2] = -s * x + c * z + dz;
  }
  return { ...clip, rotations, rootPosition };
}
