/**
 * Loader and driver of the WebAssembly mask-similarity kernel (workers/wasm/masks.ts), for
 * Node and the browser (no DOM, no fs: src/node/masksKernelNode.ts reads the file in Node).
 *
 * The kernel's memory is also the session's store of body masks: frame f's packed mask ρ_f,
 * its mirror ρ*_f and its count live in one record, appended as frames arrive, so one new row
 * of Z/Z* against the rolling window costs one kernel call and no copying.
 */
import { tileShape, type TileRequest } from '../similarity/tile';
import { packGrid, wordsPerMask } from './overlap';

interface MasksExports {
  memory: WebAssembly.Memory;
  heapBase(): number;
  zTile(base: number, wpm: number, i0: number, i1: number, j0: number, j1: number, step: number, outZ: number, outZs: number): void;
  zTileScalar(base: number, wpm: number, i0: number, i1: number, j0: number, j1: number, step: number, outZ: number, outZs: number): void;
}

const PAGE = 65536;
/** Cells of the reused output buffers (per channel): chunks of a tile are computed into them. */
const OUT_CELLS = 1 << 16;

export class MasksKernel {
  readonly memory: WebAssembly.Memory;
  private readonly x: MasksExports;
  private readonly outZ: number;
  private readonly outZs: number;
  private readonly base: number;
  private g = 0;
  private wpm = 0;
  private stride = 0;
  private frames = 0;
  /** Use the scalar (i64 popcount) variant instead of the vector one (bench only). */
  scalar = false;
  private packBuf = new Uint32Array(0);

  constructor(instance: WebAssembly.Instance) {
    this.x = instance.exports as unknown as MasksExports;
    this.memory = this.x.memory;
    this.outZ = Math.ceil(this.x.heapBase() / 64) * 64;
    this.outZs = this.outZ + OUT_CELLS * 4;
    this.base = this.outZs + OUT_CELLS * 4;
  }

  /** Grid side G; 0 before `configure`. */
  get gridSize(): number { return this.g; }
  get wordsPerMask(): number { return this.wpm; }
  get nFrames(): number { return this.frames; }

  /** Sets the grid size and forgets all frames. */
  configure(G: number): void {
    if (!Number.isInteger(G) || G < 2 || G > 360) throw new RangeError(`mask kernel: grid size must be an integer in 2..360, not ${G}`);
    this.g = G;
    this.wpm = wordsPerMask(G);
    this.stride = 16 + this.wpm * 8;
    this.frames = 0;
    this.packBuf = new Uint32Array(this.wpm);
  }

  private ensureFrames(n: number): void {
    const need = this.base + n * this.stride;
    const have = this.memory.buffer.byteLength;
    // Grow by at least half again, so appending frame by frame stays amortised O(1).
    if (need > have) this.memory.grow(Math.ceil(Math.max(need - have, have / 2) / PAGE));
  }

  /** Drops frames from n on (for a new session or re-analysis). */
  truncate(n: number): void {
    this.frames = Math.max(0, Math.min(this.frames, n));
  }

  private record(f: number): number {
    return this.base + f * this.stride;
  }

  /**
   * Stores frame f's grid (G × G, 0/1). f may be an existing frame or nFrames (append).
   * Returns Σρ.
   */
  setFrameGrid(f: number, grid: Uint8Array): number {
    if (!this.g) throw new Error('mask kernel: call configure(G) first');
    if (!Number.isInteger(f) || f < 0 || f > this.frames) throw new RangeError(`mask kernel: frame ${f} is not in 0..${this.frames}`);
    if (grid.length < this.g * this.g) throw new RangeError(`mask kernel: grid has ${grid.length} cells, needs ${this.g * this.g}`);
    this.ensureFrames(f + 1);
    const rec = this.record(f);
    const buf = this.memory.buffer;
    const count = packGrid(grid, this.g, this.packBuf, false);
    new Uint32Array(buf, rec + 16, this.wpm).set(this.packBuf);
    packGrid(grid, this.g, this.packBuf, true);
    new Uint32Array(buf, rec + 16 + this.wpm * 4, this.wpm).set(this.packBuf);
    new Int32Array(buf, rec, 4).set([count, 0, 0, 0]);
    if (f === this.frames) this.frames++;
    return count;
  }

  /** Σρ of frame f. */
  count(f: number): number {
    return new Int32Array(this.memory.buffer, this.record(f), 1)[0]!;
  }

  /** The packed words of frame f (a copy); `mirror` for ρ*. */
  packed(f: number, mirror = false): Uint32Array {
    if (f < 0 || f >= this.frames) throw new RangeError(`mask kernel: frame ${f} is not in 0..${this.frames - 1}`);
    return new Uint32Array(this.memory.buffer, this.record(f) + 16 + (mirror ? this.wpm * 4 : 0), this.wpm).slice();
  }

  /**
   * Z and Z* of a tile into outZ/outZs (row-major, tileShape(req)). Computed in chunks in the
   * kernel's reused output buffers, so memory stays bounded whatever the tile.
   */
  tile(req: TileRequest, outZ: Float32Array, outZs: Float32Array): void {
    const step = req.step ?? 1;
    for (const k of ['i0', 'i1', 'j0', 'j1'] as const) {
      if (!Number.isInteger(req[k])) throw new RangeError(`mask kernel: tile ${k} must be an integer, not ${req[k]}`);
    }
    if (!Number.isInteger(step) || step < 1) throw new RangeError(`mask kernel: step must be a positive integer, not ${step}`);
    if (req.i0 < 0 || req.j0 < 0 || req.i1 > this.frames || req.j1 > this.frames || req.i1 < req.i0 || req.j1 < req.j0) {
      throw new RangeError(`mask kernel: tile [${req.i0}, ${req.i1}) × [${req.j0}, ${req.j1}) is outside the ${this.frames} frames`);
    }
    const { rows, cols } = tileShape(req);
    if (outZ.length < rows * cols || outZs.length < rows * cols) throw new RangeError(`mask kernel: output holds ${Math.min(outZ.length, outZs.length)}, tile is ${rows} × ${cols}`);
    if (!rows || !cols) return;
    const fn = this.scalar ? this.x.zTileScalar : this.x.zTile;
    const colChunk = Math.min(cols, OUT_CELLS);
    const rowChunk = Math.max(1, Math.floor(OUT_CELLS / colChunk));
    for (let r0 = 0; r0 < rows; r0 += rowChunk) {
      const nr = Math.min(rowChunk, rows - r0);
      for (let c0 = 0; c0 < cols; c0 += colChunk) {
        const nc = Math.min(colChunk, cols - c0);
        const i0 = req.i0 + r0 * step;
        const j0 = req.j0 + c0 * step;
        fn(this.base, this.wpm, i0, i0 + (nr - 1) * step + 1, j0, j0 + (nc - 1) * step + 1, step, this.outZ, this.outZs);
        const buf = this.memory.buffer;
        const z = new Float32Array(buf, this.outZ, nr * nc);
        const zs = new Float32Array(buf, this.outZs, nr * nc);
        if (nc === cols) {
          outZ.set(z, r0 * cols);
          outZs.set(zs, r0 * cols);
        } else {
          for (let r = 0; r < nr; r++) {
            outZ.set(z.subarray(r * nc, (r + 1) * nc), (r0 + r) * cols + c0);
            outZs.set(zs.subarray(r * nc, (r + 1) * nc), (r0 + r) * cols + c0);
          }
        }
      }
    }
  }

  /** One row: Z_ij and Z*_ij for j in [j0, j1). */
  row(i: number, j0: number, j1: number, outZ: Float32Array, outZs: Float32Array): void {
    this.tile({ i0: i, i1: i + 1, j0, j1 }, outZ, outZs);
  }

  /** Runs the kernel until V8 has optimised it: no tier-up inside a long call (docs/camera.md §3). */
  warmUp(rounds = 40): void {
    if (!this.g) this.configure(96);
    const saved = this.frames;
    const n = 8;
    this.ensureFrames(saved + n);
    // Scratch frames past the end: they are never counted as frames.
    const z = new Float32Array(n * n);
    const zs = new Float32Array(n * n);
    const keep = this.frames;
    this.frames = saved + n;
    for (let k = 0; k < rounds; k++) this.tile({ i0: saved, i1: saved + n, j0: saved, j1: saved + n }, z, zs);
    this.frames = keep;
  }
}

export function masksKernelFromModule(module: WebAssembly.Module): MasksKernel {
  return new MasksKernel(new WebAssembly.Instance(module, {}));
}

/** Browser: fetches and compiles masks.wasm from a URL (e.g. a vite `?url` import). */
export async function loadMasksKernel(url: string | URL): Promise<MasksKernel> {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`mask kernel: ${String(url)}: HTTP ${res.status}`);
  const module = typeof WebAssembly.compileStreaming === 'function' && res.headers.get('content-type')?.includes('application/wasm')
    ? await WebAssembly.compileStreaming(res)
    : await WebAssembly.compile(await res.arrayBuffer());
  return masksKernelFromModule(module);
}
