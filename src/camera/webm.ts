/**
 * WebM / Matroska: the first video track's frames (Matroska specification, EBML). Reads what
 * browsers and encoders write, including MediaRecorder's live files whose Segment and Clusters
 * have an unknown size (they end where an element that cannot be their child begins).
 */
import { UnsupportedVideo, type EncodedSample, type VideoTrack } from './videoTrack';

const ID = {
  EBML: 0x1a45dfa3, Segment: 0x18538067, Info: 0x1549a966, TimecodeScale: 0x2ad7b1, Tracks: 0x1654ae6b,
  TrackEntry: 0xae, TrackNumber: 0xd7, TrackType: 0x83, CodecID: 0x86, CodecPrivate: 0x63a2, Video: 0xe0,
  PixelWidth: 0xb0, PixelHeight: 0xba, Cluster: 0x1f43b675, Timecode: 0xe7, SimpleBlock: 0xa3,
  BlockGroup: 0xa0, Block: 0xa1, ReferenceBlock: 0xfb,
} as const;

/** Children of a Segment: where a Cluster of unknown size ends. */
const SEGMENT_LEVEL = new Set([0x114d9b74, ID.Info, ID.Tracks, ID.Cluster, 0x1c53bb6b, 0x1043a770, 0x1254c367, 0x1941a469]);
const UNKNOWN = -1;

interface Element { id: number; start: number; dataStart: number; size: number }

/** Matroska CodecID → WebCodecs codec string. */
function codecString(codecId: string, priv: Uint8Array | undefined, file: string): string {
  if (codecId === 'V_VP8') return 'vp8';
  // Profile 0, level 1, 8 bit: decoders take the stream's own header for the rest.
  if (codecId === 'V_VP9') return 'vp09.00.10.08';
  if (codecId === 'V_AV1') return 'av01.0.08M.08';
  if (codecId === 'V_MPEG4/ISO/AVC' && priv && priv.length >= 4) {
    return `avc1.${[priv[1]!, priv[2]!, priv[3]!].map((b) => b.toString(16).padStart(2, '0')).join('')}`;
  }
  throw new UnsupportedVideo(file, `video codec ${codecId} is not supported (VP8, VP9, AV1 or H.264 are)`);
}

export function readWebmVideo(bytes: Uint8Array, file: string): VideoTrack {
  const end = bytes.length;
  const bad = (what: string): never => { throw new UnsupportedVideo(file, `not a readable WebM file (${what})`); };

  /** A variable-length integer at o: its length and value (marker bit removed unless `keepMarker`). */
  function vint(o: number, keepMarker: boolean): { len: number; value: number; allOnes: boolean } {
    if (o >= end) bad('truncated');
    const first = bytes[o]!;
    let len = 1;
    while (len <= 8 && !(first & (0x80 >> (len - 1)))) len++;
    if (len > 8 || o + len > end) bad(`bad element header at byte ${o}`);
    let value = keepMarker ? first : first & (0xff >> len);
    let allOnes = value === (0xff >> len);
    for (let k = 1; k < len; k++) {
      const b = bytes[o + k]!;
      value = value * 256 + b;
      if (b !== 0xff) allOnes = false;
    }
    return { len, value, allOnes };
  }

  function element(o: number): Element {
    const id = vint(o, true);
    const size = vint(o + id.len, false);
    const dataStart = o + id.len + size.len;
    return { id: id.value, start: o, dataStart, size: size.allOnes ? UNKNOWN : size.value };
  }

  function uint(e: Element): number {
    let v = 0;
    for (let k = 0; k < e.size; k++) v = v * 256 + bytes[e.dataStart + k]!;
    return v;
  }

  function children(e: Element, limit: number, visit: (c: Element) => void): void {
    const stop = e.size === UNKNOWN ? limit : Math.min(limit, e.dataStart + e.size);
    for (let o = e.dataStart; o < stop;) {
      const c = element(o);
      if (c.size === UNKNOWN) bad('an element of unknown size inside a track entry');
      visit(c);
      o = c.dataStart + c.size;
    }
  }

  const head = element(0);
  if (head.id !== ID.EBML) bad('no EBML header');
  let o = head.dataStart + head.size;
  let segment: Element | null = null;
  while (o < end) {
    const e = element(o);
    if (e.id === ID.Segment) { segment = e; break; }
    if (e.size === UNKNOWN) bad('an unknown-size element before the Segment');
    o = e.dataStart + e.size;
  }
  if (!segment) bad('no Segment');
  const segEnd = segment!.size === UNKNOWN ? end : Math.min(end, segment!.dataStart + segment!.size);

  let timecodeScale = 1_000_000; // nanoseconds per tick, Matroska's default
  let track: { number: number; codecId: string; priv?: Uint8Array; width: number; height: number } | null = null;
  const samples: EncodedSample[] = [];

  function block(e: Element, clusterTime: number, keyFromFlags: boolean | null): void {
    const tn = vint(e.dataStart, false);
    if (!track || tn.value !== track.number) return;
    const p = e.dataStart + tn.len;
    if (p + 3 > e.dataStart + e.size) bad('truncated block');
    const rel = ((bytes[p]! << 8) | bytes[p + 1]!) << 16 >> 16;
    const flags = bytes[p + 2]!;
    if (flags & 0x06) throw new UnsupportedVideo(file, 'laced video blocks are not supported');
    const ticks = clusterTime + rel;
    samples.push({
      timestamp: Math.round((ticks * timecodeScale) / 1000),
      duration: 0,
      key: keyFromFlags ?? (flags & 0x80) !== 0,
      offset: p + 3,
      size: e.dataStart + e.size - (p + 3),
    });
  }

  for (o = segment!.dataStart; o < segEnd;) {
    const e = element(o);
    if (e.id === ID.Info) {
      children(e, segEnd, (c) => { if (c.id === ID.TimecodeScale) timecodeScale = uint(c); });
    } else if (e.id === ID.Tracks) {
      children(e, segEnd, (t) => {
        if (t.id !== ID.TrackEntry || track) return;
        let number = 0;
        let type = 0;
        let codecId = '';
        let priv: Uint8Array | undefined;
        let width = 0;
        let height = 0;
        children(t, segEnd, (c) => {
          if (c.id === ID.TrackNumber) number = uint(c);
          else if (c.id === ID.TrackType) type = uint(c);
          else if (c.id === ID.CodecID) codecId = String.fromCharCode(...bytes.subarray(c.dataStart, c.dataStart + c.size)).replace(/\0+$/, '');
          else if (c.id === ID.CodecPrivate) priv = bytes.subarray(c.dataStart, c.dataStart + c.size);
          else if (c.id === ID.Video) {
            children(c, segEnd, (v) => {
              if (v.id === ID.PixelWidth) width = uint(v);
              else if (v.id === ID.PixelHeight) height = uint(v);
            });
          }
        });
        if (type === 1) track = { number, codecId, priv, width, height };
      });
    } else if (e.id === ID.Cluster) {
      let clusterTime = 0;
      const stop = e.size === UNKNOWN ? segEnd : Math.min(segEnd, e.dataStart + e.size);
      let c = e.dataStart;
      while (c < stop) {
        const x = element(c);
        if (e.size === UNKNOWN && SEGMENT_LEVEL.has(x.id)) break;
        if (x.size === UNKNOWN) bad('an unknown-size element inside a Cluster');
        if (x.dataStart + x.size > end) break; // a file cut short: keep the whole blocks before
        if (x.id === ID.Timecode) clusterTime = uint(x);
        else if (x.id === ID.SimpleBlock) block(x, clusterTime, null);
        else if (x.id === ID.BlockGroup) {
          let inner: Element | null = null;
          let referenced = false;
          children(x, stop, (g) => {
            if (g.id === ID.Block) inner = g;
            else if (g.id === ID.ReferenceBlock) referenced = true;
          });
          if (inner) block(inner, clusterTime, !referenced);
        }
        c = x.dataStart + x.size;
      }
      o = c;
      continue;
    }
    if (e.size === UNKNOWN) bad('an unknown-size element that is not a Cluster');
    o = e.dataStart + e.size;
  }

  if (!track) throw new UnsupportedVideo(file, 'no video track');
  const t = track as { number: number; codecId: string; priv?: Uint8Array; width: number; height: number };
  if (samples.length === 0) throw new UnsupportedVideo(file, 'the video track has no frames');
  if (!samples[0]!.key) bad('the first frame is not a key frame');
  // Durations from presentation order (equal to decode order for VP8/VP9/AV1 in WebM).
  const order = samples.map((_, k) => k).sort((a, b) => samples[a]!.timestamp - samples[b]!.timestamp);
  for (let k = 0; k + 1 < order.length; k++) samples[order[k]!]!.duration = samples[order[k + 1]!]!.timestamp - samples[order[k]!]!.timestamp;
  const codec = codecString(t.codecId, t.priv, file);
  return {
    container: 'webm', codec, codedWidth: t.width, codedHeight: t.height,
    description: t.codecId === 'V_MPEG4/ISO/AVC' || t.codecId === 'V_AV1' ? t.priv : undefined,
    samples,
  };
}
