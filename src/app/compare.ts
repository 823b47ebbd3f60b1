/**
 * Two loaded clips against each other (docs/compare.md §5): the rectangle of D and D* between every
 * frame of A (across) and of B (up), from the page's similarity pool, and what it says — the
 * dynamic-time-warping path, the sensitivity, the share of mirror-side alignment — read as the
 * command line reads it (readCrossRectangle).
 *
 *   const c = await compareClips(a, b, { signal });
 *   c.reading.path.meanCost      // 0 for a clip against itself
 */
import { crossRequest, crossState, readCrossRectangle, type CrossReading } from '../similarity/cross';
import type { TileRequest } from '../similarity/tile';
import type { PageClip } from './clipData';
import { computeTile, releaseClip, type TileResult, type TileStateOwner } from './similarity';

/** The rectangle's longer side at most, in cells: both axes are subsampled alike to fit. */
export const COMPARE_MAX_SIDE = 800;

export interface Comparison {
  a: PageClip;
  b: PageClip;
  /** Every `step`-th frame of each clip; D[r · cols + c] pairs A's frame c·step with B's r·step. */
  step: number;
  rows: number;
  cols: number;
  D: Float32Array;
  Dstar: Float32Array;
  reading: CrossReading;
  /** The joints compared (both clips have them), and those left out of each. */
  joints: string[];
  droppedA: string[];
  droppedB: string[];
}

export type CompareTiles = (owner: TileStateOwner, req: TileRequest, signal?: AbortSignal) => Promise<TileResult>;

const poolTiles: CompareTiles = (owner, req, signal) => computeTile(owner, req, { signal });

/** Compares two clips (either may be the same clip). Throws when they share no joint of the body model. */
export async function compareClips(a: PageClip, b: PageClip, opts: { signal?: AbortSignal; tiles?: CompareTiles } = {}): Promise<Comparison> {
  const input = (c: PageClip) => ({ name: c.name, nFrames: c.nFrames, joints: c.state.joints, twin: c.state.twin, weights: c.state.weights, psi: c.state.psi });
  const cross = crossState(input(a), input(b));
  const step = Math.max(1, Math.ceil(Math.max(cross.nA, cross.nB) / COMPARE_MAX_SIDE));
  // The pool computes on A's frames followed by B's; this owner stands for that joint state.
  const owner: TileStateOwner = { state: { psi: cross.psi, twin: cross.twin, weights: cross.weights } };
  try {
    const t = await (opts.tiles ?? poolTiles)(owner, crossRequest(cross, step), opts.signal);
    return {
      a, b, step, rows: t.rows, cols: t.cols, D: t.D, Dstar: t.Dstar,
      reading: readCrossRectangle(t.D, t.Dstar, t.rows, t.cols),
      joints: cross.joints, droppedA: cross.droppedA, droppedB: cross.droppedB,
    };
  } finally {
    releaseClip(owner);
  }
}
