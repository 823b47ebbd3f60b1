/**
 * The synthesiser's public types: parameters, ground truth and result. Pure module.
 */
import type { SynthMotionName } from './catalogue';

export interface SynthParams {
  /** Seconds; meaning per motion in SYNTH_MOTIONS[].periodMeaning. */
  period?: number;
  /** Scale of the movement, 0 (none) … 1 (natural); up to 1.5 is accepted. */
  amplitude?: number;
  /** Seconds. */
  duration?: number;
  /** Frames per second (default 120, CMU's rate). */
  fps?: number;
  /** Standard deviation of the smooth per-channel noise, degrees (default 0.3). */
  noise?: number;
  seed?: number;
}

/**
 * What is true of the motion by construction. Frame numbers are 0-based indices into the
 * clip (AMC frame number − 1).
 */
export interface SynthExpected {
  /** Frames per cycle, P·fps (not rounded); null when nothing repeats. */
  periodFrames: number | null;
  halfPeriodFrames: number | null;
  /** Every pose is its own mirror image (D*_ii is noise only). */
  symmetric: boolean;
  /** Ψ(t + P) = Ψ(t). */
  cyclic: boolean;
  /** Ψ(t + P/2) = WΨ(t). */
  antiPhase: boolean;
  /**
   * Turning points c (in frames, t·fps; may fall between two frames): Ψ(c + k) = Ψ(c − k)
   * for k up to `turnReachFrames`, i.e. D(i, j) ≈ 0 along i + j = 2c.
   */
  palindromeFrames: number[];
  /** Mirrored turning points c (frames, may be fractional): Ψ(c + k) = WΨ(c − k), so Ψ(c) is symmetric. */
  antiPalindromeFrames: number[];
  /** How far (frames) each side of a turning point the reversal holds exactly. */
  turnReachFrames: number;
  /** Frame pairs (a, b) with Ψ_a = WΨ_b. */
  mirrorPairs: Array<[number, number]>;
  /** Labelled spans [from, to). */
  segments: Array<{ label: string; from: number; to: number }>;
  /** Net horizontal root displacement over the clip divided by its time, m/s. */
  speed_mps: number;
  /** Net change of heading over the clip, degrees. */
  headingChange_deg: number;
}

export interface SynthResult {
  name: SynthMotionName;
  asf: string;
  amc: string;
  fps: number;
  nFrames: number;
  meta: { title: string; period_s: number; motif: string; duration_s: number; amplitude: number; noise_deg: number; seed: number; expected: SynthExpected };
}
