/**
 * ASF + AMC text of a named motion: each frame of the motion's plan is encoded into CMU
 * channels, noise is added, and the channels are written as AMC lines on the synthetic
 * skeleton's ASF. The output is text on purpose: the tests, the page's demo and the
 * motion-graph gallery read it through the same parser path as real CMU files (clip.ts).
 * Pure module.
 */
import { DEG } from '../../lib/constants';
import { UNITS_PER_METRE, synthSkeletonAsf } from './skeleton';
import { CHANNELS, ROTATION_CHANNELS, amcFrameLines, encodeFrame } from './encoder';
import { makeNoise } from './noise';
import { SYNTH_MOTION_NAMES, synthMotion } from './catalogue';
import type { SynthParams, SynthResult } from './types';

function check(name: string, v: number | undefined, def: number, lo: number, hi: number, loOpen = false): number {
  const x = v ?? def;
  if (!Number.isFinite(x) || (loOpen ? x <= lo : x < lo) || x > hi) {
    throw new Error(`synthesize: ${name} must be a number in ${loOpen ? '(' : '['}${lo}, ${hi}], got ${v}`);
  }
  return x;
}

/**
 * ASF + AMC text of a named motion. Deterministic for a given seed; the seed only changes the
 * noise, never the ground truth in `meta.expected`.
 */
/** The longest motion, seconds: a quarter hour, so a 100,000-frame clip at 120 fps can be made. */
export const MAX_SYNTH_SECONDS = 900;

export function synthesize(name: string, params: SynthParams = {}): SynthResult {
  const info = synthMotion(name);
  if (!info) throw new Error(`synthesize: unknown motion "${name}" (known: ${SYNTH_MOTION_NAMES.join(', ')})`);
  const period = check('period', params.period, info.defaultPeriod, 0.05, 60, true);
  const amp = check('amplitude', params.amplitude, 1, 0, 1.5);
  const duration = check('duration', params.duration, info.defaultDuration, 0, MAX_SYNTH_SECONDS, true);
  const fps = check('fps', params.fps, 120, 0, 1000, true);
  const noise = check('noise', params.noise, 0.3, 0, 30);
  const seed = Math.floor(check('seed', params.seed, 1, -(2 ** 31), 2 ** 32));
  const nFrames = Math.max(1, Math.round(duration * fps));
  const plan = info.plan({ period, amp, duration });
  const noiseAt = makeNoise(seed, noise, CHANNELS);

  const values = new Float64Array(CHANNELS);
  const lines: string[] = ['#!OML:ASF synth', ':FULLY-SPECIFIED', ':DEGREES'];
  let x0 = 0, z0 = 0, x1 = 0, z1 = 0;
  let heading0 = 0, heading1 = 0;
  for (let i = 0; i < nFrames; i++) {
    const t = i / fps;
    const frame = plan.frameAt(t);
    encodeFrame(frame, values);
    if (noise > 0) for (const ch of ROTATION_CHANNELS) values[ch] = values[ch]! + noiseAt(ch, t);
    const x = values[0]! / UNITS_PER_METRE;
    const z = values[2]! / UNITS_PER_METRE;
    if (i === 0) { x0 = x; z0 = z; heading0 = frame.heading; }
    x1 = x; z1 = z; heading1 = frame.heading;
    lines.push(String(i + 1));
    amcFrameLines(values, lines);
  }
  const elapsed = (nFrames - 1) / fps;
  return {
    name: info.name,
    asf: synthSkeletonAsf(),
    amc: lines.join('\n') + '\n',
    fps,
    nFrames,
    meta: {
      title: info.title, period_s: period, motif: info.motif, duration_s: duration, amplitude: amp, noise_deg: noise, seed,
      expected: {
        ...plan.expected(fps, nFrames),
        speed_mps: elapsed > 0 ? Math.hypot(x1 - x0, z1 - z0) / elapsed : 0,
        headingChange_deg: (heading1 - heading0) / DEG,
      },
    },
  };
}
