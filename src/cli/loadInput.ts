/**
 * Node-side loading of motion files: the ASF whole (it is small), the AMC streamed in
 * chunks into AmcParser (a 200 MB file is never one string), BVH whole.
 */
import { createReadStream, readFileSync, statSync } from 'node:fs';
import { basename } from 'node:path';
import { parseAsf } from '../mocap/asf';
import { AmcParser } from '../mocap/amc';
import { clipFromAmc } from '../mocap/clip';
import { parseBvh } from '../mocap/bvh';
import { InputError } from '../mocap/errors';
import type { Clip, Progress } from '../mocap/types';

export interface LoadedClip {
  clip: Clip;
  /** Frames (AMC) or MOTION rows (BVH) in the file. */
  framesInFile: number;
  /** Leading rest-pose rows trimmed (BVH). */
  trimmed: number;
}

function readText(path: string): string {
  try {
    return readFileSync(path, 'utf8');
  } catch (e) {
    throw new InputError(basename(path), 0, `cannot read: ${(e as NodeJS.ErrnoException).code ?? String(e)}`);
  }
}

export async function loadAsfAmc(asfPath: string, amcPath: string, onProgress?: Progress): Promise<LoadedClip> {
  const sk = parseAsf(readText(asfPath), basename(asfPath));
  const file = basename(amcPath);
  let size = 0;
  try {
    size = statSync(amcPath).size;
  } catch (e) {
    throw new InputError(file, 0, `cannot read: ${(e as NodeJS.ErrnoException).code ?? String(e)}`);
  }
  const parser = new AmcParser(sk, file, size);
  let seen = 0;
  await new Promise<void>((resolve, reject) => {
    const stream = createReadStream(amcPath, { encoding: 'utf8', highWaterMark: 4 << 20 });
    stream.on('data', (chunk) => {
      try {
        parser.push(chunk as string);
        seen += (chunk as string).length;
        onProgress?.(size ? Math.min(1, seen / size) : 0);
      } catch (e) {
        stream.destroy();
        reject(e);
      }
    });
    stream.on('error', (e) => reject(new InputError(file, 0, `cannot read: ${(e as NodeJS.ErrnoException).code ?? String(e)}`)));
    stream.on('end', () => resolve());
  });
  const motion = parser.finish();
  return { clip: clipFromAmc(sk, motion, file), framesInFile: motion.nFrames, trimmed: 0 };
}

export function loadBvh(path: string, range: { from?: number; to?: number; trimRestPose?: boolean } = {}): LoadedClip {
  const r = parseBvh(readText(path), basename(path), range);
  return { clip: r.clip, framesInFile: r.rows, trimmed: r.trimmed };
}
