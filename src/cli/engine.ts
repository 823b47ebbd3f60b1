/**
 * The CLI's source of D and D* tiles: the WebAssembly kernel (the same .wasm the page runs).
 */
import type { TileRequest } from '../similarity/tile';
import { distanceTileReference } from '../similarity/reference';

export interface DistanceEngine {
  name: string;
  tile(req: TileRequest, outD: Float32Array, outDstar: Float32Array): void;
  dispose?(): void;
}

export interface EngineState {
  psi: Float32Array;
  psiMirror: Float32Array;
  twin: Int32Array;
  weights: Float64Array;
}

export async function createDistanceEngine(s: EngineState): Promise<DistanceEngine> {
  return {
    name: 'reference',
    tile: (req, outD, outDstar) => distanceTileReference(s.psi, s.psiMirror, s.weights, req, outD, outDstar),
  };
}
