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
 * error.json. `fixtureClipsReady` waits for one of them, and writes the folder itself when the
 * setup's process is starved (it runs at the lowest priority).
 */
import { existsSync, mkdirSync, readFileSync, renameSync, rmSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { CLIP_FPS, HELLO_WORD, writeGestureClip, writeHelloClip, writeHelloMirroredClip } from '../../bench/gestureClips';
import { synthesize } from '../../src/mocap/synth';
import { renderBody, VITRUVIAN } from '../../src/gestures/vitruvian';

export const LONG_FRAMES = 100_000;
export const LONG_FPS = 120;
/** Two people: the larger on the left, the smaller on the right, both at rest. */
export const TWO_PEOPLE = { large: { x: 190, y: 230, head: 64 }, small: { x: 480, y: 250, head: 40 } };

export interface FixtureDone { ms: number; mirroredFrames?: number }
type FixtureName = 'gestures' | 'long';

/** What each folder holds; returns the extra fields of its done.json. */
const FOLDERS: Record<FixtureName, (dir: string) => Omit<FixtureDone, 'ms'>> = {
  gestures: (dir) => {
    const mirroredFrames = writeHelloMirroredClip(join(dir, 'mirrored.y4m'));
    writeHelloClip(join(dir, 'hello.y4m'));
    writeGestureClip(join(dir, 'empty.y4m'), 2 * CLIP_FPS, () => undefined);
    const rest = HELLO_WORD.at(0);
    writeGestureClip(join(dir, 'two.y4m'), 2 * CLIP_FPS, (r) => {
      renderBody(r, VITRUVIAN, { ...TWO_PEOPLE.large, ...rest });
      renderBody(r, VITRUVIAN, { ...TWO_PEOPLE.small, ...rest });
    });
    return { mirroredFrames };
  },
  long: (dir) => {
    const synth = synthesize('walking', { duration: LONG_FRAMES / LONG_FPS, fps: LONG_FPS });
    if (synth.nFrames !== LONG_FRAMES) throw new Error(`the synthesiser gave ${synth.nFrames} frames, not ${LONG_FRAMES}`);
    writeFileSync(join(dir, 'long.asf'), synth.asf);
    writeFileSync(join(dir, 'long_01.amc'), synth.amc);
    return {};
  },
};

/** The setup writes the writer process's pid here (tests/e2e/setup.ts). */
export const WRITER_PID = 'writer.pid';

/**
 * The folder `name` of `root` and its done.json. Waits for the setup's process to write it, for
 * at most `patienceMs`: that process runs at the lowest priority, and on a machine whose cores
 * are busy with other work it may get no time at all. Past that (or when it is gone), it is
 * stopped and the folder is written here, at the test's own priority. The clips are the same
 * whoever writes them.
 */
export async function fixtureClipsReady(root: string, name: FixtureName, patienceMs: number): Promise<FixtureDone & { waited: number; writtenHere: boolean }> {
  const dir = join(root, name);
  const t0 = Date.now();
  const done = () => JSON.parse(readFileSync(join(dir, 'done.json'), 'utf8')) as FixtureDone;
  for (;;) {
    if (existsSync(join(dir, 'error.json'))) throw new Error(`the ${name} clips were not written: ${readFileSync(join(dir, 'error.json'), 'utf8')}`);
    if (existsSync(join(dir, 'done.json'))) return { ...done(), waited: Date.now() - t0, writtenHere: false };
    const pid = existsSync(join(root, WRITER_PID)) ? Number(readFileSync(join(root, WRITER_PID), 'utf8')) : NaN;
    if (Date.now() - t0 > patienceMs || !alive(pid)) {
      if (alive(pid)) process.kill(pid, 'SIGKILL');
      writeFolder(root, name);
      if (existsSync(join(dir, 'error.json'))) continue;
      return { ...done(), waited: Date.now() - t0, writtenHere: true };
    }
    await new Promise((r) => setTimeout(r, 200));
  }
}

function alive(pid: number): boolean {
  if (!Number.isInteger(pid) || pid <= 0) return false;
  try {
    process.kill(pid, 0);
    return true;
  } catch {
    return false;
  }
}

/**
 * Writes a folder into a scratch folder of this process, then renames it into place: a folder
 * under its final name is always complete, and a second writer's copy is dropped.
 */
function writeFolder(root: string, name: FixtureName): void {
  const dir = join(root, name);
  const scratch = join(root, `${name}.part-${process.pid}`);
  rmSync(scratch, { recursive: true, force: true });
  mkdirSync(scratch, { recursive: true });
  const t0 = Date.now();
  try {
    const extra = FOLDERS[name](scratch);
    writeFileSync(join(scratch, 'done.json'), JSON.stringify({ ms: Date.now() - t0, ...extra }));
  } catch (e) {
    writeFileSync(join(scratch, 'error.json'), JSON.stringify({ message: e instanceof Error ? e.message : String(e) }));
  }
  try {
    renameSync(scratch, dir);
  } catch {
    // Written meanwhile by the other writer: keep that one.
    rmSync(scratch, { recursive: true, force: true });
  }
}

// Only as the setup's process (the tests import the sizes above from here too).
const root = process.env.PP_FIXTURE_CLIPS_DIR;
if (root) {
  // The gestures test runs before the long one: its clips first. A folder removed under it (the
  // run ended first) is no error of the tests'.
  try {
    writeFolder(root, 'gestures');
    writeFolder(root, 'long');
  } catch (e) {
    if (existsSync(root)) throw e;
  }
}
