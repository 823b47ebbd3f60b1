/** Limping: an asymmetric cycle (neither symmetric nor anti-phase). */
import { TAU, bump, unit, wrapC } from './math';
import { STAND_HEIGHT } from './skeleton';
import { blendArm, hangingArm, mirrorArm, type ArmPose } from './body';
import { gaitPlan, type GaitFoot, type GaitStyle } from './gait';
import { cyclicExpected, type SynthPlan, type SynthPlanParams } from './plan';

export function limping({ period: P, amp }: SynthPlanParams): SynthPlan {
  // The right leg hurts: short stance on it, a stiff knee swung outward (circumduction) with a
  // hip hike, the trunk lurching over it, and the right hand held on the hip. The cycle is
  // neither symmetric nor anti-phase.
  const stride = 1.0 * amp;
  const left: GaitFoot = {
    offset: 0, stance: 0.68, flatAt: 0.09, heelOff: 0.42, contactPitch: -12 * amp, offPitch: 50 * amp,
    lift: 0.09 * amp, loop: 0, width: 0.085, circum: 0, zMid: 0.06, pole: unit([0.08, 0, 1]), slackScale: amp,
  };
  const right: GaitFoot = {
    offset: 0.6, stance: 0.46, flatAt: 0.06, heelOff: 0.3, contactPitch: -4 * amp, offPitch: 24 * amp,
    lift: 0.045 * amp, loop: 0, width: 0.095, circum: 0.08 * amp, zMid: 0.08, pole: unit([0.35, 0, 1]), slackScale: amp,
  };
  const rightSwing = (phi: number) => bump(wrapC(phi - 0.33), 0.3);
  const rightStance = (phi: number) => bump(wrapC(phi - 0.83), 0.25);
  const handOnHip: ArmPose = {
    u: unit([0.5, -0.8, -0.3]), bend: unit([-0.55, -0.15, 0.8]), elbow: 100, clav: [4, 3],
    wrist: 0, hand: [20, 0], fingers: 10, thumb: [10, 0],
  };
  const style: GaitStyle = {
    left, right, stride,
    body(phi) {
      const hike = rightSwing(phi) * amp;
      const lurch = rightStance(phi) * amp;
      const c1 = Math.cos(TAU * phi);
      const fwd = -Math.cos(TAU * (phi - 0.05));
      return {
        root: [
          0.03 * amp * Math.cos(TAU * (phi - 0.34)) - 0.015 * lurch,
          STAND_HEIGHT - 0.005 - amp * (0.045 * bump(wrapC(phi - 0.02), 0.2) + 0.05 * bump(wrapC(phi - 0.57), 0.22)) + 0.015 * hike,
          0,
        ],
        pelvis: [3, -3 * amp * c1, -7 * hike + 2 * lurch],
        spine: [
          [5, 2 * amp * c1, 6 * lurch - 2 * hike], [2, 2 * amp * c1, 4 * lurch], [1, 2 * amp * c1, 3 * lurch],
          [-6, -1.5 * amp * c1, -4 * lurch], [3, -1, -3 * lurch], [4, -1, -2 * lurch],
        ],
        armL: hangingArm(4 + 20 * amp * fwd, 9, 16 + 10 * amp * (1 + fwd) / 2),
        armR: mirrorArm(blendArm(hangingArm(0, 9, 16), handOnHip, Math.min(1, amp))),
      };
    },
  };
  return { frameAt: gaitPlan(style, P, true), expected: (fps) => cyclicExpected(P, fps) };
}
