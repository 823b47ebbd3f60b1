/**
 * A recording read out whole (docs/camera.md §4): as the source of the page's triangle view,
 * and as the .npy files of Z and Z* the panel downloads. Pure: the view only triggers the
 * downloads.
 */
import { abortError } from '../lib/workerClient';
import { encodeNpy } from '../similarity/npy';
import { tileShape, type TileRequest } from '../similarity/tile';
import type { MaskSession } from './session';

/** Rows of an exported matrix at most: beyond, it is sampled (4096² float32 is already 64 MB). */
export const NPY_MAX_ROWS = 4096;

/** A file name's stem for the exports: the video's name without its extension, or "camera". */
export function recordingStem(fileName: string): string {
  return (fileName || 'camera').replace(/\.[a-z0-9]+$/i, '').replace(/[^\w.-]+/g, '_');
}

export interface NpyFile {
  name: string;
  type: string;
  bytes: Uint8Array;
}

/**
 * Z and Z* of the whole recording as two .npy files, `<stem>_Z.npy` and `<stem>_Zstar.npy`;
 * sampled every k-th frame (k the least that keeps `maxRows` rows) and named `_step<k>` then.
 */
export function recordingNpy(session: MaskSession, stem: string, maxRows = NPY_MAX_ROWS): NpyFile[] {
  const n = session.length;
  if (!n) return [];
  const step = Math.ceil(n / maxRows);
  const rows = Math.ceil(n / step);
  const z = new Float32Array(rows * rows), zs = new Float32Array(rows * rows);
  session.tile({ i0: 0, i1: n, j0: 0, j1: n, step }, z, zs);
  const tag = step > 1 ? `_step${step}` : '';
  const type = 'application/octet-stream';
  return [
    { name: `${stem}_Z${tag}.npy`, type, bytes: encodeNpy(z, [rows, rows]) },
    { name: `${stem}_Zstar${tag}.npy`, type, bytes: encodeNpy(zs, [rows, rows]) },
  ];
}

/** The recording as a triangle view's source (its shape is the view's TriangleSource). */
export interface RecordingSource {
  n: number;
  fps: number;
  kind: 'similarity';
  label: string;
  tile(req: TileRequest, signal: AbortSignal): Promise<{ a: Float32Array; b: Float32Array; rows: number; cols: number }>;
}

/** The frames recorded so far, Z and Z* (later frames are not part of it). */
export function recordingSource(session: MaskSession, label: string): RecordingSource {
  const n = session.length;
  return {
    n, fps: session.fps(), kind: 'similarity', label,
    tile: (req, signal) => new Promise((resolve, reject) => {
      if (signal.aborted) { reject(abortError()); return; }
      const { rows, cols } = tileShape(req);
      const a = new Float32Array(rows * cols), b = new Float32Array(rows * cols);
      // Clamp to the frames recorded when the source was made.
      session.tile({ ...req, i1: Math.min(req.i1, n), j1: Math.min(req.j1, n) }, a, b);
      resolve({ a, b, rows, cols });
    }),
  };
}
