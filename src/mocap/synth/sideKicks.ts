/**
 * Side kicks with the left leg, a jump turn, side kicks with the right: path repetition and
 * reflected path repetition joined by an anti-palindrome.
 */
import { qaxis, qrotate } from '../quat';
import { DEG } from '../../lib/constants';
import { add, ease, lerp3, scale, unit } from './math';
import { FOOT, SHANK, STAND_HEIGHT, THIGH } from './skeleton';
import { ankleOnPivot, blendArm, blendFrames, mirrorFrame, mirrorLeg, plantedLeg, type BodyFrame, type LegPose } from './body';
import { eulerQ } from './math';
import { hipOffset } from './encoder';
import { cyclicExpected, type SynthPlan, type SynthPlanParams } from './plan';

/** Timing of the jump turn between the two sets of kicks (seconds). */
export const KICK_SHIFT = 0.8;
export const KICK_HOP = 0.9;
export const KICK_FIXED = 2 * KICK_SHIFT + KICK_HOP;
/** Phase of the kick at its fullest extension. */
export const KICK_PEAK = 0.46;

export function sideKicks({ period: P, amp, duration }: SynthPlanParams): SynthPlan {
  const n = Math.floor((duration - KICK_FIXED) / (2 * P) + 1e-9);
  if (n < 1) throw new Error(`synthesize: side-kicks: duration ${duration} s is too short (needs at least ${(KICK_FIXED + 2 * P).toFixed(2)} s for one kick each side)`);
  const pad = (duration - KICK_FIXED - 2 * n * P) / 2;
  const tKicksL = pad;
  const tShift1 = tKicksL + n * P;
  const tHop = tShift1 + KICK_SHIFT;
  const tb = tHop + KICK_HOP / 2;
  const tShift2 = tHop + KICK_HOP;
  const tKicksR = tShift2 + KICK_SHIFT;
  const tEnd = tKicksR + n * P;

  // Stance A: ready to kick to the left with the left leg; weight on the right leg, head turned
  // toward the target, guard up. Feet are placed symmetrically so blending A with its mirror
  // does not slide them.
  const feetX = 0.14;
  const A: BodyFrame = {
    originX: 0, originZ: 0, heading: 0,
    root: [-0.05 * amp, STAND_HEIGHT - 0.02, -0.17],
    pelvis: [4, 5 * amp, 3 * amp],
    spine: [[5, -3 * amp, -2 * amp], [2, -3 * amp, -1 * amp], [0, -3 * amp, 0], [-4, 10 * amp, 0], [2, 10 * amp, 0], [3, 12 * amp, 0]],
    armL: { u: unit([0.45, -0.7, 0.55]), bend: unit([0, 1, 0.2]), elbow: 105, clav: [5, 3], wrist: 0, hand: [0, 0], fingers: 60, thumb: [20, 0] },
    armR: { u: unit([-0.35, -0.75, 0.5]), bend: unit([0.25, 1, 0.1]), elbow: 125, clav: [-5, -3], wrist: 0, hand: [0, 0], fingers: 60, thumb: [20, 0] },
    legL: plantedLeg(feetX, 0, [0.15, 0, 1]),
    legR: mirrorLeg(plantedLeg(feetX, 0, [0.15, 0, 1])),
  };
  const Astar = mirrorFrame(A);

  const kick = (tau: number): BodyFrame => {
    // chamber c: floor → knee up; extension e: chamber → leg out to the side at hip height.
    const c = ease((tau - 0.08) / 0.22) * (1 - ease((tau - 0.64) / 0.22));
    const e = ease((tau - 0.3) / 0.12) * (1 - ease((tau - 0.5) / 0.14));
    const k = (0.35 * c + 0.65 * e) * amp;
    const f: BodyFrame = {
      ...A,
      root: add(A.root, [-(0.04 * c + 0.03 * e) * amp, -0.01 * k, 0]),
      pelvis: add(A.pelvis, [0, 0, 24 * k]),
      spine: A.spine.map((s, i) => add(s, [0, 0, [-6, -4, -3, -3, -3, -3][i]! * k])),
      armL: blendArm(A.armL, { ...A.armL, u: unit([0.7, -0.55, 0.35]), elbow: 80 }, e * amp),
      armR: blendArm(A.armR, { ...A.armR, u: unit([-0.45, -0.8, 0.3]), elbow: 110 }, e * amp),
    };
    const hip = add(f.root, hipOffset('l', eulerQ(f.pelvis)));
    const floor = A.legL.ankle;
    const chamber = add(hip, [0.3, -0.08, 0.14]);
    const out = add(hip, scale(unit([1, 0.22, 0.04]), 0.97 * (THIGH + SHANK)));
    const target = lerp3(lerp3(floor, chamber, c), out, e);
    f.legL = {
      ankle: lerp3(floor, target, Math.min(1, amp)), pitch: 0, yaw: 0, follow: c,
      slack: c, pivotBall: false, pole: unit(lerp3([0.15, 0, 1], [0, 1, 0.35], c)), toes: 0,
    };
    return f;
  };

  /** s: seconds since the hop began (0 … KICK_HOP = 0.9). */
  const hop = (s: number): BodyFrame => {
    // Symmetric in time about the middle of the hop: crouch, push off, turn in the air, land,
    // crouch, stand. Only the heading (which Ψ removes) runs one way. The push-off is an ease-in
    // whose final speed is the takeoff speed of the flight parabola, so the root moves smoothly.
    const X = blendFrames(A, Astar, 0.5);
    const H = 0.11 * amp;
    const push = 0.12;
    const depth = (H * 4 / 0.3) * push / 2;
    const m = Math.min(s, 0.9 - s);
    const crouch = m < 0.3 - push ? ease(m / (0.3 - push)) : m < 0.3 ? 1 - ((m - (0.3 - push)) / push) ** 2 : 0;
    const heel = m < 0.3 - push ? 0 : m < 0.3 ? ((m - (0.3 - push)) / push) ** 2 : 1;
    const u = (s - 0.3) / 0.3;
    const air = u > 0 && u < 1 ? 4 * u * (1 - u) : 0;
    const contact = add(X.legL.ankle, qrotate(qaxis(1, X.legL.yaw * DEG), FOOT.ball));
    const pitch = 20 * amp * heel;
    const legL: LegPose = {
      ...X.legL, pitch, ankle: add(ankleOnPivot(contact, FOOT.ball, pitch, X.legL.yaw), [0, 0.9 * H * air, 0]),
      slack: 0, pivotBall: air === 0 && amp > 0, toes: -pitch * (1 - air),
    };
    return {
      ...X,
      heading: Math.PI * ease(u),
      root: add(X.root, [0, -depth * crouch + H * air, 0]),
      pelvis: add(X.pelvis, [8 * crouch * amp, 0, 0]),
      spine: X.spine.map((e, i) => add(e, [i < 3 ? 6 * crouch * amp : -5 * crouch * amp, 0, 0])),
      legL, legR: mirrorLeg(legL),
    };
  };

  return {
    frameAt(t) {
      if (t < tKicksL) return A;
      if (t < tShift1) return kick((t - tKicksL) / P - Math.floor((t - tKicksL) / P));
      if (t < tHop) return blendFrames(A, Astar, ease((t - tShift1) / KICK_SHIFT) / 2);
      if (t < tShift2) return hop(t - tHop);
      const turned = (f: BodyFrame): BodyFrame => ({ ...f, heading: Math.PI });
      if (t < tKicksR) return turned(blendFrames(A, Astar, 0.5 + ease((t - tShift2) / KICK_SHIFT) / 2));
      if (t < tEnd) return turned(mirrorFrame(kick((t - tKicksR) / P - Math.floor((t - tKicksR) / P))));
      return turned(Astar);
    },
    expected: (fps, nFrames) => {
      const fr = (t: number) => Math.min(nFrames, Math.max(0, Math.round(t * fps)));
      const pairs: Array<[number, number]> = [];
      for (let j = 0; j < n; j++) pairs.push([fr(tKicksL + (j + KICK_PEAK) * P), fr(tKicksR + (j + KICK_PEAK) * P)]);
      return {
        ...cyclicExpected(P, fps), cyclic: false,
        antiPalindromeFrames: [tb * fps], turnReachFrames: (KICK_SHIFT + KICK_HOP / 2) * fps,
        mirrorPairs: pairs,
        segments: [
          { label: 'kicks-left', from: fr(tKicksL), to: fr(tShift1) },
          { label: 'turn', from: fr(tShift1), to: fr(tKicksR) },
          { label: 'kicks-right', from: fr(tKicksR), to: fr(tEnd) },
        ],
      };
    },
  };
}
