/**
 * MP4 / QuickTime (ISO base media file format): the first video track's samples from its
 * sample tables (stts, ctts, stss, stsc, stsz, stco/co64). H.264 (avc1/avc3) and VP9 (vp09)
 * tracks; fragmented files (moof) are not read here.
 */
import { UnsupportedVideo, type EncodedSample, type VideoTrack } from './videoTrack';

interface Box { type: string; start: number; dataStart: number; end: number }

export function readMp4Video(bytes: Uint8Array, file: string): VideoTrack {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const bad = (what: string): never => { throw new UnsupportedVideo(file, `not a readable MP4 file (${what})`); };
  const u32 = (o: number) => (o + 4 <= bytes.length ? view.getUint32(o) : bad('truncated'));
  const u16 = (o: number) => (o + 2 <= bytes.length ? view.getUint16(o) : bad('truncated'));

  function boxesIn(start: number, end: number): Box[] {
    const out: Box[] = [];
    for (let o = start; o + 8 <= end;) {
      let size = u32(o);
      const type = String.fromCharCode(bytes[o + 4]!, bytes[o + 5]!, bytes[o + 6]!, bytes[o + 7]!);
      let header = 8;
      if (size === 1) {
        size = u32(o + 8) * 2 ** 32 + u32(o + 12);
        header = 16;
      } else if (size === 0) size = end - o;
      if (size < header || o + size > end) bad(`box "${type}" overruns its parent`);
      out.push({ type, start: o, dataStart: o + header, end: o + size });
      o += size;
    }
    return out;
  }
  const child = (b: Box, type: string) => boxesIn(b.dataStart, b.end).find((c) => c.type === type);
  const path = (b: Box | undefined, ...types: string[]) => types.reduce<Box | undefined>((p, t) => (p ? child(p, t) : undefined), b);

  const top = boxesIn(0, bytes.length);
  const moov = top.find((b) => b.type === 'moov');
  if (!moov) bad('no moov box');
  if (top.some((b) => b.type === 'moof')) throw new UnsupportedVideo(file, 'fragmented MP4 is not supported');
  const trak = boxesIn(moov!.dataStart, moov!.end).filter((b) => b.type === 'trak').find((t) => {
    const hdlr = path(t, 'mdia', 'hdlr');
    return hdlr !== undefined && String.fromCharCode(...bytes.subarray(hdlr.dataStart + 8, hdlr.dataStart + 12)) === 'vide';
  });
  if (!trak) throw new UnsupportedVideo(file, 'no video track');
  const mdhd = path(trak, 'mdia', 'mdhd') ?? bad('no mdhd');
  const timescale = bytes[mdhd.dataStart] === 1 ? u32(mdhd.dataStart + 20) : u32(mdhd.dataStart + 12);
  if (!timescale) bad('zero timescale');
  const stbl = path(trak, 'mdia', 'minf', 'stbl') ?? bad('no sample table');
  const table = (type: string) => child(stbl, type);

  // Sample description: the codec and its configuration.
  const stsd = table('stsd') ?? bad('no stsd');
  const entry = boxesIn(stsd.dataStart + 8, stsd.end)[0] ?? bad('empty stsd');
  const codedWidth = u16(entry.dataStart + 24);
  const codedHeight = u16(entry.dataStart + 26);
  const config = boxesIn(entry.dataStart + 78, entry.end);
  let codec: string;
  let description: Uint8Array | undefined;
  if (entry.type === 'avc1' || entry.type === 'avc3') {
    const avcC = config.find((b) => b.type === 'avcC') ?? bad('no avcC');
    description = bytes.subarray(avcC.dataStart, avcC.end);
    codec = `avc1.${[description[1]!, description[2]!, description[3]!].map((b) => b.toString(16).padStart(2, '0')).join('')}`;
  } else if (entry.type === 'vp09') {
    const vpcC = config.find((b) => b.type === 'vpcC') ?? bad('no vpcC');
    const d = vpcC.dataStart + 4; // after version and flags
    const two = (v: number) => String(v).padStart(2, '0');
    codec = `vp09.${two(bytes[d]!)}.${two(bytes[d + 1]!)}.${two(bytes[d + 2]! >> 4)}`;
  } else {
    throw new UnsupportedVideo(file, `video codec "${entry.type}" is not supported (H.264 or VP9 are)`);
  }

  // Sizes.
  const stsz = table('stsz') ?? bad('no stsz');
  const uniform = u32(stsz.dataStart + 4);
  const count = u32(stsz.dataStart + 8);
  const size = (k: number) => (uniform || u32(stsz.dataStart + 12 + 4 * k));
  // Offsets: chunks, and samples per chunk.
  const stco = table('stco');
  const co64 = table('co64');
  const chunkTable = stco ?? co64 ?? bad('no chunk offsets');
  const chunks = u32(chunkTable.dataStart + 4);
  const chunkOffset = (c: number) => (stco ? u32(stco.dataStart + 8 + 4 * c) : u32(co64!.dataStart + 8 + 8 * c) * 2 ** 32 + u32(co64!.dataStart + 12 + 8 * c));
  const stsc = table('stsc') ?? bad('no stsc');
  const runs = u32(stsc.dataStart + 4);
  const offsets = new Float64Array(count);
  let k = 0;
  for (let r = 0; r < runs && k < count; r++) {
    const firstChunk = u32(stsc.dataStart + 8 + 12 * r) - 1;
    const perChunk = u32(stsc.dataStart + 12 + 12 * r);
    const nextFirst = r + 1 < runs ? u32(stsc.dataStart + 8 + 12 * (r + 1)) - 1 : chunks;
    for (let c = firstChunk; c < nextFirst && k < count; c++) {
      let o = chunkOffset(c);
      for (let s = 0; s < perChunk && k < count; s++, k++) {
        offsets[k] = o;
        o += size(k);
      }
    }
  }
  if (k < count) bad('the chunk tables hold fewer samples than stsz');
  // Decode times, composition offsets, sync samples.
  const stts = table('stts') ?? bad('no stts');
  const dts = new Float64Array(count);
  let t = 0;
  k = 0;
  for (let e = 0, n = u32(stts.dataStart + 4); e < n && k < count; e++) {
    const runCount = u32(stts.dataStart + 8 + 8 * e);
    const delta = u32(stts.dataStart + 12 + 8 * e);
    for (let s = 0; s < runCount && k < count; s++, k++) { dts[k] = t; t += delta; }
  }
  for (; k < count; k++) dts[k] = t;
  const pts = Float64Array.from(dts);
  const ctts = table('ctts');
  if (ctts) {
    const signed = bytes[ctts.dataStart] === 1;
    k = 0;
    for (let e = 0, n = u32(ctts.dataStart + 4); e < n && k < count; e++) {
      const runCount = u32(ctts.dataStart + 8 + 8 * e);
      const raw = u32(ctts.dataStart + 12 + 8 * e);
      const off = signed ? raw | 0 : raw;
      for (let s = 0; s < runCount && k < count; s++, k++) pts[k] = dts[k]! + off;
    }
  }
  const stss = table('stss');
  const key = new Uint8Array(count).fill(stss ? 0 : 1);
  if (stss) for (let e = 0, n = u32(stss.dataStart + 4); e < n; e++) { const s = u32(stss.dataStart + 8 + 4 * e) - 1; if (s < count) key[s] = 1; }

  // Times from the first presented frame (composition offsets may start above zero).
  let first = Infinity;
  for (let s = 0; s < count; s++) first = Math.min(first, pts[s]!);
  const us = (v: number) => Math.round(((v - first) * 1e6) / timescale);
  const samples: EncodedSample[] = [];
  for (let s = 0; s < count; s++) {
    if (offsets[s]! + size(s) > bytes.length) break; // a file cut short: keep the whole samples
    samples.push({ timestamp: us(pts[s]!), duration: 0, key: key[s] === 1, offset: offsets[s]!, size: size(s) });
  }
  if (samples.length === 0) throw new UnsupportedVideo(file, 'the video track has no frames');
  if (!samples[0]!.key) bad('the first frame is not a key frame');
  const order = samples.map((_, i) => i).sort((a, b) => samples[a]!.timestamp - samples[b]!.timestamp);
  for (let i = 0; i + 1 < order.length; i++) samples[order[i]!]!.duration = samples[order[i + 1]!]!.timestamp - samples[order[i]!]!.timestamp;
  return { container: 'mp4', codec, codedWidth, codedHeight, description, samples };
}
