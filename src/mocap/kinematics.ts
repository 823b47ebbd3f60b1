/**
 * Forward kinematics (docs/conventions.md §1.4): joint positions per frame for the stick figure.
 * ASF: p_end(bone) = p_end(parent) + G_bone · segment. BVH: p(joint) = p(parent) + G_parent · offset.
 */
import type { Clip } from './types';
import { qmul, qrotate, readQuat, type Quat } from './quat';

/** Positions in metres, nFrames × joints × 3 (or one frame when `frame` is given). */
export function jointPositions(clip: Clip, frame?: number): Float32Array {
  const nj = clip.joints.length;
  const f0 = frame ?? 0;
  const f1 = frame === undefined ? clip.nFrames : frame + 1;
  const out = new Float32Array((f1 - f0) * nj * 3);
  const G: Quat[] = new Array(nj);
  const P: Array<[number, number, number]> = new Array(nj);
  const s = clip.metresPerUnit;
  for (let f = f0; f < f1; f++) {
    for (let j = 0; j < nj; j++) {
      const joint = clip.joints[j]!;
      const L = readQuat(clip.rotations, (f * nj + j) * 4);
      if (joint.parent < 0) {
        G[j] = L;
        // The root sits at its position track (a BVH root's OFFSET is already in it).
        const r = clip.rootPosition;
        P[j] = [r[f * 3]! * s, r[f * 3 + 1]! * s, r[f * 3 + 2]! * s];
        continue;
      }
      const gp = G[joint.parent]!;
      const g = qmul(gp, L);
      G[j] = g;
      const seg: [number, number, number] = [joint.segment[0] * s, joint.segment[1] * s, joint.segment[2] * s];
      const d = qrotate(clip.segmentConvention === 'self' ? g : gp, seg);
      const p = P[joint.parent]!;
      P[j] = [p[0] + d[0], p[1] + d[1], p[2] + d[2]];
    }
    const o = (f - f0) * nj * 3;
    for (let j = 0; j < nj; j++) {
      out[o + j * 3] = P[j]![0];
      out[o + j * 3 + 1] = P[j]![1];
      out[o + j * 3 + 2] = P[j]![2];
    }
  }
  return out;
}
