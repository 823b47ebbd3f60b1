/**
 * The only thing that breaks a motion's ground truth: smooth per-channel noise from a seeded
 * generator. Pure module.
 */
import { TAU } from './math';

/** Small deterministic PRNG (mulberry32): the same sequence for the same seed, everywhere. */
export function mulberry32(seed: number): () => number {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/**
 * Smooth noise per channel (`channels` of them): a few sinusoids of random frequency
 * (0.25–3 Hz) and phase. A function of time, not of the frame index, so changing fps resamples
 * the same motion.
 */
export function makeNoise(seed: number, sigma: number, channels: number): (channel: number, t: number) => number {
  const K = 6;
  const rand = mulberry32(seed);
  const a = sigma * Math.sqrt(2 / K);
  const freq = new Float64Array(channels * K);
  const phase = new Float64Array(channels * K);
  for (let i = 0; i < channels * K; i++) {
    freq[i] = TAU * Math.exp(Math.log(0.25) + rand() * Math.log(3 / 0.25));
    phase[i] = TAU * rand();
  }
  return (ch, t) => {
    let v = 0;
    for (let k = 0; k < K; k++) v += Math.sin(freq[ch * K + k]! * t + phase[ch * K + k]!);
    return a * v;
  };
}
