/** Jogging in place: an anti-palindrome (palindromic and anti-phase at once). */
import type { Vec3 } from '../quat';
import { TAU, add, bump, rotX, unit, wrapC } from './math';
import { FOOT, STAND_HEIGHT } from './skeleton';
import { RELAXED_HAND, ankleOnPivot, mirrorArm, mirrorLeg, type ArmPose, type LegPose } from './body';
import { antiPhaseExpected, framesAt, timesEvery, type SynthPlan, type SynthPlanParams } from './plan';

export function joggingInPlace({ period: P, amp, duration }: SynthPlanParams): SynthPlan {
  // Everything is an even function of the phase about each knee lift (palindrome) and the
  // right side is the left half a cycle later, mirrored (anti-phase): together an
  // anti-palindrome about the moments both feet are down.
  const leg = (phi: number): LegPose => {
    const lift = bump(wrapC(phi), 0.22);
    const support = 7 * amp;
    const pitch = support + 22 * amp * lift;
    const ball: Vec3 = [0.09, 0, 0.16];
    const ankle = add(ankleOnPivot(ball, FOOT.ball, pitch), [0, 0.25 * amp * lift, -0.07 * amp * lift]);
    return { ankle, pitch, yaw: 0, follow: 0, slack: lift, pivotBall: false, pole: unit([0.06, 0, 1]), toes: -support * (1 - lift) };
  };
  const arm = (phi: number): ArmPose => {
    const back = Math.cos(TAU * phi); // left arm back while the left knee is up
    const swing = 8 - 28 * amp * back;
    return { u: rotX(unit([0.12, -1, 0]), -swing), bend: rotX([-0.2, 0, 1], -swing), elbow: 85 + 8 * amp * back, clav: [0, 0], ...RELAXED_HAND, fingers: 30 };
  };
  return {
    frameAt(t) {
      const phi = t / P;
      const c1 = Math.cos(TAU * phi);
      const c2 = Math.cos(2 * TAU * phi);
      return {
        originX: 0, originZ: 0, heading: 0,
        root: [-0.02 * amp * c1, STAND_HEIGHT + 0.02 - 0.04 * amp * (1 + c2) / 2, 0],
        pelvis: [4 + amp * c2, -3 * amp * c1, -2.5 * amp * c1],
        spine: [[5, 1.5 * amp * c1, 1.2 * amp * c1], [2, 1.5 * amp * c1, 0.8 * amp * c1], [1, 1.5 * amp * c1, 0.5 * amp * c1],
          [-6, -1.5 * amp * c1, -0.8 * amp * c1], [3, -1 * amp * c1, -0.5 * amp * c1], [3, -1 * amp * c1, -0.5 * amp * c1]].map((e) => [e[0]!, e[1]!, e[2]!] as Vec3),
        armL: arm(phi), armR: mirrorArm(arm(phi - 0.5)),
        legL: leg(phi), legR: mirrorLeg(leg(phi - 0.5)),
      };
    },
    expected: (fps, n) => ({
      ...antiPhaseExpected(P, fps),
      palindromeFrames: framesAt(timesEvery(0, P / 2, 0, duration), fps, n),
      antiPalindromeFrames: framesAt(timesEvery(P / 4, P / 2, 0, duration), fps, n),
      turnReachFrames: (P / 2) * fps,
    }),
  };
}
