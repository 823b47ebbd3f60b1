/** Jumping jacks: a symmetric palindrome (every pose symmetric, every path retraced). */
import { DEG } from '../../lib/constants';
import { TAU, add, ease, unit, wrap } from './math';
import { FOOT, STAND_HEIGHT } from './skeleton';
import { RELAXED_HAND, ankleOnPivot, mirrorArm, mirrorLeg, standingFrame, type ArmPose, type LegPose } from './body';
import { cyclicExpected, framesAt, timesEvery, type SynthPlan, type SynthPlanParams } from './plan';

export function jumpingJacks({ period: P, amp, duration }: SynthPlanParams): SynthPlan {
  // Every quantity is a function of the folded phase w ∈ [0, ½] (w = 0 closed, ½ open), so it
  // is even about both turning points: the path out is the path back (a palindrome). Ground
  // contact on w < 0.1 and w > 0.4, flight between; the root's height is C¹ across takeoff
  // (a parabola while the legs push, another in the air), like a bouncing body.
  const fold = (phi: number) => { const u = wrap(phi); return u <= 0.5 ? u : 1 - u; };
  const H = 0.1 * amp;
  const k = (4 * H) / 0.3;
  const base = standingFrame();
  return {
    frameAt(t) {
      const w = fold(t / P);
      const ground = w < 0.1 ? w : w > 0.4 ? 0.5 - w : -1;
      const u = (w - 0.1) / 0.3;
      const air = ground < 0 ? 4 * u * (1 - u) : 0;
      const height = ground < 0 ? H * air : 5 * k * (ground * ground - 0.01);
      const g = ease(u) * amp;
      const armUp = 0.5 * (1 - Math.cos(TAU * w)) * amp;
      const theta = 6 + 162 * armUp;
      const arm: ArmPose = {
        u: unit([Math.sin(theta * DEG), -Math.cos(theta * DEG), 0.08]), bend: [0, 0, 1], elbow: 10 + 12 * armUp,
        clav: [0, 16 * armUp], ...RELAXED_HAND, fingers: 8,
      };
      // The heel rises ever faster toward takeoff, so the ankle already moves up when the foot leaves.
      const pitch = 22 * amp * (ground < 0 ? 1 : (ground / 0.1) ** 2);
      const yaw = 12 * g;
      const leg: LegPose = {
        ankle: add(ankleOnPivot([0.085 + 0.23 * g, 0, 0.17], FOOT.ball, pitch, yaw), [0, 0.85 * H * air, 0]),
        pitch, yaw, follow: 0, slack: 0, pivotBall: ground >= 0 && amp > 0, pole: unit([0.3 + 0.5 * g, 0, 1]), toes: -pitch * (1 - air),
      };
      return {
        ...base,
        root: [0, STAND_HEIGHT - 0.005 + height + 0.05 * (pitch / 22), 0],
        pelvis: [2 - 2 * armUp, 0, 0],
        spine: [[3 - 3 * armUp, 0, 0], [1 - 2 * armUp, 0, 0], [-2 * armUp, 0, 0], [-5, 0, 0], [3 + 2 * armUp, 0, 0], [3 + 2 * armUp, 0, 0]],
        armL: arm, armR: mirrorArm(arm), legL: leg, legR: mirrorLeg(leg),
      };
    },
    expected: (fps, n) => {
      const turns = framesAt(timesEvery(0, P / 2, 0, duration), fps, n);
      return { ...cyclicExpected(P, fps), symmetric: true, palindromeFrames: turns, antiPalindromeFrames: turns, turnReachFrames: (P / 2) * fps };
    },
  };
}
