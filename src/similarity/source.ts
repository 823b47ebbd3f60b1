/**
 * Where a triangle plot's values come from, independent of the view that draws them: a clip's
 * D and D* from the pool (src/app/similarity.ts), a camera recording's Z and Z*. The plot only asks.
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
