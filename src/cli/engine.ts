/**
 * The CLI's source of D and D* tiles: the WebAssembly kernel (the same .wasm the page runs),
 * warmed up once so long calls do not run on V8's baseline tier.
 */
import type { TileRequest } from '../similarity/tile';
import { loadSimilarityKernelNodeSync } from '../similarity/kernelNode';

export interface DistanceEngine {
  name: string;
  tile(req: TileRequest, outD: Float32Array, outDstar: Float32Array): void;
  dispose?(): void;
}

export interface EngineState {
  psi: Float32Array;
  twin: Int32Array;
  weights: Float64Array;
}

export async function createDistanceEngine(s: EngineState): Promise<DistanceEngine> {
  const kernel = loadSimilarityKernelNodeSync();
  kernel.setState({ psi: s.psi, twin: s.twin, weights: s.weights });
  kernel.warmUp();
  return {
    name: 'wasm-simd',
    tile: (req, outD, outDstar) => kernel.tile(req, outD, outDstar),
  };
}
