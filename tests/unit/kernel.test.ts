/**
 * The WebAssembly kernel (workers/wasm/similarity.ts, built by scripts/build-wasm.mjs) against
 * the plain-TypeScript reference, on random and real CMU Ψ; and the worker pool on Node's
 * worker_threads with the same .wasm.
 */
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { parseAmc } from '../../src/mocap/amc';
import { parseAsf } from '../../src/mocap/asf';
import { parseBvh } from '../../src/mocap/bvh';
import { clipFromAmc } from '../../src/mocap/clip';
import { bodyState, mirrorState, selectFrames, type BodyState } from '../../src/mocap/state';
import { instantiateSimilarityKernel, kernelScratchBytes, planTerms, type SimilarityKernel } from '../../src/similarity/kernel';
import { createSimilarityPoolNode, distanceMatrices, loadSimilarityKernelNode } from '../../src/node/kernelNode';
import type { SimilarityPool } from '../../src/similarity/pool';
import { tileShape, type TileRequest } from '../../src/similarity/tile';
import { describeData, listData, readData } from '../dataDir';
import { largestDifference as maxAbsDiff, randomPsi, referenceTile as reference, TWIN15, type RandomState as State } from './kernel-fixtures';

const TOL = 1e-6;
function expectMatchesReference(k: SimilarityKernel, st: State, req: TileRequest): void {
  const { rows, cols } = tileShape(req);
  const D = new Float32Array(rows * cols).fill(NaN);
  const Dstar = new Float32Array(rows * cols).fill(NaN);
  k.tile(req, D, Dstar);
  const ref = reference(st, req);
  expect(maxAbsDiff(D, ref.D), `D of ${JSON.stringify(req)}`).toBeLessThan(TOL);
  expect(maxAbsDiff(Dstar, ref.Dstar), `D* of ${JSON.stringify(req)}`).toBeLessThan(TOL);
}

let kernel: SimilarityKernel;
beforeAll(async () => { kernel = await loadSimilarityKernelNode(); });

describe('WASM kernel on random Ψ', () => {
  const equal15 = new Float64Array(15).fill(1 / 15);

  it('matches the reference on full tiles of odd sizes and N not a multiple of 4', () => {
    for (const N of [1, 2, 3, 5, 7, 37, 130]) {
      const st = { psi: randomPsi(N, 15, N), twin: TWIN15, weights: equal15 };
      kernel.setState(st);
      expectMatchesReference(kernel, st, { i0: 0, i1: N, j0: 0, j1: N });
    }
  });

  it('matches on edge tiles, thin tiles, rectangles and steps > 1', () => {
    const N = 203;
    const st = { psi: randomPsi(N, 15, 99), twin: TWIN15, weights: equal15 };
    kernel.setState(st);
    const tiles: TileRequest[] = [
      { i0: N - 1, i1: N, j0: 0, j1: N }, // last row
      { i0: 0, i1: N, j0: N - 1, j1: N }, // last column
      { i0: N - 1, i1: N, j0: N - 1, j1: N }, // last cell
      { i0: 17, i1: 18, j0: 40, j1: 41 },
      { i0: 3, i1: 90, j0: 101, j1: 102 }, { i0: 3, i1: 90, j0: 101, j1: 103 },
      { i0: 3, i1: 90, j0: 101, j1: 104 }, { i0: 3, i1: 90, j0: 101, j1: 105 }, // 1..4 columns: lane tails
      { i0: 150, i1: 203, j0: 7, j1: 64 }, // off-diagonal rectangle
      { i0: 0, i1: N, j0: 0, j1: N, step: 2 },
      { i0: 1, i1: N, j0: 2, j1: N - 1, step: 3 },
      { i0: 5, i1: 200, j0: 0, j1: 203, step: 7 },
      { i0: 0, i1: N, j0: 0, j1: N, step: N }, // one sample
      { i0: 0, i1: N, j0: 0, j1: N, step: 250 }, // step beyond N
    ];
    for (const t of tiles) expectMatchesReference(kernel, st, t);
  });

  it('writes nothing for empty tiles, and the next tile is still right', () => {
    const st = { psi: randomPsi(10, 15, 1), twin: TWIN15, weights: equal15 };
    kernel.setState(st);
    expect(tileShape({ i0: 4, i1: 4, j0: 0, j1: 10 })).toEqual({ rows: 0, cols: 10 });
    expect(tileShape({ i0: 0, i1: 10, j0: 6, j1: 6 })).toEqual({ rows: 10, cols: 0 });
    // Zero-length outputs are enough for an empty tile; larger ones are left untouched.
    kernel.tile({ i0: 4, i1: 4, j0: 0, j1: 10 }, new Float32Array(0), new Float32Array(0));
    const D = new Float32Array(8).fill(-7);
    const Dstar = new Float32Array(8).fill(-9);
    for (const req of [{ i0: 4, i1: 4, j0: 0, j1: 10 }, { i0: 0, i1: 10, j0: 6, j1: 6 }, { i0: 10, i1: 10, j0: 10, j1: 10 }]) {
      kernel.tile(req, D, Dstar);
      expect([...D], JSON.stringify(req)).toEqual(new Array(8).fill(-7));
      expect([...Dstar], JSON.stringify(req)).toEqual(new Array(8).fill(-9));
    }
    expectMatchesReference(kernel, st, { i0: 0, i1: 10, j0: 0, j1: 10 });
  });

  it('weights the mirror term by the row joint, also for unequal twin weights', () => {
    const N = 41;
    const w = Float64Array.from([3, 1, 1, 2, 1, 1, 1, 4, 2, 0.5, 1, 1, 3, 2, 0]);
    const sum = w.reduce((a, b) => a + b, 0);
    const st = { psi: randomPsi(N, 15, 7), twin: TWIN15, weights: w.map((x) => x / sum) };
    kernel.setState(st);
    expectMatchesReference(kernel, st, { i0: 0, i1: N, j0: 0, j1: N });
  });

  it('handles other joint sets: 13 joints, interleaved twins, a single joint', () => {
    // Daz BVH: no thorax or upperneck (5 axial + 4 pairs).
    const twin13 = Int32Array.from([0, 1, 2, 3, 4, 9, 10, 11, 12, 5, 6, 7, 8]);
    // Twins not grouped by side and an odd number of axial joints.
    const twin6 = Int32Array.from([3, 1, 5, 0, 4, 2]);
    for (const [twin, N] of [[twin13, 33], [twin6, 19], [Int32Array.from([0]), 9]] as const) {
      const J = twin.length;
      const st = { psi: randomPsi(N, J, J * 31), twin, weights: new Float64Array(J).fill(1 / J) };
      kernel.setState(st);
      expectMatchesReference(kernel, st, { i0: 0, i1: N, j0: 0, j1: N });
      expectMatchesReference(kernel, st, { i0: 1, i1: N, j0: 0, j1: N - 2, step: 2 });
    }
  });

  it('satisfies D_aa = 0, D_ab = D_ba and D*_ab = D*_ba', () => {
    const N = 77;
    const st = { psi: randomPsi(N, 15, 5), twin: TWIN15, weights: equal15 };
    const { D, Dstar } = distanceMatrices(st);
    for (let a = 0; a < N; a++) {
      expect(Math.abs(D[a * N + a]!)).toBeLessThan(TOL);
      for (let b = 0; b < a; b++) {
        expect(Math.abs(D[a * N + b]! - D[b * N + a]!)).toBeLessThan(TOL);
        expect(Math.abs(Dstar[a * N + b]! - Dstar[b * N + a]!)).toBeLessThan(TOL);
      }
    }
    // A symmetric pose (Ψ = WΨ) has D*_aa = 0: mirror frame 0 onto itself.
    const sym = Float64Array.from(st.psi.subarray(0, 60));
    const m = mirrorState(sym, TWIN15);
    for (let k = 0; k < 60; k++) sym[k] = (sym[k]! + m[k]!) / 2;
    for (let j = 0; j < 15; j++) {
      const q = sym.subarray(j * 4, j * 4 + 4);
      const n = Math.hypot(...q);
      for (let c = 0; c < 4; c++) q[c] = q[c]! / n;
    }
    const one = distanceMatrices({ psi: sym, twin: TWIN15, weights: equal15 });
    expect(Math.abs(one.Dstar[0]!)).toBeLessThan(TOL);
    expect(Dstar.some((v, i) => i % (N + 1) === 0 && v > 0.01)).toBe(true); // random poses are not symmetric
  });

  it('never holds N × N for a small tile of a long state', async () => {
    const N = 4000;
    const k2 = await loadSimilarityKernelNode(); // fresh: memory never shrinks
    const st = { psi: randomPsi(N, 15, 3), twin: TWIN15, weights: equal15 };
    k2.setState(st);
    const req = { i0: 2000, i1: 3000, j0: 500, j1: 1500 };
    const D = new Float32Array(1000 * 1000);
    const Dstar = new Float32Array(1000 * 1000);
    k2.tile(req, D, Dstar);
    // Ψ (0.96 MB) + packed columns + one chunk of rows: far below N² floats (64 MB).
    expect(k2.memory.buffer.byteLength).toBeLessThan(8 << 20);
    const ref = reference(st, { i0: 2990, i1: 3000, j0: 500, j1: 1500 });
    expect(maxAbsDiff(D.subarray(990 * 1000), ref.D)).toBeLessThan(TOL);
    expect(maxAbsDiff(Dstar.subarray(990 * 1000), ref.Dstar)).toBeLessThan(TOL);
  });

  it('rejects bad input with clear messages', () => {
    const psi = randomPsi(4, 3, 1);
    expect(() => kernel.setState({ psi, twin: Int32Array.from([1, 2, 0]), weights: [1, 1, 1] })).toThrow(/involution/);
    expect(() => kernel.setState({ psi, twin: Int32Array.from([0, 1, 5]), weights: [1, 1, 1] })).toThrow(/not a joint index/);
    expect(() => kernel.setState({ psi, twin: Int32Array.from([0, 1, 2]), weights: [1, -1, 1] })).toThrow(/≥ 0/);
    expect(() => kernel.setState({ psi: psi.subarray(1), twin: Int32Array.from([0, 1, 2]), weights: [1, 1, 1] })).toThrow(/multiple of 3 joints/);
    kernel.setState({ psi, twin: Int32Array.from([0, 1, 2]), weights: [1, 1, 1] });
    const out = new Float32Array(100);
    expect(() => kernel.tile({ i0: 0, i1: 5, j0: 0, j1: 4 }, out, out)).toThrow(/outside the 4 frames/);
    expect(() => kernel.tile({ i0: 0, i1: 4, j0: 0, j1: 4, step: 0 }, out, out)).toThrow(/step/);
    expect(() => kernel.tile({ i0: 0, i1: 4, j0: 0, j1: 4 }, new Float32Array(15), null)).toThrow(/holds 15 values/);
  });

  it('loads from bytes, and runs two kernels on one shared memory', async () => {
    const dir = new URL('../../workers/wasm/build/', import.meta.url);
    const own = await instantiateSimilarityKernel(readFileSync(new URL('similarity.wasm', dir)));
    expect(own.shared).toBe(false);
    const sharedBytes = readFileSync(new URL('similarity.shared.wasm', dir));
    await expect(instantiateSimilarityKernel(sharedBytes)).rejects.toThrow(/imports its memory/);
    const memory = new WebAssembly.Memory({ initial: 2, maximum: 16384, shared: true });
    await expect(instantiateSimilarityKernel(readFileSync(new URL('similarity.wasm', dir)), memory)).rejects.toThrow(/has its own/);
    const [a, b] = await Promise.all([instantiateSimilarityKernel(sharedBytes, memory), instantiateSimilarityKernel(sharedBytes, memory)]);
    const N = 45;
    const st = { psi: randomPsi(N, 15, 21), twin: TWIN15, weights: new Float64Array(15).fill(1 / 15) };
    // Ψ once, then each kernel its own scratch and half of the rows of one output.
    const psiPtr = 65536;
    memory.grow(40);
    new Float32Array(memory.buffer, psiPtr, st.psi.length).set(st.psi);
    const outD = psiPtr + st.psi.length * 4;
    const outS = outD + N * N * 4;
    const scratch = Math.ceil((outS + N * N * 4) / 64) * 64;
    const req = { i0: 0, i1: N, j0: 0, j1: N };
    a.attachState(psiPtr, N, st.twin, st.weights);
    b.attachState(psiPtr, N, st.twin, st.weights);
    a.computeRows(a.prepare(req, scratch), 0, 20, outD, outS);
    b.computeRows(b.prepare(req, scratch + kernelScratchBytes(N, 15)), 20, N, outD + 20 * N * 4, outS + 20 * N * 4);
    const ref = reference(st, req);
    expect(maxAbsDiff(new Float32Array(memory.buffer, outD, N * N), ref.D)).toBeLessThan(TOL);
    expect(maxAbsDiff(new Float32Array(memory.buffer, outS, N * N), ref.Dstar)).toBeLessThan(TOL);
    expect(() => a.tile(req, new Float32Array(N * N), null)).toThrow(/own memory/);
  });

  it('plans axial joints first, then each limb joint with its twin', () => {
    const p = planTerms(TWIN15, new Float64Array(15).fill(1));
    expect(Array.from(p.order)).toEqual([0, 1, 2, 3, 4, 5, 6, 7, 11, 8, 12, 9, 13, 10, 14]);
    expect([p.nAxial, p.nPairs, p.wsum]).toEqual([7, 4, 15]);
    expect(kernelScratchBytes(1000, 15)).toBeLessThan(1 << 20);
  });
});

interface Vectors {
  source: string;
  selection: string;
  N: number;
  joints: string[];
  pairs: Array<{ i: number; j: number; D: number; Dstar: number }>;
}

/** The frame selections of shared/data/vectors/README.md. */
function vectorState(v: Vectors): { state: BodyState; full: BodyState; step: number } {
  const amc = /^cmu\/asf\/(\S+) \+ cmu\/amc\/(\S+)$/.exec(v.source);
  if (amc) {
    const sk = parseAsf(readData('cmu', 'asf', amc[1]!), amc[1]!);
    const full = bodyState(clipFromAmc(sk, parseAmc(readData('cmu', 'amc', amc[2]!), sk, amc[2]!)));
    if (v.selection === 'all frames') return { state: full, full, step: 1 };
    const every = /every (\d+)\w* frame from frame 1/.exec(v.selection);
    if (every) {
      const step = Number(every[1]);
      return { state: selectFrames(full, 0, full.nFrames, step), full, step };
    }
  }
  const bvh = /^cmu\/bvh\/(\S+)$/.exec(v.source);
  const rows = /MOTION rows (\d+)\.\.(\d+)/.exec(v.selection);
  if (bvh && rows) {
    const s = bodyState(parseBvh(readData('cmu', 'bvh', bvh[1]!), bvh[1]!, { from: Number(rows[1]), to: Number(rows[2]) }).clip);
    return { state: s, full: s, step: 1 };
  }
  throw new Error(`kernel test: unknown vector selection "${v.source}" / "${v.selection}"`);
}

describeData('WASM kernel on real CMU data', () => {
  it('07_03 (walk): every pair of the whole clip matches the reference', () => {
    const sk = parseAsf(readData('cmu', 'asf', '07.asf'), '07.asf');
    const s = bodyState(clipFromAmc(sk, parseAmc(readData('cmu', 'amc', '07_03.amc'), sk, '07_03.amc')));
    expect(s.nFrames).toBe(415);
    kernel.setState(s);
    const N = s.nFrames;
    expectMatchesReference(kernel, s, { i0: 0, i1: N, j0: 0, j1: N });
    expectMatchesReference(kernel, s, { i0: 100, i1: 415, j0: 0, j1: 207, step: 5 });
  });

  const files = listData('.json', 'vectors');
  it('finds the four vector files', () => expect(files.length).toBeGreaterThanOrEqual(4));
  it.each(files)('%s: D and D* of the listed pairs to 1e-6', (f) => {
    const v = JSON.parse(readData('vectors', f)) as Vectors;
    const { state, full, step } = vectorState(v);
    expect(state.nFrames).toBe(v.N);
    expect(state.joints).toEqual(v.joints);
    const { D, Dstar } = distanceMatrices(state);
    const N = state.nFrames;
    for (const p of v.pairs) {
      expect(Math.abs(D[p.i * N + p.j]! - p.D), `D(${p.i}, ${p.j})`).toBeLessThan(TOL);
      expect(Math.abs(Dstar[p.i * N + p.j]! - p.Dstar), `D*(${p.i}, ${p.j})`).toBeLessThan(TOL);
    }
    if (step > 1) {
      // The kernel's own sampling step on the full clip gives the same matrix.
      const sub = distanceMatrices(full, { i0: 0, i1: full.nFrames, j0: 0, j1: full.nFrames, step });
      expect(sub.rows).toBe(N);
      expect(maxAbsDiff(sub.D, D)).toBe(0);
      expect(maxAbsDiff(sub.Dstar, Dstar)).toBe(0);
    }
  });
});

describe('SimilarityPool on worker_threads (same host and .wasm as the browser)', () => {
  const N = 301;
  const st = { psi: randomPsi(N, 15, 11), twin: TWIN15, weights: new Float64Array(15).fill(1 / 15) };
  const pools: SimilarityPool[] = [];
  afterAll(() => { for (const p of pools) p.dispose(); });

  it.each([true, false])('shared memory %s: splits by rows, equals the kernel, reports progress', async (shared) => {
    const pool = await createSimilarityPoolNode({ workers: 2, shared, sharedWindowBytes: 1 << 16 });
    pools.push(pool);
    expect(pool.shared).toBe(shared);
    expect(pool.size).toBe(2);
    await expect(pool.compute({ i0: 0, i1: 1, j0: 0, j1: 1 })).rejects.toThrow(/no state/);
    pool.setState(st);
    for (const req of [{ i0: 0, i1: N, j0: 0, j1: N }, { i0: 7, i1: N, j0: 3, j1: 250, step: 4 }, { i0: 300, i1: 301, j0: 0, j1: 5 }]) {
      const seen: number[] = [];
      const r = await pool.compute(req, { onProgress: (f) => seen.push(f) });
      const k = distanceMatrices(st, req);
      expect([r.rows, r.cols]).toEqual([k.rows, k.cols]);
      // Same kernel, same arithmetic per cell, whatever the split: bit-identical.
      expect(maxAbsDiff(r.D, k.D)).toBe(0);
      expect(maxAbsDiff(r.Dstar, k.Dstar)).toBe(0);
      expect(seen.at(-1)).toBe(1);
      expect(seen.every((f, i) => i === 0 || f >= seen[i - 1]!)).toBe(true);
    }
    // Reused output buffers.
    const out = { D: new Float32Array(N * N), Dstar: new Float32Array(N * N) };
    const r = await pool.compute({ i0: 0, i1: N, j0: 0, j1: N }, { out });
    expect(r.D.buffer).toBe(out.D.buffer);
    expect(Math.abs(r.Dstar[N + 2]! - reference(st, { i0: 1, i1: 2, j0: 2, j1: 3 }).Dstar[0]!)).toBeLessThan(TOL);
  });

  it('cancels superseded and aborted requests with an AbortError, then keeps working', async () => {
    const pool = await createSimilarityPoolNode({ workers: 2, shared: true });
    pools.push(pool);
    pool.setState(st);
    const first = pool.compute({ i0: 0, i1: N, j0: 0, j1: N });
    const second = pool.compute({ i0: 0, i1: N, j0: 0, j1: N, step: 2 });
    const ac = new AbortController();
    const third = pool.compute({ i0: 0, i1: N, j0: 0, j1: N }, { signal: ac.signal });
    ac.abort();
    const settled = await Promise.allSettled([first, second, third]);
    for (const s of settled) {
      expect(s.status).toBe('rejected');
      expect((s as PromiseRejectedResult).reason.name).toBe('AbortError');
    }
    const pre = new AbortController();
    pre.abort();
    await expect(pool.compute({ i0: 0, i1: 2, j0: 0, j1: 2 }, { signal: pre.signal })).rejects.toMatchObject({ name: 'AbortError' });
    // A new state supersedes a running request too.
    const running = pool.compute({ i0: 0, i1: N, j0: 0, j1: N });
    const other = { ...st, psi: randomPsi(50, 15, 12) };
    pool.setState(other);
    await expect(running).rejects.toMatchObject({ name: 'AbortError' });
    const r = await pool.compute({ i0: 0, i1: 50, j0: 0, j1: 50 });
    expect(maxAbsDiff(r.D, distanceMatrices(other).D)).toBe(0);
    await expect(pool.compute({ i0: 0, i1: 51, j0: 0, j1: 50 })).rejects.toThrow(/not inside the 50 frames/);
  });
});
