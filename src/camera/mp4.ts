/**
 * MP4 / QuickTime (ISO base media file format): the first video track's samples from its
 * sample tables (stts, ctts, stss, stsc, stsz, stco/co64), or, in a fragmented file (what
 * MediaRecorder writes), from its movie fragments (moof: tfhd, tfdt, trun, with the trex
 * defaults). H.264 (avc1/avc3) and VP9 (vp09) tracks.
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

  const fragments = top.filter((b) => b.type === 'moof');
  if (fragments.length > 0) {
    const trackId = u32((path(trak, 'tkhd') ?? bad('no tkhd')).dataStart + (bytes[path(trak, 'tkhd')!.dataStart] === 1 ? 20 : 12));
    const samples = fragmentSamples(fragments, trackId);
    return { container: 'mp4', codec, codedWidth, codedHeight, description, samples: finishSamples(samples, timescale) };
  }

  /** Samples of the track's movie fragments, times in the track's timescale. */
  function fragmentSamples(moofs: Box[], trackId: number): RawSample[] {
    // Defaults for the track from mvex/trex, overridden per fragment by tfhd.
    const trex = boxesIn(moov!.dataStart, moov!.end).filter((b) => b.type === 'mvex')
      .flatMap((m) => boxesIn(m.dataStart, m.end)).find((b) => b.type === 'trex' && u32(b.dataStart + 4) === trackId);
    const trexDuration = trex ? u32(trex.dataStart + 12) : 0;
    const trexSize = trex ? u32(trex.dataStart + 16) : 0;
    const trexFlags = trex ? u32(trex.dataStart + 20) : 0;
    const out: RawSample[] = [];
    let nextDts = 0;
    for (const moof of moofs) {
      for (const traf of boxesIn(moof.dataStart, moof.end).filter((b) => b.type === 'traf')) {
        const tfhd = child(traf, 'tfhd') ?? bad('no tfhd');
        const hf = u32(tfhd.dataStart) & 0xffffff;
        if (u32(tfhd.dataStart + 4) !== trackId) continue;
        let o = tfhd.dataStart + 8;
        let base = moof.start; // default-base-is-moof, and the first traf's base otherwise
        if (hf & 0x1) { base = u32(o) * 2 ** 32 + u32(o + 4); o += 8; }
        if (hf & 0x2) o += 4;
        let defDuration = trexDuration;
        let defSize = trexSize;
        let defFlags = trexFlags;
        if (hf & 0x8) { defDuration = u32(o); o += 4; }
        if (hf & 0x10) { defSize = u32(o); o += 4; }
        if (hf & 0x20) defFlags = u32(o); // the last optional field of tfhd
        const tfdt = child(traf, 'tfdt');
        if (tfdt) nextDts = bytes[tfdt.dataStart] === 1 ? u32(tfdt.dataStart + 4) * 2 ** 32 + u32(tfdt.dataStart + 8) : u32(tfdt.dataStart + 4);
        let dataEnd = base;
        for (const trun of boxesIn(traf.dataStart, traf.end).filter((b) => b.type === 'trun')) {
          const version = bytes[trun.dataStart]!;
          const rf = u32(trun.dataStart) & 0xffffff;
          const n = u32(trun.dataStart + 4);
          let p = trun.dataStart + 8;
          let offset = dataEnd;
          if (rf & 0x1) { offset = base + (u32(p) | 0); p += 4; }
          let firstFlags: number | null = null;
          if (rf & 0x4) { firstFlags = u32(p); p += 4; }
          for (let k = 0; k < n; k++) {
            let duration = defDuration;
            let size = defSize;
            let flags = k === 0 && firstFlags !== null ? firstFlags : defFlags;
            let cto = 0;
            if (rf & 0x100) { duration = u32(p); p += 4; }
            if (rf & 0x200) { size = u32(p); p += 4; }
            if (rf & 0x400) { flags = u32(p); p += 4; if (k === 0 && firstFlags !== null) flags = firstFlags; }
            if (rf & 0x800) { const raw = u32(p); cto = version === 1 ? raw | 0 : raw; p += 4; }
            // sample_is_non_sync_sample is bit 16 of the sample flags.
            out.push({ pts: nextDts + cto, key: (flags & 0x10000) === 0, offset, size });
            offset += size;
            nextDts += duration;
          }
          dataEnd = offset;
        }
      }
    }
    return out;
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

  const raw: RawSample[] = [];
  for (let s = 0; s < count; s++) raw.push({ pts: pts[s]!, key: key[s] === 1, offset: offsets[s]!, size: size(s) });
  return { container: 'mp4', codec, codedWidth, codedHeight, description, samples: finishSamples(raw, timescale) };

  /** Microsecond times from the first presented frame, durations, and the whole samples only. */
  function finishSamples(raw: RawSample[], scale: number): EncodedSample[] {
    // Composition offsets may start above zero: times count from the first presented frame.
    let first = Infinity;
    for (const r of raw) first = Math.min(first, r.pts);
    const us = (v: number) => Math.round(((v - first) * 1e6) / scale);
    const samples: EncodedSample[] = [];
    for (const r of raw) {
      if (r.offset + r.size > bytes.length) break; // a file cut short: keep the whole samples
      samples.push({ timestamp: us(r.pts), duration: 0, key: r.key, offset: r.offset, size: r.size });
    }
    if (samples.length === 0) throw new UnsupportedVideo(file, 'the video track has no frames');
    if (!samples[0]!.key) bad('the first frame is not a key frame');
    const order = samples.map((_, i) => i).sort((a, b) => samples[a]!.timestamp - samples[b]!.timestamp);
    for (let i = 0; i + 1 < order.length; i++) samples[order[i]!]!.duration = samples[order[i + 1]!]!.timestamp - samples[order[i]!]!.timestamp;
    return samples;
  }
}

/** One sample before timing is finished: presentation time in the track's timescale. */
interface RawSample { pts: number; key: boolean; offset: number; size: number }
