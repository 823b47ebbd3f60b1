/**
 * A synthesised motion as a Clip, through the same parser path as a real CMU file
 * (parseAsf → parseAmc → clipFromAmc): the one place the tests, the bench, the CLI and the
 * parse worker turn synthesiser text into a clip.
 */
import { parseAsf } from '../asf';
import { parseAmc } from '../amc';
import { clipFromAmc } from '../clip';
import type { Clip } from '../types';
import type { SynthResult } from './types';

/** The clip of a synthesised motion, named after it, at its frame rate. */
export function clipFromSynth(synth: Pick<SynthResult, 'name' | 'asf' | 'amc' | 'fps'>): Clip {
  const sk = parseAsf(synth.asf, `${synth.name}.asf`);
  return clipFromAmc(sk, parseAmc(synth.amc, sk, `${synth.name}.amc`), synth.name, synth.fps);
}
