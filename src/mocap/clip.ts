/**
 * ASF + AMC → Clip: per-frame rotations of each bone relative to its parent in the
 * world-aligned rest frame, L = C · M · C⁻¹ (docs/conventions.md §1.2).
 */
import type { AsfSkeleton } from './asf';
import type { AmcMotion } from './amc';
import type { Clip, Joint } from './types';
import { canonicalNames, findTwins } from './names';
import { qconj, qeuler, qmul, writeQuat, type Quat } from './quat';
import type { Axis } from './asf';
import { DEG } from '../lib/constants';

/** CMU's 120 Hz; AMC files carry no rate. */
export const CMU_FPS = 120;

export function jointsFromAsf(sk: AsfSkeleton): Joint[] {
  const names = sk.bones.map((b) => b.name);
  const { twin, side } = findTwins(names);
  const canonical = canonicalNames(names);
  return sk.bones.map((b, i) => ({
    name: b.name,
    canonical: canonical[i]!,
    parent: b.parent,
    segment: [b.length * b.direction[0], b.length * b.direction[1], b.length * b.direction[2]],
    side: side[i]!,
    twin: twin[i]!,
  }));
}

const AXIS_OF_ROOT: Record<string, Axis> = { RX: 0, RY: 1, RZ: 2 };

export function clipFromAmc(sk: AsfSkeleton, motion: AmcMotion, name = motion.file, fps = CMU_FPS): Clip {
  const nb = sk.bones.length;
  const N = motion.nFrames;
  const rotations = new Float64Array(N * nb * 4);
  const rootPosition = new Float64Array(N * 3);
  const toRad = motion.angleUnit === 'deg' ? DEG : 1;

  // Bone frames C and C⁻¹, once.
  const C: Quat[] = [];
  const Cinv: Quat[] = [];
  for (let b = 0; b < nb; b++) {
    const bone = sk.bones[b]!;
    const c = b === 0 ? qeuler(sk.rootAxisOrder, sk.rootOrientation) : qeuler(bone.axisOrder, bone.axis);
    C.push(c);
    Cinv.push(qconj(c));
  }
  const rootRotAxes: Axis[] = [];
  const rootRotChannels: number[] = [];
  const rootT: number[] = [-1, -1, -1];
  sk.rootOrder.forEach((ch, k) => {
    if (ch[0] === 'T') rootT['XYZ'.indexOf(ch[1]!)] = k;
    else { rootRotAxes.push(AXIS_OF_ROOT[ch]!); rootRotChannels.push(k); }
  });

  const angles = new Float64Array(3);
  const V = motion.values;
  const stride = motion.channelsPerFrame;
  for (let f = 0; f < N; f++) {
    const base = f * stride;
    for (let b = 0; b < nb; b++) {
      const off = motion.channelOffset[b]!;
      let M: Quat;
      if (off < 0) M = [1, 0, 0, 0];
      else if (b === 0) {
        for (let k = 0; k < rootRotChannels.length; k++) angles[k] = V[base + off + rootRotChannels[k]!]! * toRad;
        M = qeuler(rootRotAxes, angles);
        for (let a = 0; a < 3; a++) {
          const k = rootT[a]!;
          rootPosition[f * 3 + a] = sk.rootPosition[a]! + (k >= 0 ? V[base + off + k]! : 0);
        }
      } else {
        const dof = sk.bones[b]!.dof;
        for (let k = 0; k < dof.length; k++) angles[k] = V[base + off + k]! * toRad;
        M = qeuler(dof, angles);
      }
      writeQuat(rotations, (f * nb + b) * 4, qmul(qmul(C[b]!, M), Cinv[b]!));
    }
  }
  return {
    name,
    source: 'amc',
    fps,
    nFrames: N,
    joints: jointsFromAsf(sk),
    rotations,
    rootPosition,
    metresPerUnit: 0.0254 / sk.lengthScale,
    segmentConvention: 'self',
    frameNumbers: motion.frameNumbers,
  };
}
