/**
 * Still images for the CLI: JPEG (jpeg-js) and PNG (pngjs) decoded to RGBA, told apart by
 * their first bytes, with clear InputErrors for anything else, truncated data or images too
 * large to hold.
 */
import { readFileSync, statSync } from 'node:fs';
import jpeg from 'jpeg-js';
import { PNG } from 'pngjs';
import { InputError } from '../mocap/errors';

export interface DecodedImage {
  width: number;
  height: number;
  /** RGBA, rows down. */
  data: Uint8Array;
}

/** Larger images are refused rather than decoded (memory). */
export const MAX_IMAGE_PIXELS = 40_000_000;
const MAX_FILE_BYTES = 200 * 1024 * 1024;

export function decodeImage(file: string, bytes: Uint8Array): DecodedImage {
  if (bytes.length === 0) throw new InputError(file, 0, 'the file is empty');
  const isJpeg = bytes[0] === 0xff && bytes[1] === 0xd8 && bytes[2] === 0xff;
  const isPng = bytes.length >= 8 && Buffer.from(bytes.subarray(0, 8)).equals(Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]));
  if (!isJpeg && !isPng) throw new InputError(file, 0, 'not a JPEG or PNG image');
  let img: DecodedImage;
  try {
    if (isJpeg) {
      const d = jpeg.decode(bytes, { useTArray: true, formatAsRGBA: true, maxResolutionInMP: MAX_IMAGE_PIXELS / 1e6, maxMemoryUsageInMB: 1024 });
      img = { width: d.width, height: d.height, data: d.data };
    } else {
      const d = PNG.sync.read(Buffer.from(bytes));
      if (d.width * d.height > MAX_IMAGE_PIXELS) throw new Error(`${d.width}×${d.height} is larger than ${MAX_IMAGE_PIXELS / 1e6} megapixels`);
      img = { width: d.width, height: d.height, data: new Uint8Array(d.data.buffer, d.data.byteOffset, d.data.byteLength) };
    }
  } catch (e) {
    const why = (e instanceof Error ? e.message : String(e)).split('\n')[0];
    throw new InputError(file, 0, `unreadable ${isJpeg ? 'JPEG' : 'PNG'} image (${why})`);
  }
  if (!(img.width > 0 && img.height > 0) || img.data.length < img.width * img.height * 4) {
    throw new InputError(file, 0, `unreadable ${isJpeg ? 'JPEG' : 'PNG'} image (no pixels)`);
  }
  return img;
}

export function readImage(file: string): DecodedImage {
  let size: number;
  try {
    size = statSync(file).size;
  } catch {
    throw new InputError(file, 0, 'cannot read the file (missing or not accessible)');
  }
  if (size > MAX_FILE_BYTES) throw new InputError(file, 0, `the file is ${Math.round(size / 1048576)} MB, more than ${MAX_FILE_BYTES / 1048576} MB`);
  return decodeImage(file, new Uint8Array(readFileSync(file)));
}
