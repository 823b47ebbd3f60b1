/**
 * AMC text for a clip on its ASF skeleton (docs/synthesis.md §7): the inverse of clipFromAmc.
 * Per bone M = C⁻¹ · L · C, written as the angles of its dofs in their order; the root's
 * position as its TX TY TZ channels. Angles are written in degrees with every digit a double
 * needs, so parsing the file gives back the same rotations to rounding. A bone with fewer than
 * three dofs keeps the part of its rotation they can hold (exact for rotations made from them).
 */
import type { AsfSkeleton } from '../mocap/asf';
import type { Clip } from '../mocap/types';
import { qconj, qeuler, qmul, readQuat } from '../mocap/quat';
import { eulerAngles } from './euler';
import { DEGREES_PER_RADIAN } from '../lib/constants';

const AXIS_OF: Record<string, 0 | 1 | 2> = { X: 0, Y: 1, Z: 2 };

export function writeAmc(clip: Clip, sk: AsfSkeleton, comment = 'synthesized by performance-physics'): string {
  if (clip.joints.length !== sk.bones.length || clip.joints.some((j, b) => j.name !== sk.bones[b]!.name)) {
    throw new RangeError(`writeAmc: ${clip.name}'s joints are not the bones of ${sk.file}`);
  }
  const nb = sk.bones.length;
  const C = sk.bones.map((bone, b) => (b === 0 ? qeuler(sk.rootAxisOrder, sk.rootOrientation) : qeuler(bone.axisOrder, bone.axis)));
  const rootRot = sk.rootOrder.filter((ch) => ch[0] === 'R').map((ch) => AXIS_OF[ch[1]!]!);
  const scale = sk.angleUnit === 'rad' ? 1 : DEGREES_PER_RADIAN;
  const lines: string[] = [`# ${comment}`, ':FULLY-SPECIFIED', sk.angleUnit === 'rad' ? ':RADIANS' : ':DEGREES'];
  for (let f = 0; f < clip.nFrames; f++) {
    lines.push(String(f + 1));
    for (let b = 0; b < nb; b++) {
      const bone = sk.bones[b]!;
      const L = readQuat(clip.rotations, (f * nb + b) * 4);
      const M = qmul(qmul(qconj(C[b]!), L), C[b]!);
      if (b === 0) {
        const angles = eulerAngles(M, rootRot);
        let r = 0;
        const values = sk.rootOrder.map((ch) => {
          if (ch[0] === 'T') {
            const a = AXIS_OF[ch[1]!]!;
            return clip.rootPosition[f * 3 + a]! - sk.rootPosition[a]!;
          }
          return angles[r++]! * scale;
        });
        lines.push(`${bone.name} ${values.map(String).join(' ')}`);
        continue;
      }
      if (bone.dof.length === 0) continue;
      lines.push(`${bone.name} ${eulerAngles(M, bone.dof).map((a) => String(a * scale)).join(' ')}`);
    }
  }
  return lines.join('\n') + '\n';
}
