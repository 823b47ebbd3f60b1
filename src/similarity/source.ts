/**
 * Where a triangle plot's values come from, independent of the view that draws them: a clip's
 * D and D* from the pool (src/app/similarity.ts), a camera recording's Z and Z*.
 */
import type { TileRequest } from './tile';

/**
 * What the tile values mean. 'distance': D and D* in [0, 1], shown as exp(−βD).
 * 'similarity': Z and Z* already in [0, 1] (e.g. body images, chapter 4), shown as they are.
 */
export type SourceKind = 'distance' | 'similarity';

export interface TileValues { a: Float32Array; b: Float32Array; rows: number; cols: number }

export interface TriangleSource {
  /** Number of frames. */
  n: number;
  /** Frames per second, for the time axes. */
  fps: number;
  kind: SourceKind;
  /** Names the exports and the plot's description, e.g. the clip's file name. */
  label?: string;
  /** Values of a rectangle of pairs, row-major rows × cols (see TileRequest). Reject on abort. */
  tile(req: TileRequest, signal: AbortSignal): Promise<TileValues>;
}
