/**
 * The clips some e2e tests play, written by the e2e setup in its own process while the site is
 * built (tests/e2e/setup.ts), so the time they take to render is not spent waiting:
 *
 * - `gestures/`: the fake-webcam .y4m files of tests/e2e/gestures.test.ts, the project's
 *   Vitruvian model spelling HELLO (bench/gestureClips.ts), an empty scene, two people, and
 *   HELLO followed by an H seen in a mirror;
 * - `long/`: the long test's clip, a synthesised walk of 100,000 frames (about 14 minutes at
 *   120 fps, a 77 MB AMC).
 *
 * Each folder gets done.json when its files are complete (with how long they took), or
 * error.json. `fixtureClipsReady` waits for one of them.
 */
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { CLIP_FPS, HELLO_WORD, writeGestureClip, writeHelloClip, writeHelloMirroredClip } from '../../bench/gestureClips';
import { synthesize } from '../../src/mocap/synth';
import { renderBody, VITRUVIAN } from '../../src/gestures/vitruvian';

export const LONG_FRAMES = 100_000;
export const LONG_FPS = 120;
/** Two people: the larger on the left, the smaller on the right, both at rest. */
export const TWO_PEOPLE = { large: { x: 190, y: 230, head: 64 }, small: { x: 480, y: 250, head: 40 } };

export interface FixtureDone { ms: number; mirroredFrames?: number }

/** Waits until the setup's process has written the folder `name` of `root`; its done.json. */
export async function fixtureClipsReady(root: string, name: 'gestures' | 'long', timeoutMs: number): Promise<FixtureDone & { waited: number }> {
  const dir = join(root, name);
  const t0 = Date.now();
  for (;;) {
    if (existsSync(join(dir, 'error.json'))) throw new Error(`the ${name} clips were not written: ${readFileSync(join(dir, 'error.json'), 'utf8')}`);
    if (existsSync(join(dir, 'done.json'))) return { ...(JSON.parse(readFileSync(join(dir, 'done.json'), 'utf8')) as FixtureDone), waited: Date.now() - t0 };
    if (Date.now() - t0 > timeoutMs) throw new Error(`the ${name} clips were not written in ${timeoutMs} ms (${dir})`);
    await new Promise((r) => setTimeout(r, 200));
  }
}

function writeFolder(root: string, name: string, write: (dir: string) => Omit<FixtureDone, 'ms'>): void {
  const dir = join(root, name);
  mkdirSync(dir, { recursive: true });
  const t0 = Date.now();
  try {
    const extra = write(dir);
    writeFileSync(join(dir, 'done.json'), JSON.stringify({ ms: Date.now() - t0, ...extra }));
  } catch (e) {
    writeFileSync(join(dir, 'error.json'), JSON.stringify({ message: e instanceof Error ? e.message : String(e) }));
  }
}

// Only as the setup's process (the tests import the sizes above from here too).
const root = process.env.PP_FIXTURE_CLIPS_DIR;
if (root) {
  // The gestures test runs before the long one: its clips first.
  writeFolder(root, 'gestures', (dir) => {
    const mirroredFrames = writeHelloMirroredClip(join(dir, 'mirrored.y4m'));
    writeHelloClip(join(dir, 'hello.y4m'));
    writeGestureClip(join(dir, 'empty.y4m'), 2 * CLIP_FPS, () => undefined);
    const rest = HELLO_WORD.at(0);
    writeGestureClip(join(dir, 'two.y4m'), 2 * CLIP_FPS, (r) => {
      renderBody(r, VITRUVIAN, { ...TWO_PEOPLE.large, ...rest });
      renderBody(r, VITRUVIAN, { ...TWO_PEOPLE.small, ...rest });
    });
    return { mirroredFrames };
  });
  writeFolder(root, 'long', (dir) => {
    const synth = synthesize('walking', { duration: LONG_FRAMES / LONG_FPS, fps: LONG_FPS });
    if (synth.nFrames !== LONG_FRAMES) throw new Error(`the synthesiser gave ${synth.nFrames} frames, not ${LONG_FRAMES}`);
    writeFileSync(join(dir, 'long.asf'), synth.asf);
    writeFileSync(join(dir, 'long_01.amc'), synth.amc);
    return {};
  });
}
