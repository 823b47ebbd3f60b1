/** Standing still, breathing: stillness on a symmetric pose. */
import type { Vec3 } from '../quat';
import { TAU } from './math';
import { mirrorArm, standingFrame } from './body';
import { noTurns, type SynthPlan, type SynthPlanParams } from './plan';

export function still({ period: P, amp }: SynthPlanParams): SynthPlan {
  const base = standingFrame();
  return {
    frameAt(t) {
      const b = Math.sin((TAU * t) / P);
      const f = { ...base, spine: base.spine.map((e) => [...e] as Vec3) };
      // Breathing: the chest lifts and the shoulders rise a little; the body sways fore-aft.
      f.spine[1]![0] -= 0.5 * amp * b;
      f.spine[2]![0] -= 0.7 * amp * b;
      f.spine[3]![0] += 0.6 * amp * b;
      f.root = [0, base.root[1] + 0.002 * amp * b, 0.003 * amp * Math.sin(TAU * 0.13 * t)];
      f.armL = { ...base.armL, clav: [0, 0.6 * amp * b] };
      f.armR = mirrorArm(f.armL);
      return f;
    },
    expected: (fps, n) => ({ ...noTurns, periodFrames: P * fps, halfPeriodFrames: (P * fps) / 2, symmetric: true, cyclic: true, antiPhase: false, segments: [{ label: 'still', from: 0, to: n }] }),
  };
}
