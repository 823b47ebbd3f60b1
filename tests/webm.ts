/**
 * A minimal WebM writer for tests (Matroska/EBML as the specification lays it out): one video
 * track of encoded frames, in Clusters of SimpleBlocks, or BlockGroups, with known sizes or
 * with the unknown sizes a live recorder writes. The end-to-end tests wrap VideoEncoder's
 * output in it to get a file whose every frame they know.
 */

export interface WebmFrame {
  /** Encoded bytes. */
  data: Uint8Array;
  /** Presentation time, microseconds. */
  timestamp: number;
  key: boolean;
}

export interface WebmOptions {
  width: number;
  height: number;
  /** Matroska CodecID (default V_VP8), and its CodecPrivate if any. */
  codecId?: string;
  codecPrivate?: Uint8Array;
  /** Segment and Clusters of unknown size, as MediaRecorder writes them. */
  unknownSizes?: boolean;
  /** Frames as BlockGroups (key frames without a ReferenceBlock) instead of SimpleBlocks. */
  blockGroups?: boolean;
  /** A new Cluster every this many frames (default 30). */
  clusterFrames?: number;
}

const UNKNOWN = new Uint8Array([0x01, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff]);

function idBytes(id: number): Uint8Array {
  const out: number[] = [];
  for (let v = id; v > 0; v = Math.floor(v / 256)) out.unshift(v & 0xff);
  return Uint8Array.from(out);
}

/** An 8-byte size vint. */
function sizeBytes(n: number): Uint8Array {
  const out = new Uint8Array(8);
  out[0] = 0x01;
  for (let k = 7, v = n; k >= 1; k--, v = Math.floor(v / 256)) out[k] = v & 0xff;
  return out;
}

function concat(parts: Uint8Array[]): Uint8Array {
  const out = new Uint8Array(parts.reduce((a, p) => a + p.length, 0));
  let o = 0;
  for (const p of parts) { out.set(p, o); o += p.length; }
  return out;
}

function el(id: number, ...payload: Uint8Array[]): Uint8Array {
  const body = concat(payload);
  return concat([idBytes(id), sizeBytes(body.length), body]);
}

function openEl(id: number, ...payload: Uint8Array[]): Uint8Array {
  return concat([idBytes(id), UNKNOWN, ...payload]);
}

function uint(id: number, v: number): Uint8Array {
  const bytes: number[] = [];
  for (let x = v; bytes.length === 0 || x > 0; x = Math.floor(x / 256)) bytes.unshift(x & 0xff);
  return el(id, Uint8Array.from(bytes));
}

function str(id: number, s: string): Uint8Array {
  return el(id, new TextEncoder().encode(s));
}

export function writeWebm(frames: WebmFrame[], o: WebmOptions): Uint8Array {
  const header = el(0x1a45dfa3,
    uint(0x4286, 1), uint(0x42f7, 1), uint(0x42f2, 4), uint(0x42f3, 8), str(0x4282, 'webm'), uint(0x4287, 2), uint(0x4285, 2));
  const info = el(0x1549a966, uint(0x2ad7b1, 1_000_000), str(0x4d80, 'pp-tests'), str(0x5741, 'pp-tests'));
  const tracks = el(0x1654ae6b, el(0xae,
    uint(0xd7, 1), uint(0x73c5, 1), uint(0x83, 1), str(0x86, o.codecId ?? 'V_VP8'),
    ...(o.codecPrivate ? [el(0x63a2, o.codecPrivate)] : []),
    el(0xe0, uint(0xb0, o.width), uint(0xba, o.height))));
  const per = o.clusterFrames ?? 30;
  const clusters: Uint8Array[] = [];
  for (let c = 0; c < frames.length; c += per) {
    const group = frames.slice(c, c + per);
    const clusterMs = Math.round(group[0]!.timestamp / 1000);
    const blocks = group.map((f) => {
      const rel = Math.round(f.timestamp / 1000) - clusterMs;
      const head = new Uint8Array([0x81, (rel >> 8) & 0xff, rel & 0xff, o.blockGroups ? 0 : f.key ? 0x80 : 0]);
      const payload = concat([head, f.data]);
      if (!o.blockGroups) return el(0xa3, payload);
      return f.key ? el(0xa0, el(0xa1, payload)) : el(0xa0, el(0xa1, payload), uint(0xfb, 1));
    });
    const body = [uint(0xe7, clusterMs), ...blocks];
    clusters.push(o.unknownSizes ? openEl(0x1f43b675, ...body) : el(0x1f43b675, ...body));
  }
  const segment = o.unknownSizes ? openEl(0x18538067, info, tracks, ...clusters) : el(0x18538067, info, tracks, ...clusters);
  return concat([header, segment]);
}
