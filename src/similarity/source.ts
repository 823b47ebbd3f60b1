/**
 * Where the Z/Z* plot's values come from: a source of tiles of D and D* (or of Z and Z*).
 * The page's similarity pool and the camera's session are sources; the plot only asks.
 */
import type { SourceKind } from './colour';
import type { TileRequest } from './tile';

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
