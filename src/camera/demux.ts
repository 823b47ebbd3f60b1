/** Picks the demuxer by the file's first bytes (never by its name or MIME type). */
import { readMp4Video } from './mp4';
import { readWebmVideo } from './webm';
import { UnsupportedVideo, type VideoTrack } from './videoTrack';

/** The first video track of a WebM/Matroska or MP4/QuickTime file. */
export function readVideoTrack(bytes: Uint8Array, file: string): VideoTrack {
  if (bytes.length >= 4 && bytes[0] === 0x1a && bytes[1] === 0x45 && bytes[2] === 0xdf && bytes[3] === 0xa3) return readWebmVideo(bytes, file);
  const box = bytes.length >= 8 ? String.fromCharCode(bytes[4]!, bytes[5]!, bytes[6]!, bytes[7]!) : '';
  if (/^(ftyp|moov|mdat|free|wide|skip)$/.test(box)) return readMp4Video(bytes, file);
  throw new UnsupportedVideo(file, 'not a WebM or MP4 file');
}
