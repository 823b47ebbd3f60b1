/**
 * What a motion family provides: a body-frame description at every time and what is true of
 * the motion by construction (its ground truth), plus helpers for the ground truth of cycles
 * and turning points. Pure module.
 */
import type { SynthExpected } from './types';
import type { BodyFrame } from './body';

export interface SynthPlan {
  frameAt(t: number): BodyFrame;
  expected(fps: number, nFrames: number): Omit<SynthExpected, 'speed_mps' | 'headingChange_deg'>;
}

export interface SynthPlanParams { period: number; amp: number; duration: number }

export const noTurns = { palindromeFrames: [] as number[], antiPalindromeFrames: [] as number[], turnReachFrames: 0, mirrorPairs: [] as Array<[number, number]>, segments: [] as Array<{ label: string; from: number; to: number }> };

/** Times as frame positions t·fps (not rounded: a turning point may fall between frames). */
export function framesAt(times: number[], fps: number, nFrames: number): number[] {
  return times.map((t) => t * fps).filter((f) => f >= 0 && f <= nFrames - 1);
}

/** Times k·step + first inside [lo, hi]. */
export function timesEvery(first: number, step: number, lo: number, hi: number): number[] {
  const out: number[] = [];
  for (let k = Math.ceil((lo - first) / step); first + k * step <= hi + 1e-9; k++) out.push(first + k * step);
  return out;
}

export function cyclicExpected(P: number, fps: number, extra: Partial<SynthExpected> = {}) {
  return { ...noTurns, periodFrames: P * fps, halfPeriodFrames: (P * fps) / 2, symmetric: false, cyclic: true, antiPhase: false, ...extra };
}

export function antiPhaseExpected(P: number, fps: number) {
  return cyclicExpected(P, fps, { antiPhase: true });
}
