/**
 * Writes the long test's clip, a synthesised walk of 100,000 frames (about 14 minutes at
 * 120 fps), into the folder PP_LONG_CLIP_DIR names: long.asf, long_01.amc, then done.json with
 * how long it took (or error.json). Run by the e2e setup in its own process while the site is
 * built, so the 15 s it takes are not spent waiting.
 */
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { synthesize } from '../../src/mocap/synth';

export const LONG_FRAMES = 100_000;
export const LONG_FPS = 120;

// Only as the setup's process: the long test imports the sizes above from here too.
const dir = process.env.PP_LONG_CLIP_DIR;
if (dir) {
  const t0 = Date.now();
  try {
    const synth = synthesize('walking', { duration: LONG_FRAMES / LONG_FPS, fps: LONG_FPS });
    if (synth.nFrames !== LONG_FRAMES) throw new Error(`the synthesiser gave ${synth.nFrames} frames, not ${LONG_FRAMES}`);
    writeFileSync(join(dir, 'long.asf'), synth.asf);
    writeFileSync(join(dir, 'long_01.amc'), synth.amc);
    writeFileSync(join(dir, 'done.json'), JSON.stringify({ ms: Date.now() - t0 }));
  } catch (e) {
    writeFileSync(join(dir, 'error.json'), JSON.stringify({ message: e instanceof Error ? e.message : String(e) }));
  }
}
