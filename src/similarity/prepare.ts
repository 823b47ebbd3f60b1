/**
 * Clip → everything the page shows of it: Ψ for the kernels, joint positions for the figure,
 * the speed track. Pure (runs in the parse worker and in Node tests).
 */
import type { Clip } from '../mocap/types';
import { bodyState } from '../mocap/state';
import { jointPositions } from '../mocap/kinematics';
import type { ParsedClip } from '../mocap/parsedClip';
import { stateDistance } from './reference';

/** |dΨ/dt|_i = D(Ψ_i, Ψ_(i−1)) · fps (docs/conventions.md §4.1); frame 0 takes frame 1's value. */
export function speedTrack(psi: Float64Array | Float32Array, weights: Float64Array, nFrames: number, fps: number): Float32Array {
  const S = weights.length * 4;
  const out = new Float32Array(nFrames);
  for (let f = 1; f < nFrames; f++) {
    out[f] = stateDistance(psi.subarray(f * S, f * S + S), psi.subarray((f - 1) * S, f * S), weights) * fps;
  }
  if (nFrames > 1) out[0] = out[1]!;
  return out;
}

export function prepareClip(clip: Clip, origin: ParsedClip['origin'], name: string, files: string[], notes: string[] = []): ParsedClip {
  const s = bodyState(clip);
  if (s.missing.length > 0) notes.push(`no ${s.missing.join(', ')} in this skeleton: Ψ uses ${s.joints.length} joints`);
  return {
    name, files, origin, fps: clip.fps, nFrames: clip.nFrames, clip,
    state: {
      joints: s.joints, weights: s.weights, twin: s.twin, side: s.side, psi: Float32Array.from(s.psi),
      heading: s.heading, rootXZ: s.rootXZ, rootY: s.rootY, missing: s.missing,
    },
    positions: jointPositions(clip),
    speed: speedTrack(s.psi, s.weights, clip.nFrames, clip.fps),
    notes,
  };
}
