/** Butterfly arms: a symmetric cycle that is never retraced. */
import type { Vec3 } from '../quat';
import { DEG } from '../../lib/constants';
import { TAU, add, rotZ, scale, unit } from './math';
import { STAND_HEIGHT } from './skeleton';
import { RELAXED_HAND, mirrorArm, mirrorLeg, plantedLeg, standingFrame, type ArmPose } from './body';
import { cyclicExpected, type SynthPlan, type SynthPlanParams } from './plan';

export function butterfly({ period: P, amp }: SynthPlanParams): SynthPlan {
  // Both arms circle together (down, back, up over the head, forward): a symmetric loop that
  // is never retraced. The spine undulates in the sagittal plane only.
  const a = 90 * Math.min(amp, 1);
  const centre = rotZ([0, -1, 0], a);
  const e1 = rotZ([-1, 0, 0], a);
  const e2: Vec3 = [0, 0, -1];
  const base = standingFrame();
  return {
    frameAt(t) {
      const th = (TAU * t) / P;
      const rho = (amp * (68 - 14 * Math.sin(th))) * DEG;
      const around = add(scale(e1, Math.cos(th)), scale(e2, Math.sin(th)));
      const u = unit(add(scale(centre, Math.cos(rho)), scale(around, Math.sin(rho))));
      const arm: ArmPose = {
        u, bend: unit([-1, 0, 0.3]), elbow: 15 + 15 * amp * (1 + Math.sin(th)) / 2,
        clav: [8 * amp * Math.cos(th), 8 * amp * (1 - Math.cos(th)) / 2], ...RELAXED_HAND, fingers: 6,
      };
      const leg = plantedLeg(0.1, 0.17, [0.15, 0, 1]);
      return {
        ...base,
        root: [0, STAND_HEIGHT - 0.01 - 0.035 * amp * (1 + Math.cos(th - 2.5)) / 2, 0.02 * amp * Math.sin(th)],
        pelvis: [2 + 4 * amp * Math.sin(th - 1.2), 0, 0],
        spine: [[4 + 6 * amp * Math.sin(th - 0.6), 0, 0], [1 + 3 * amp * Math.sin(th), 0, 0], [3 * amp * Math.sin(th + 0.4), 0, 0],
          [-5 - 3 * amp * Math.sin(th), 0, 0], [3 - 2 * amp * Math.sin(th), 0, 0], [3 - 2 * amp * Math.sin(th), 0, 0]],
        armL: arm, armR: mirrorArm(arm), legL: leg, legR: mirrorLeg(leg),
      };
    },
    expected: (fps) => cyclicExpected(P, fps, { symmetric: true }),
  };
}
