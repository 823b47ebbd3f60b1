/**
 * Reading a video file's frames for frame-by-frame analysis: the WebM and MP4 demuxers
 * (src/camera/webm.ts, mp4.ts). Decoding them is the browser's (tests/e2e/camera.test.ts).
 */
import { existsSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { readVideoTrack } from '../../src/camera/demux';
import { spreadIndices, UnsupportedVideo } from '../../src/camera/videoTrack';
import { InputError } from '../../src/mocap/errors';
import { dataPath, HAS_DATA } from '../dataDir';
import { writeWebm, type WebmFrame } from '../webm';

/** 50 frames at 25 fps, a key frame every 10, each with its own bytes. */
function frames(): WebmFrame[] {
  return Array.from({ length: 50 }, (_, k) => ({
    data: Uint8Array.from({ length: 20 + (k % 7) }, (_, b) => (k * 31 + b) & 0xff),
    timestamp: k * 40_000,
    key: k % 10 === 0,
  }));
}

describe('WebM', () => {
  const variants = [
    { name: 'sized Segment and Clusters, SimpleBlocks', opts: {} },
    { name: 'unknown sizes (a live recording)', opts: { unknownSizes: true } },
    { name: 'BlockGroups, key frames without a ReferenceBlock', opts: { blockGroups: true, clusterFrames: 7 } },
  ];
  it.each(variants)('reads every frame, its time, key flag and bytes: $name', ({ opts }) => {
    const f = frames();
    const bytes = writeWebm(f, { width: 320, height: 240, ...opts });
    const t = readVideoTrack(bytes, 'clip.webm');
    expect([t.container, t.codec, t.codedWidth, t.codedHeight]).toEqual(['webm', 'vp8', 320, 240]);
    expect(t.samples).toHaveLength(50);
    t.samples.forEach((s, k) => {
      expect(s.timestamp).toBe(k * 40_000);
      expect(s.key).toBe(k % 10 === 0);
      expect([...bytes.subarray(s.offset, s.offset + s.size)]).toEqual([...f[k]!.data]);
      if (k < 49) expect(s.duration).toBe(40_000);
    });
  });
  it('maps the codec: VP9 and H.264 (with its avcC as the description)', () => {
    expect(readVideoTrack(writeWebm(frames(), { width: 64, height: 48, codecId: 'V_VP9' }), 'a.webm').codec).toBe('vp09.00.10.08');
    const avcC = Uint8Array.from([1, 0x64, 0x00, 0x1f, 0xff, 0xe1, 0, 0]);
    const avc = readVideoTrack(writeWebm(frames(), { width: 64, height: 48, codecId: 'V_MPEG4/ISO/AVC', codecPrivate: avcC }), 'h.mkv');
    expect(avc.codec).toBe('avc1.64001f');
    expect([...avc.description!]).toEqual([...avcC]);
    expect(() => readVideoTrack(writeWebm(frames(), { width: 64, height: 48, codecId: 'V_THEORA' }), 'b.mkv')).toThrow(/b\.mkv: video codec V_THEORA is not supported/);
  });
  it('keeps the whole frames of a file cut short, and rejects what is not a WebM', () => {
    const bytes = writeWebm(frames(), { width: 64, height: 48, unknownSizes: true });
    const cut = readVideoTrack(bytes.subarray(0, Math.floor(bytes.length * 0.6)), 'cut.webm');
    expect(cut.samples.length).toBeGreaterThan(20);
    expect(cut.samples.length).toBeLessThan(50);
    for (const s of cut.samples) expect(s.offset + s.size).toBeLessThanOrEqual(Math.floor(bytes.length * 0.6));
    const e = (() => { try { readVideoTrack(new Uint8Array([1, 2, 3, 4, 5, 6, 7, 8, 9]), 'noise.webm'); } catch (x) { return x; } return null; })();
    expect(e).toBeInstanceOf(UnsupportedVideo);
    expect(e).toBeInstanceOf(InputError);
    expect((e as InputError).message).toBe('noise.webm: not a WebM or MP4 file');
    expect(() => readVideoTrack(bytes.subarray(0, 60), 'head.webm')).toThrow(/head\.webm: /);
  });
});

describe('spreading background frames over a clip', () => {
  it('picks distinct frames, evenly, the first and last half a gap from the ends', () => {
    expect(spreadIndices(90, 15)).toEqual([3, 9, 15, 21, 27, 33, 39, 45, 51, 57, 63, 69, 75, 81, 87]);
    expect(spreadIndices(4, 15)).toEqual([0, 1, 2, 3]);
    expect(new Set(spreadIndices(275, 15)).size).toBe(15);
  });
});

const clip = dataPath('video', 'short_hamilton_clip.mp4');
describe.skipIf(!HAS_DATA || !existsSync(clip))('MP4 (the real clip in the data folder)', () => {
  it('reads the H.264 track of short_hamilton_clip.mp4: 640×360 at 29.97 fps, every sample', () => {
    const bytes = new Uint8Array(readFileSync(clip));
    const t = readVideoTrack(bytes, 'short_hamilton_clip.mp4');
    // From the data's manifest: 640x360 H.264 29.97 fps. avc1.42c01e: Constrained Baseline, level 3.0.
    expect([t.container, t.codec, t.codedWidth, t.codedHeight]).toEqual(['mp4', 'avc1.42c01e', 640, 360]);
    expect(t.description?.[0]).toBe(1); // avcC configurationVersion
    // The sample count its sample-size table declares, found here by a plain byte search: the
    // first 'stsz' after the video track's handler ('vide').
    const text = Buffer.from(bytes);
    const stsz = text.indexOf('stsz', text.indexOf('vide'));
    const declared = text.readUInt32BE(stsz + 12);
    expect(t.samples).toHaveLength(declared);
    expect(t.samples[0]!.key).toBe(true);
    expect(t.samples.filter((s) => s.key).length).toBeGreaterThan(1);
    for (let k = 1; k < t.samples.length; k++) {
      expect(Math.abs(t.samples[k]!.timestamp - t.samples[k - 1]!.timestamp - 1e6 / 29.97)).toBeLessThan(50);
      // Samples lie in the file, one after another, never overlapping.
      expect(t.samples[k]!.offset).toBeGreaterThanOrEqual(t.samples[k - 1]!.offset + t.samples[k - 1]!.size);
    }
    expect(t.samples.at(-1)!.offset + t.samples.at(-1)!.size).toBeLessThanOrEqual(bytes.length);
    // Every H.264 sample is length-prefixed NAL units filling it exactly.
    for (const s of t.samples.slice(0, 40)) {
      let o = s.offset;
      while (o < s.offset + s.size) o += 4 + text.readUInt32BE(o);
      expect(o).toBe(s.offset + s.size);
    }
  });
});
