/**
 * YUV4MPEG2 (.y4m) writer: Chromium's fake webcam (--use-file-for-fake-video-capture) plays
 * such a file frame by frame, so end-to-end tests can show the camera a scene whose truth they
 * know. 4:2:0 chroma (C420jpeg: chroma sited between the luma samples, 2×2 averages).
 */

/** The stream header line. fps is an integer rate (F<fps>:1). */
export function y4mHeader(width: number, height: number, fps: number): Uint8Array {
  if (width % 2 || height % 2) throw new RangeError(`y4m: 4:2:0 needs even sizes, not ${width}×${height}`);
  if (!Number.isInteger(fps) || fps <= 0) throw new RangeError(`y4m: fps must be a positive integer, not ${fps}`);
  return ascii(`YUV4MPEG2 W${width} H${height} F${fps}:1 Ip A1:1 C420jpeg\n`);
}

const FRAME = ascii('FRAME\n');

/** Bytes of one frame (the FRAME line plus the Y, U and V planes). */
export function y4mFrameBytes(width: number, height: number): number {
  return FRAME.length + width * height * 3 / 2;
}

/**
 * One frame from RGBA, BT.601 studio range (Y 16..235, U/V 16..240): the range Chromium
 * assumes for camera frames without colour metadata, so it shows back the RGB drawn.
 */
export function y4mFrame(rgba: ArrayLike<number>, width: number, height: number, out = new Uint8Array(y4mFrameBytes(width, height))): Uint8Array {
  if (rgba.length < width * height * 4) throw new RangeError(`y4m: frame has ${rgba.length} bytes, ${width}×${height} RGBA needs ${width * height * 4}`);
  out.set(FRAME, 0);
  const yOff = FRAME.length;
  const uOff = yOff + width * height;
  const vOff = uOff + (width * height) / 4;
  for (let p = 0, q = 0; p < width * height; p++, q += 4) {
    const r = rgba[q]!, g = rgba[q + 1]!, b = rgba[q + 2]!;
    out[yOff + p] = clamp(Math.round(16 + (65.481 * r + 128.553 * g + 24.966 * b) / 255));
  }
  const cw = width / 2;
  for (let cy = 0; cy < height / 2; cy++) {
    for (let cx = 0; cx < cw; cx++) {
      let r = 0, g = 0, b = 0;
      for (let dy = 0; dy < 2; dy++) {
        for (let dx = 0; dx < 2; dx++) {
          const q = ((2 * cy + dy) * width + 2 * cx + dx) * 4;
          r += rgba[q]!; g += rgba[q + 1]!; b += rgba[q + 2]!;
        }
      }
      r /= 4; g /= 4; b /= 4;
      out[uOff + cy * cw + cx] = clamp(Math.round(128 + (-37.797 * r - 74.203 * g + 112 * b) / 255));
      out[vOff + cy * cw + cx] = clamp(Math.round(128 + (112 * r - 93.786 * g - 18.214 * b) / 255));
    }
  }
  return out;
}

/** A whole file in memory (small clips); for long ones write header and frames in a stream. */
export function encodeY4m(frames: Iterable<ArrayLike<number>>, width: number, height: number, fps: number): Uint8Array {
  const parts: Uint8Array[] = [y4mHeader(width, height, fps)];
  for (const f of frames) parts.push(y4mFrame(f, width, height));
  let n = 0;
  for (const p of parts) n += p.length;
  const out = new Uint8Array(n);
  let o = 0;
  for (const p of parts) { out.set(p, o); o += p.length; }
  return out;
}

/** Reads a .y4m written by this module back to RGBA frames (round trips in tests). */
export function decodeY4m(bytes: Uint8Array): { width: number; height: number; fps: number; frames: Uint8ClampedArray[] } {
  const nl = bytes.indexOf(10);
  if (nl < 0) throw new Error('y4m: no header line');
  const header = String.fromCharCode(...bytes.subarray(0, nl));
  if (!header.startsWith('YUV4MPEG2 ')) throw new Error(`y4m: not a YUV4MPEG2 stream (${header.slice(0, 20)})`);
  const field = (k: string) => header.split(' ').find((t) => t.startsWith(k))?.slice(1);
  const width = Number(field('W'));
  const height = Number(field('H'));
  const [fn, fd] = (field('F') ?? '30:1').split(':').map(Number);
  const fps = fn! / (fd || 1);
  const frames: Uint8ClampedArray[] = [];
  const planeBytes = width * height * 3 / 2;
  let o = nl + 1;
  while (o < bytes.length) {
    const e = bytes.indexOf(10, o);
    if (e < 0 || String.fromCharCode(...bytes.subarray(o, o + 5)) !== 'FRAME') throw new Error(`y4m: frame ${frames.length}: missing FRAME marker at byte ${o}`);
    o = e + 1;
    if (o + planeBytes > bytes.length) throw new Error(`y4m: frame ${frames.length} is truncated`);
    const rgba = new Uint8ClampedArray(width * height * 4);
    const uOff = o + width * height;
    const vOff = uOff + (width * height) / 4;
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        const Y = (bytes[o + y * width + x]! - 16) * (255 / 219);
        const c = (y >> 1) * (width >> 1) + (x >> 1);
        const U = (bytes[uOff + c]! - 128) * (255 / 224);
        const V = (bytes[vOff + c]! - 128) * (255 / 224);
        const q = (y * width + x) * 4;
        rgba[q] = Y + 1.402 * V;
        rgba[q + 1] = Y - 0.344136 * U - 0.714136 * V;
        rgba[q + 2] = Y + 1.772 * U;
        rgba[q + 3] = 255;
      }
    }
    frames.push(rgba);
    o += planeBytes;
  }
  return { width, height, fps, frames };
}

function clamp(v: number): number {
  return v < 0 ? 0 : v > 255 ? 255 : v;
}

function ascii(s: string): Uint8Array {
  const out = new Uint8Array(s.length);
  for (let k = 0; k < s.length; k++) out[k] = s.charCodeAt(k);
  return out;
}
