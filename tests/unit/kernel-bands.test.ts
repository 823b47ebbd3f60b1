/**
 * The upper-triangle path of the similarity kernel: upper requests, the mirror into the lower
 * triangle (in the kernel's memory and in plain TypeScript), the pool's symmetric and
 * in-place results, memory mapped ahead of time, work-balanced row splits, and the NPY files
 * streamed in bands. Oracles: the plain TypeScript reference and the shared reference vectors.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { parseAmc } from '../../src/mocap/amc';
import { parseAsf } from '../../src/mocap/asf';
import { clipFromAmc } from '../../src/mocap/clip';
import { bodyState, selectFrames } from '../../src/mocap/state';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createKernelEngine, createMappedKernelEngine, createPoolEngine } from '../../src/cli/engine';
import { writeRectNpy, writeSymmetricNpy } from '../../src/cli/npyWriter';
import { decodeNpy } from '../../src/similarity/npy';
import type { SimilarityKernel } from '../../src/similarity/kernel';
import { createSimilarityPoolNode, loadSimilarityKernelNode, prefaultMemory } from '../../src/node/kernelNode';
import { sharedSimilarityMemory, type SimilarityPool } from '../../src/similarity/pool';
import { claimSize } from '../../src/similarity/host';
import { fillLowerFromUpper } from '../../src/similarity/symmetric';
import { firstUpperColumn, splitRows, tileShape, wantedCells, type TileRequest } from '../../src/similarity/tile';
import { describeData, listData, readData } from '../dataDir';
import { EQUAL15, largestDifference, randomPsi, referenceTile, TWIN15 } from './kernel-fixtures';

const TOL = 1e-6;
const reference = referenceTile;
const maxDiff = largestDifference;

let kernel: SimilarityKernel;
beforeAll(async () => { kernel = await loadSimilarityKernelNode(); });

describe('upper requests', () => {
  it('compute exactly the cells with j ≥ i, equal to the reference, and never write the others', () => {
    const N = 97;
    const st = { psi: randomPsi(N, 15, 3), twin: TWIN15, weights: EQUAL15 };
    kernel.setState(st);
    const requests: TileRequest[] = [
      { i0: 0, i1: N, j0: 0, j1: N, upper: true },
      { i0: 0, i1: N, j0: 0, j1: N, step: 3, upper: true },
      { i0: 10, i1: 60, j0: 0, j1: N, upper: true }, // rows of a band, all columns
      { i0: 10, i1: 60, j0: 10, j1: N, upper: true }, // the CLI's NPY band
      { i0: 5, i1: 90, j0: 2, j1: 95, step: 2, upper: true }, // i0 − j0 = 3, not a multiple of the step
      { i0: 50, i1: 97, j0: 0, j1: 30, upper: true }, // wholly below the diagonal: nothing
      { i0: 0, i1: 30, j0: 60, j1: 97, upper: true }, // wholly above: everything
    ];
    for (const req of requests) {
      const { rows, cols } = tileShape(req);
      const D = new Float32Array(rows * cols).fill(NaN);
      const Dstar = new Float32Array(rows * cols).fill(NaN);
      kernel.tile(req, D, Dstar);
      const ref = reference(st, req);
      const step = req.step ?? 1;
      let wanted = 0;
      for (let r = 0; r < rows; r++) {
        for (let c = 0; c < cols; c++) {
          const k = r * cols + c;
          const i = req.i0 + r * step;
          const j = req.j0 + c * step;
          if (j >= i) {
            wanted++;
            expect(Math.abs(D[k]! - ref.D[k]!), `D ${i},${j} of ${JSON.stringify(req)}`).toBeLessThan(TOL);
            expect(Math.abs(Dstar[k]! - ref.Dstar[k]!)).toBeLessThan(TOL);
          } else {
            expect(D[k], `lower cell ${i},${j} of ${JSON.stringify(req)} was written`).toBeNaN();
            expect(Dstar[k]).toBeNaN();
          }
        }
        expect(wantedCells(req, r, cols)).toBe(Array.from({ length: cols }, (_, c) => req.j0 + c * step >= req.i0 + r * step).filter(Boolean).length);
      }
      if (req.i0 === 50) expect(wanted).toBe(0);
      if (req.i0 === 0 && req.j0 === 60) expect(wanted).toBe(rows * cols);
    }
  });

  it('firstUpperColumn is the first column frame at or right of the row frame', () => {
    const t = { i0: 5, i1: 90, j0: 2, j1: 95, step: 2 };
    for (let r = 0; r < 10; r++) {
      const c = firstUpperColumn(t, r);
      expect(t.j0 + c * 2).toBeGreaterThanOrEqual(t.i0 + r * 2);
      expect(t.j0 + (c - 1) * 2).toBeLessThan(t.i0 + r * 2);
    }
  });

  it('splitRows gives contiguous parts of about equal work on a triangle', () => {
    const req = { i0: 0, i1: 1000, j0: 0, j1: 1000, upper: true };
    for (const parts of [1, 2, 3, 8]) {
      const b = splitRows(req, 0, 1000, parts);
      expect(b[0]).toBe(0);
      expect(b[parts]).toBe(1000);
      const work = b.slice(1).map((e, k) => {
        let w = 0;
        for (let r = b[k]!; r < e; r++) w += wantedCells(req, r);
        return w;
      });
      const total = (1000 * 1001) / 2;
      for (const w of work) expect(Math.abs(w - total / parts)).toBeLessThanOrEqual(1000);
    }
    // Whole rows: equal counts.
    expect(splitRows({ i0: 0, i1: 10, j0: 0, j1: 5 }, 0, 10, 2)).toEqual([0, 5, 10]);
  });
});

describe('mirroring the upper triangle into the lower one', () => {
  it('kernel.mirrorRows over any split of rows and the TS fill give the same full matrix', () => {
    for (const n of [1, 2, 5, 33, 70, 131]) {
      const upper = new Float32Array(n * n);
      for (let r = 0; r < n; r++) for (let c = 0; c < n; c++) upper[r * n + c] = c >= r ? r * 1000 + c : -1;
      const expected = Float32Array.from(upper, (_, k) => {
        const r = Math.floor(k / n);
        const c = k % n;
        return c >= r ? r * 1000 + c : c * 1000 + r;
      });
      const js = Float32Array.from(upper);
      fillLowerFromUpper(js, n);
      expect(js).toEqual(expected);
      // In the kernel's memory, in bands of rows as the pool's workers do it.
      kernel.setState({ psi: new Float32Array(4).fill(0.5), twin: Int32Array.of(0), weights: Float64Array.of(1) });
      const p = kernel.prepare({ i0: 0, i1: 1, j0: 0, j1: 1 });
      const ptr = kernel.outputArea(p, n * n * 4);
      kernel.view(ptr, n * n).set(upper);
      const cuts = [0, Math.floor(n / 3), Math.floor((2 * n) / 3) + 1, n].map((x) => Math.min(n, x));
      for (let k = cuts.length - 2; k >= 0; k--) kernel.mirrorRows(ptr, n, cuts[k]!, cuts[k + 1]!);
      expect(kernel.view(ptr, n * n)).toEqual(expected);
    }
  });

  it('the single-thread engines (own memory, or a memory mapped on another thread) give the reference D and D*, exactly symmetric', async () => {
    const N = 150;
    const st = { psi: randomPsi(N, 15, 8), twin: TWIN15, weights: EQUAL15 };
    const mapped = createMappedKernelEngine();
    // Still mapping when the first request comes: it stops the mapping and computes.
    void mapped.reserve(64 << 20);
    for (const engine of [createKernelEngine(), mapped]) {
      engine.setState({ psi: Float32Array.from(st.psi), twin: st.twin, weights: st.weights });
      for (const step of [1, 4]) {
        const r = await engine.square(step);
        const ref = reference(st, { i0: 0, i1: N, j0: 0, j1: N, step });
        expect(maxDiff(r.D, ref.D)).toBeLessThan(TOL);
        expect(maxDiff(r.Dstar, ref.Dstar)).toBeLessThan(TOL);
        for (let a = 0; a < r.rows; a++) for (let b = 0; b < a; b++) {
          expect(r.D[a * r.rows + b]).toBe(r.D[b * r.rows + a]);
          expect(r.Dstar[a * r.rows + b]).toBe(r.Dstar[b * r.rows + a]);
        }
      }
      await engine.dispose();
    }
  });
});

describe('the pool: symmetric and in-place results', () => {
  let pool: SimilarityPool;
  let transfer: SimilarityPool;
  beforeAll(async () => {
    pool = await createSimilarityPoolNode({ workers: 3, shared: true });
    transfer = await createSimilarityPoolNode({ workers: 2, shared: false });
  });
  afterAll(() => { pool?.dispose(); transfer?.dispose(); });

  it('gives the reference for square requests, exactly symmetric, in every mode', async () => {
    const N = 211;
    const st = { psi: randomPsi(N, 15, 21), twin: TWIN15, weights: EQUAL15 };
    pool.setState(st);
    transfer.setState(st);
    for (const step of [1, 2, 5]) {
      const req = { i0: 0, i1: N, j0: 0, j1: N, step };
      const ref = reference(st, req);
      const results = [
        await pool.compute(req, { symmetric: true, inPlace: true }),
        await pool.compute(req, { symmetric: true }),
        await transfer.compute(req, { symmetric: true }),
      ];
      for (const r of results) {
        expect(maxDiff(r.D, ref.D)).toBeLessThan(TOL);
        expect(maxDiff(r.Dstar, ref.Dstar)).toBeLessThan(TOL);
        for (let a = 0; a < r.rows; a++) for (let b = 0; b < a; b++) expect(r.Dstar[a * r.rows + b]).toBe(r.Dstar[b * r.rows + a]);
      }
      // All three agree to the bit: the cells are computed the same way whatever the split.
      expect(results[1]!.D).toEqual(Float32Array.from(results[0]!.D));
      expect(results[2]!.Dstar).toEqual(Float32Array.from(results[0]!.Dstar));
    }
  });

  it('claimed bands cover a pass exactly once, shrink as it runs out, and never go below the minimum', () => {
    for (const [rows, claimers, minRows] of [[1000, 2, 7], [5, 3, 2], [4096, 4, 1], [1, 2, 9]] as const) {
      const bands: number[] = [];
      for (let got = 0; ;) {
        const b = claimSize(rows - got, claimers, minRows);
        if (b === 0) break;
        bands.push(b);
        got += b;
      }
      expect(bands.reduce((a, b) => a + b, 0)).toBe(rows);
      expect(bands.every((b, i) => i === 0 || b <= bands[i - 1]!)).toBe(true);
      expect(bands.slice(0, -1).every((b) => b >= minRows)).toBe(true);
      if (rows >= 1000) expect(bands[0]).toBe(Math.ceil(rows / (2 * claimers)));
    }
  });

  it('workers taking bands of a few rows from one counter give the same cells as one thread', async () => {
    // 600 cells a band: 2–3 rows of these tiles, so each request is a hundred claims or so.
    const small = await createSimilarityPoolNode({ workers: 2, shared: true, bandCells: 600 });
    try {
      const N = 233;
      const st = { psi: randomPsi(N, 15, 23), twin: TWIN15, weights: EQUAL15 };
      small.setState(st);
      const one = createKernelEngine();
      one.setState({ psi: Float32Array.from(st.psi), twin: st.twin, weights: st.weights });
      const square = await small.compute({ i0: 0, i1: N, j0: 0, j1: N }, { symmetric: true, inPlace: true });
      const alone = await one.square(1);
      expect(Float32Array.from(square.D)).toEqual(Float32Array.from(alone.D));
      expect(Float32Array.from(square.Dstar)).toEqual(Float32Array.from(alone.Dstar));
      const req = { i0: 17, i1: 230, j0: 3, j1: 201 };
      const rect = await small.compute(req);
      const ref = reference(st, req);
      expect(maxDiff(rect.D, ref.D)).toBeLessThan(TOL);
      expect(maxDiff(rect.Dstar, ref.Dstar)).toBeLessThan(TOL);
      const fractions: number[] = [];
      await small.compute({ i0: 0, i1: N, j0: 0, j1: N }, { onProgress: (f) => fractions.push(f) });
      expect(fractions.at(-1)).toBe(1);
      expect(fractions.every((f, i) => i === 0 || f >= fractions[i - 1]!)).toBe(true);
    } finally {
      small.dispose();
    }
  });

  it('in-place results are views of the shared memory that the next request reuses', async () => {
    const N = 64;
    const st = { psi: randomPsi(N, 15, 4), twin: TWIN15, weights: EQUAL15 };
    pool.setState(st);
    const a = await pool.compute({ i0: 0, i1: N, j0: 0, j1: N }, { inPlace: true });
    expect(a.D.buffer).toBeInstanceOf(SharedArrayBuffer);
    const copy = Float32Array.from(a.D);
    const b = await pool.compute({ i0: 0, i1: N, j0: 0, j1: N, step: 2 }, { inPlace: true });
    expect(b.D.byteOffset).toBe(a.D.byteOffset);
    const ref = reference(st, { i0: 0, i1: N, j0: 0, j1: N });
    expect(maxDiff(copy, ref.D)).toBeLessThan(TOL);
    await expect(transfer.compute({ i0: 0, i1: 4, j0: 0, j1: 4 }, { inPlace: true })).rejects.toThrow(/inPlace needs a shared memory/);
    await expect(pool.compute({ i0: 0, i1: 4, j0: 1, j1: 5 }, { symmetric: true })).rejects.toThrow(/square request/);
  });

  it('a memory mapped ahead of time (prefaultMemory) keeps what it holds and serves a pool', async () => {
    const memory = sharedSimilarityMemory();
    const before = new Int32Array(memory.buffer).slice(0, 1000);
    new Int32Array(memory.buffer).set([7, 8, 9], 100);
    await prefaultMemory(memory, 24 << 20);
    expect(memory.buffer.byteLength).toBeGreaterThanOrEqual(24 << 20);
    expect(Array.from(new Int32Array(memory.buffer, 400, 3))).toEqual([7, 8, 9]);
    expect(new Int32Array(memory.buffer).slice(0, 100)).toEqual(before.slice(0, 100));
    await prefaultMemory(memory, 1 << 20); // already there: nothing to do
    // Stopped on the way: it resolves, the memory has its size and still holds what it held.
    const stop = new AbortController();
    const stopping = prefaultMemory(memory, 200 << 20, stop.signal);
    stop.abort();
    await stopping;
    expect(memory.buffer.byteLength).toBeGreaterThanOrEqual(200 << 20);
    expect(Array.from(new Int32Array(memory.buffer, 400, 3))).toEqual([7, 8, 9]);
    const own = await createSimilarityPoolNode({ workers: 2, shared: true, memory });
    try {
      const N = 120;
      const st = { psi: randomPsi(N, 15, 6), twin: TWIN15, weights: EQUAL15 };
      own.setState(st);
      const r = await own.compute({ i0: 0, i1: N, j0: 0, j1: N }, { symmetric: true, inPlace: true });
      expect(r.D.buffer).toBe(memory.buffer);
      const ref = reference(st, { i0: 0, i1: N, j0: 0, j1: N });
      expect(maxDiff(r.D, ref.D)).toBeLessThan(TOL);
    } finally {
      own.dispose();
    }
  });
});

describe('NPY files streamed in bands', () => {
  it('the symmetric writer computes upper bands only and still writes every cell of the full matrices', async () => {
    const N = 157;
    const st = { psi: randomPsi(N, 15, 12), twin: TWIN15, weights: EQUAL15 };
    const ref = reference(st, { i0: 0, i1: N, j0: 0, j1: N });
    const dir = mkdtempSync(join(tmpdir(), 'pp-npy-'));
    for (const engine of [createKernelEngine(), await createPoolEngine(2)]) {
      engine.setState({ psi: Float32Array.from(st.psi), twin: st.twin, weights: st.weights });
      const asked: TileRequest[] = [];
      const spy = { ...engine, rect: (req: TileRequest) => { asked.push(req); return engine.rect(req); } };
      // 10 rows per band: 16 bands, the last one short.
      await writeSymmetricNpy(join(dir, 'D.npy'), join(dir, 'S.npy'), N, spy, 10 * 8 * N);
      engine.dispose();
      expect(asked).toHaveLength(16);
      for (const r of asked) expect(r).toMatchObject({ j0: r.i0, j1: N, upper: true });
      const D = decodeNpy(readFileSync(join(dir, 'D.npy')));
      const S = decodeNpy(readFileSync(join(dir, 'S.npy')));
      expect(D.shape).toEqual([N, N]);
      expect(maxDiff(D.data, ref.D)).toBeLessThan(TOL);
      expect(maxDiff(S.data, ref.Dstar)).toBeLessThan(TOL);
    }
  });

  it('the rectangle writer writes rows in order, band after band', async () => {
    const N = 90;
    const st = { psi: randomPsi(N, 15, 13), twin: TWIN15, weights: EQUAL15 };
    const req = { i0: 60, i1: 90, j0: 0, j1: 50 };
    const ref = reference(st, req);
    const dir = mkdtempSync(join(tmpdir(), 'pp-npy-'));
    const engine = createKernelEngine();
    engine.setState({ psi: Float32Array.from(st.psi), twin: st.twin, weights: st.weights });
    await writeRectNpy(join(dir, 'D.npy'), join(dir, 'S.npy'), req, engine, 7 * 8 * 50);
    const D = decodeNpy(readFileSync(join(dir, 'D.npy')));
    expect(D.shape).toEqual([30, 50]);
    expect(maxDiff(D.data, ref.D)).toBeLessThan(TOL);
    expect(maxDiff(decodeNpy(readFileSync(join(dir, 'S.npy'))).data, ref.Dstar)).toBeLessThan(TOL);
  });
});

describeData('the symmetric overview against the reference vectors', () => {
  interface Vectors { source: string; selection: string; N: number; pairs: Array<{ i: number; j: number; D: number; Dstar: number }> }
  const files = listData('.json', 'vectors').filter((f) => f.endsWith('.amc.json') || f.includes('.amc.step'));
  it.each(files)('%s: the engine\'s mirrored matrices hold the vectors\' D and D* at (i, j) and (j, i)', async (f) => {
    const v = JSON.parse(readData('vectors', f)) as Vectors;
    const m = /^cmu\/asf\/(\S+) \+ cmu\/amc\/(\S+)$/.exec(v.source)!;
    const sk = parseAsf(readData('cmu', 'asf', m[1]!), m[1]!);
    let s = bodyState(clipFromAmc(sk, parseAmc(readData('cmu', 'amc', m[2]!), sk, m[2]!)));
    const every = /every (\d+)(?:st|nd|rd|th) frame/.exec(v.selection);
    if (every) s = selectFrames(s, 0, s.nFrames, Number(every[1]));
    expect(s.nFrames).toBe(v.N);
    const engine = createKernelEngine();
    engine.setState({ psi: Float32Array.from(s.psi), twin: s.twin, weights: s.weights });
    const r = await engine.square(1);
    for (const p of v.pairs) {
      for (const [i, j] of [[p.i, p.j], [p.j, p.i]] as const) {
        expect(Math.abs(r.D[i * v.N + j]! - p.D)).toBeLessThan(TOL);
        expect(Math.abs(r.Dstar[i * v.N + j]! - p.Dstar)).toBeLessThan(TOL);
      }
    }
  });
});
