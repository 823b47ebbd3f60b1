/** Waving one arm: an asymmetric palindrome, the whole clip mirrored in time about its middle. */
import { TAU, ease, rotZ, unit } from './math';
import { blendArm, hangingArm, mirrorFrame, standingFrame, type ArmPose } from './body';
import { cyclicExpected, framesAt, timesEvery, type SynthPlan, type SynthPlanParams } from './plan';

/** Seconds of raising and of lowering the arm around the wave. */
export const WAVE_RAISE = 0.9;

export function armWave({ period: W, amp, duration }: SynthPlanParams): SynthPlan {
  // Built with the LEFT arm waving and mirrored at the end, so the right arm waves. Every
  // quantity is an even function of t − T/2 (the envelope and cos of the wave): the whole clip
  // is a palindrome about its middle, and each turning point of the wave is one too.
  if (duration < 2 * WAVE_RAISE + W) {
    throw new Error(`synthesize: arm-wave needs a duration of at least ${(2 * WAVE_RAISE + W).toFixed(2)} s (raise, one wave, lower)`);
  }
  const tc = duration / 2;
  const base = standingFrame();
  const down = hangingArm(3, 7, 12);
  const upU = unit([0.92, 0.3, 0.25]);
  return {
    frameAt(t) {
      const r = ease(Math.min(t, duration - t) / WAVE_RAISE);
      const wave = Math.cos((TAU * (t - tc)) / W) * r;
      const raised: ArmPose = {
        u: rotZ(upU, 6 * amp * wave), bend: unit([-0.15, 1, 0.1]), elbow: 90 - 30 * amp * wave,
        clav: [0, 10], wrist: 0, hand: [5 * amp * wave, 0], fingers: 4, thumb: [6, 0],
      };
      const f = mirrorFrame({
        ...base,
        root: [-0.012 * r, base.root[1], 0],
        spine: [[3, 0, 1.5 * r], [1, 0, 1 * r], [0, -2 * r, 0.5 * r], [-5, 3 * r, -1 * r], [3, 3 * r, -1.5 * r], [3, 2 * r, -1 * r]],
        armL: blendArm(down, raised, r * Math.min(1, amp)),
      });
      return f;
    },
    expected: (fps, n) => {
      // A turning point reverses exactly as far as the envelope stays flat around it.
      const inner = timesEvery(tc, W / 2, WAVE_RAISE + W / 2, duration - WAVE_RAISE - W / 2);
      const turns = framesAt(inner.length > 0 ? inner : [tc], fps, n);
      return {
        ...cyclicExpected(W, fps), cyclic: false,
        palindromeFrames: turns, turnReachFrames: (W / 2) * fps,
        segments: [
          { label: 'raise', from: 0, to: Math.round(WAVE_RAISE * fps) },
          { label: 'wave', from: Math.round(WAVE_RAISE * fps), to: Math.round((duration - WAVE_RAISE) * fps) },
          { label: 'lower', from: Math.round((duration - WAVE_RAISE) * fps), to: n },
        ],
      };
    },
  };
}
