/**
 * Node-side loading of motion files: the ASF whole (it is small), the AMC streamed in
 * chunks into AmcParser (a 200 MB file is never one string), BVH whole.
 */
import { closeSync, createReadStream, fstatSync, openSync, readFileSync, readSync, statSync } from 'node:fs';
import { basename } from 'node:path';
import { parseAsf, type AsfSkeleton } from '../mocap/asf';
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
  /** The ASF skeleton (ASF/AMC input), for writing AMC on it. */
  skeleton?: AsfSkeleton;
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
  return { clip: clipFromAmc(sk, motion, file), framesInFile: motion.nFrames, trimmed: 0, skeleton: sk };
}

export function loadBvh(path: string, range: { from?: number; to?: number; trimRestPose?: boolean } = {}): LoadedClip {
  const r = parseBvh(readText(path), basename(path), range);
  return { clip: r.clip, framesInFile: r.rows, trimmed: r.trimmed };
}

/** Bytes read to estimate a file's frame count. */
const ESTIMATE_PROBE = 256 << 10;

/**
 * About how many frames a motion file holds, from its first 256 KiB (BVH: its `Frames:` line;
 * AMC: the spacing of frame-number lines times the file's size), or null. Lets the CLI map
 * result memory while the file is still being parsed.
 */
export function estimateFrames(path: string): number | null {
  let fd = -1;
  try {
    fd = openSync(path, 'r');
    const size = fstatSync(fd).size;
    const buf = Buffer.alloc(Math.min(size, ESTIMATE_PROBE));
    const got = readSync(fd, buf, 0, buf.length, 0);
    const text = buf.toString('latin1', 0, got);
    if (/\.bvh$/i.test(path)) {
      const m = /^\s*Frames:\s*(\d+)/m.exec(text);
      return m ? Number(m[1]) : null;
    }
    const heads: number[] = [];
    const re = /^\s*\d+\s*$/gm;
    for (let m = re.exec(text); m; m = re.exec(text)) heads.push(m.index);
    if (heads.length === 0) return null;
    if (got >= size || heads.length < 2) return heads.length;
    const perFrame = (heads[heads.length - 1]! - heads[0]!) / (heads.length - 1);
    return Math.round((size - heads[0]!) / perFrame);
  } catch {
    return null;
  } finally {
    if (fd >= 0) closeSync(fd);
  }
}
