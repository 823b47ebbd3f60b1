/** Walking and walking in place: anti-phase gaits (each step the mirror of the one before). */
import { TAU, unit } from './math';
import { STAND_HEIGHT } from './skeleton';
import { hangingArm, mirrorArm } from './body';
import { gaitPlan, type GaitFoot, type GaitStyle } from './gait';
import { antiPhaseExpected, type SynthPlan, type SynthPlanParams } from './plan';

/** Anti-phase walking body: sided parts of the right are the left's half a cycle earlier, mirrored. */
export function walkingStyle(amp: number, stride: number, foot: Partial<GaitFoot>, armSwing: number, bob: number): GaitStyle {
  const left: GaitFoot = {
    offset: 0, stance: 0.62, flatAt: 0.09, heelOff: 0.34, contactPitch: -14 * amp, offPitch: 55 * amp,
    lift: 0.1 * amp, loop: 0, width: 0.085, circum: 0, zMid: 0.05, pole: unit([0.08, 0, 1]), slackScale: amp, ...foot,
  };
  const arm = (phi: number) => {
    const fwd = -Math.cos(TAU * phi); // left arm forward when the left leg is back (φ = ½)
    return hangingArm(4 + armSwing * amp * fwd, 7, 14 + 10 * amp * (1 + fwd) / 2);
  };
  return {
    left, right: { ...left, offset: left.offset + 0.5 }, stride,
    body(phi) {
      const c1 = Math.cos(TAU * phi);
      const sway = Math.sin(TAU * (phi - 0.06));
      const c2 = Math.cos(2 * TAU * (phi - 0.31));
      return {
        root: [0.02 * amp * sway, STAND_HEIGHT - bob * amp + bob * amp * c2, 0],
        pelvis: [3 + 1.2 * amp * c2, -4 * amp * c1, 3 * amp * sway],
        spine: [
          [4, 2.7 * amp * c1, -1.2 * amp * sway], [1, 2.7 * amp * c1, -0.8 * amp * sway], [0, 2.7 * amp * c1, -0.6 * amp * sway],
          [-6, -1.3 * amp * c1, 0.4 * amp * sway], [3, -1.3 * amp * c1, 0.3 * amp * sway], [3, -1.3 * amp * c1, 0.3 * amp * sway],
        ],
        armL: arm(phi), armR: mirrorArm(arm(phi - 0.5)),
      };
    },
  };
}

export function walking({ period: P, amp }: SynthPlanParams): SynthPlan {
  const frameAt = gaitPlan(walkingStyle(amp, 1.3 * amp, {}, 17, 0.025), P, true);
  return { frameAt, expected: (fps) => antiPhaseExpected(P, fps) };
}

export function walkingInPlace({ period: P, amp }: SynthPlanParams): SynthPlan {
  // Marching on the spot: no stride; the foot lands on its ball, peels off heel first and
  // loops back, up and forward, so the cycle is not retraced (no palindrome).
  const style = walkingStyle(amp, 0, {
    stance: 0.56, flatAt: 0.08, heelOff: 0.3, contactPitch: 10 * amp, offPitch: 32 * amp,
    lift: 0.13 * amp, loop: 0.07 * amp, zMid: 0.17,
  }, 14, 0.006);
  return { frameAt: gaitPlan(style, P, false), expected: (fps) => antiPhaseExpected(P, fps) };
}
