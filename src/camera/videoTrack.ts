/**
 * A video file's first video track as encoded samples, read by our own demuxers (webm.ts,
 * mp4.ts, chosen by demux.ts) so that every frame can be decoded, in order, whatever the
 * machine's speed: the browser's <video> element plays in real time and skips what it cannot
 * show. Pure (no DOM): the page hands the samples to WebCodecs' VideoDecoder.
 */
import { InputError } from '../mocap/errors';

export interface EncodedSample {
  /** Presentation time, microseconds from the file's time zero. */
  timestamp: number;
  /** Until the next frame, microseconds (0 when unknown). */
  duration: number;
  /** A key frame: decoding may start here. */
  key: boolean;
  /** Bytes [offset, offset + size) of the file. */
  offset: number;
  size: number;
}

export interface VideoTrack {
  container: 'webm' | 'mp4';
  /** WebCodecs codec string, e.g. "vp8", "vp09.00.10.08", "avc1.42c01e". */
  codec: string;
  codedWidth: number;
  codedHeight: number;
  /** Codec configuration (avcC, …) for VideoDecoder.configure, when the codec needs one. */
  description?: Uint8Array;
  /** In decode order (for the decoder); VideoDecoder outputs frames in presentation order. */
  samples: EncodedSample[];
}

/**
 * The file is not a container we read, or its video track is not one we can hand on (the page
 * then lets the browser's own player seek through it). Byte files have no lines: line 0.
 */
export class UnsupportedVideo extends InputError {
  constructor(file: string, readonly reason: string) {
    super(file, 0, reason);
    this.name = 'UnsupportedVideo';
  }
}

/** Indices of `count` samples spread evenly over presentation order (for the background). */
export function spreadIndices(total: number, count: number): number[] {
  const k = Math.min(total, count);
  return Array.from({ length: k }, (_, i) => Math.min(total - 1, Math.floor(((i + 0.5) * total) / k)));
}
