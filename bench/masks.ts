/**
 * Mask similarity throughput (Z and Z* together, docs/camera.md §3): the plain-TypeScript reference
 * on G × G grids, a TypeScript popcount on the same bit-packed masks the kernel reads, and the
 * WebAssembly kernel (vector and scalar popcount), in one process on the same masks. Ratios
 * matter, not absolute numbers: the machine is shared. The last line is the kernel's speedup
 * over the reference.
 *
 *   npx tsx bench/masks.ts
 */
import { figureMask, performancePose, type Performance } from '../src/camera/figure';
import { centredGrid, gridSpecFor } from '../src/camera/grid';
import { loadMasksKernelNode } from '../src/node/masksKernelNode';
import { maskOverlapTileReference, overlapRatio, packGrid, wordsPerMask } from '../src/camera/overlap';

const G = 96;
const W = 640;
const H = 480;
const N = 1200;
/** The reference is slow: it runs on the first REF_N frames only. */
const REF_N = 160;
const log = (s = '') => process.stdout.write(s + '\n');

// Realistic masks: the test performance (both arms, one arm), swaying across the frame.
const perf: Performance = { width: W, height: H, fps: 30, emptyFrames: 0, symmetricFrames: N / 2, oneArmFrames: N / 2 };
const spec = gridSpecFor(W, H, G);
const grids = new Uint8Array(N * G * G);
for (let k = 0; k < N; k++) {
  grids.set(centredGrid(figureMask(performancePose(perf, k)!, W, H), W, H, spec).grid, k * G * G);
}

function time(fn: () => void, minMs = 400): number {
  fn();
  let reps = 0;
  const t0 = performance.now();
  let t: number;
  do { fn(); reps++; t = performance.now(); } while (t - t0 < minMs);
  return (t - t0) / reps;
}

// 1. Reference: the definition on unpacked grids.
const refOutZ = new Float32Array(REF_N * REF_N), refOutZs = new Float32Array(REF_N * REF_N);
const refMs = time(() => maskOverlapTileReference(grids, G, { i0: 0, i1: REF_N, j0: 0, j1: REF_N }, refOutZ, refOutZs));
const refRate = (REF_N * REF_N) / (refMs / 1000);

// 2. TypeScript on the packed masks (32-bit SWAR popcount), what a careful JS port would do.
const wpm = wordsPerMask(G);
const packed = new Uint32Array(N * wpm), mirrored = new Uint32Array(N * wpm), counts = new Float64Array(N);
for (let k = 0; k < N; k++) {
  counts[k] = packGrid(grids.subarray(k * G * G, (k + 1) * G * G), G, packed.subarray(k * wpm, (k + 1) * wpm));
  packGrid(grids.subarray(k * G * G, (k + 1) * G * G), G, mirrored.subarray(k * wpm, (k + 1) * wpm), true);
}
const pop = (x: number) => {
  x -= (x >>> 1) & 0x55555555;
  x = (x & 0x33333333) + ((x >>> 2) & 0x33333333);
  return (((x + (x >>> 4)) & 0x0f0f0f0f) * 0x01010101) >>> 24;
};
const packN = 400;
const tsZ = new Float32Array(packN * packN), tsZs = new Float32Array(packN * packN);
const packedMs = time(() => {
  for (let i = 0; i < packN; i++) {
    const a = i * wpm;
    for (let j = 0; j < packN; j++) {
      const b = j * wpm;
      let z = 0, zs = 0;
      for (let k = 0; k < wpm; k++) { const x = packed[a + k]!; z += pop(x & packed[b + k]!); zs += pop(x & mirrored[b + k]!); }
      tsZ[i * packN + j] = overlapRatio(z, counts[i]!, counts[j]!);
      tsZs[i * packN + j] = overlapRatio(zs, counts[i]!, counts[j]!);
    }
  }
});
const packedRate = (packN * packN) / (packedMs / 1000);

// 3. The kernel.
const kernel = loadMasksKernelNode();
kernel.configure(G);
for (let k = 0; k < N; k++) kernel.setFrameGrid(k, grids.subarray(k * G * G, (k + 1) * G * G));
kernel.warmUp();
const z = new Float32Array(N * N), zs = new Float32Array(N * N);
const wasmMs = time(() => kernel.tile({ i0: 0, i1: N, j0: 0, j1: N }, z, zs), 800);
kernel.scalar = true;
const scalarMs = time(() => kernel.tile({ i0: 0, i1: N, j0: 0, j1: N }, z, zs), 800);
kernel.scalar = false;
const wasmRate = (N * N) / (wasmMs / 1000);
const scalarRate = (N * N) / (scalarMs / 1000);

// The kernel agrees with the reference (exactly) on the frames both computed.
let mismatches = 0;
const check = new Float32Array(REF_N * REF_N), checkS = new Float32Array(REF_N * REF_N);
kernel.tile({ i0: 0, i1: REF_N, j0: 0, j1: REF_N }, check, checkS);
for (let k = 0; k < REF_N * REF_N; k++) if (check[k] !== refOutZ[k] || checkS[k] !== refOutZs[k]) mismatches++;

// 4. What the live plot needs per frame: one row against the longest rolling window.
const rowZ = new Float32Array(900), rowZs = new Float32Array(900);
const rowMs = time(() => kernel.row(N - 1, N - 900, N, rowZ, rowZs));

log(`mask similarity, ${G}×${G} grids (${wpm} words), Z and Z* per pair, ${N} frames of a synthetic performer at ${W}×${H}`);
log(`  TS reference (unpacked grids)   ${(refRate / 1e3).toFixed(1)} k pairs/s  (${REF_N}² pairs)`);
log(`  TS popcount on packed masks     ${(packedRate / 1e3).toFixed(1)} k pairs/s  (${packN}² pairs)`);
log(`  WASM scalar i64.popcnt          ${(scalarRate / 1e6).toFixed(2)} M pairs/s  (${N}² pairs)`);
log(`  WASM SIMD i8x16.popcnt          ${(wasmRate / 1e6).toFixed(2)} M pairs/s  (${N}² pairs)`);
log(`  one live row against 900 frames: ${(rowMs * 1000).toFixed(0)} µs`);
log(`  kernel vs reference on ${REF_N}² pairs: ${mismatches === 0 ? 'identical' : `${mismatches} MISMATCHES`}`);
log(`mask kernel speedup wasm/packed-TS: ${(wasmRate / packedRate).toFixed(1)}`);
log(`mask kernel speedup wasm/reference: ${(wasmRate / refRate).toFixed(1)}`);
if (mismatches) process.exitCode = 1;
