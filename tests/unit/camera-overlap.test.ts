import { describe, expect, it } from 'vitest';
import { figureMask, type FigurePose } from '../../src/camera/figure';
import { bodyThumbnail, centredGrid, gridSpecFor, maskMoments, mirrorGrid } from '../../src/camera/grid';
import { maskOverlap, maskOverlapTileReference, packGrid, unpackGrid, wordsPerMask } from '../../src/camera/overlap';
import { loadMasksKernelNode } from '../../src/node/masksKernelNode';

const W = 320;
const H = 240;
const spec = gridSpecFor(W, H, 96);

function pose(over: Partial<FigurePose> = {}): FigurePose {
  return { x: 160, top: 30, height: 160, armLeft: -60, armRight: -60, ...over };
}

function gridOf(p: FigurePose) {
  return centredGrid(figureMask(p, W, H), W, H, spec);
}

/** A small seeded generator for random masks. */
function rng(seed: number) {
  let s = seed >>> 0 || 1;
  return () => {
    s ^= s << 13; s >>>= 0; s ^= s >>> 17; s ^= s << 5; s >>>= 0;
    return s / 4294967296;
  };
}

/** Random blobby masks: a few discs and boxes of random size and place. */
function randomMask(seed: number, w = W, h = H): Uint8Array {
  const r = rng(seed);
  const m = new Uint8Array(w * h);
  const n = 1 + Math.floor(r() * 5);
  for (let k = 0; k < n; k++) {
    const cx = r() * w, cy = r() * h, rad = 5 + r() * 40;
    const box = r() < 0.5;
    for (let y = Math.max(0, Math.floor(cy - rad)); y < Math.min(h, cy + rad); y++) {
      for (let x = Math.max(0, Math.floor(cx - rad)); x < Math.min(w, cx + rad); x++) {
        if (box || (x - cx) ** 2 + (y - cy) ** 2 <= rad * rad) m[y * w + x] = 1;
      }
    }
  }
  return m;
}

describe('centred grid (docs/camera.md §2)', () => {
  it('uses a cell size fixed by the source, not by the mask', () => {
    expect(gridSpecFor(640, 480, 96)).toEqual({ size: 96, cell: 7 });
    expect(gridSpecFor(320, 240, 96)).toEqual({ size: 96, cell: 4 });
    const small = gridOf(pose({ height: 100 }));
    const big = gridOf(pose({ height: 200 }));
    // Twice the height, about four times the cells.
    expect(big.count / small.count).toBeGreaterThan(3.3);
    expect(big.count / small.count).toBeLessThan(4.7);
  });

  it('puts the centroid at the centre of the grid', () => {
    for (const x of [60, 160, 250]) {
      const g = gridOf(pose({ x, armRight: 30 }));
      let sx = 0, sy = 0;
      for (let y = 0; y < 96; y++) for (let xx = 0; xx < 96; xx++) if (g.grid[y * 96 + xx]) { sx += xx + 0.5; sy += y + 0.5; }
      expect(Math.abs(sx / g.count - 48)).toBeLessThan(0.5);
      expect(Math.abs(sy / g.count - 48)).toBeLessThan(0.5);
    }
  });

  it('gives the identical grid for a mask moved by whole pixels', () => {
    for (let seed = 1; seed <= 20; seed++) {
      const base = randomMask(seed, 200, 160);
      const g0 = centredGrid(base, 200, 160, gridSpecFor(W, H));
      const dx = (seed * 7) % 100, dy = (seed * 3) % 70;
      const moved = new Uint8Array(W * H);
      for (let y = 0; y < 160; y++) for (let x = 0; x < 200; x++) moved[(y + dy) * W + x + dx] = base[y * 200 + x]!;
      const g1 = centredGrid(moved, W, H, spec);
      expect(g1.count).toBe(g0.count);
      expect(Buffer.from(g1.grid).equals(Buffer.from(g0.grid))).toBe(true);
    }
  });

  it('the body-image thumbnail shows the frame\'s colours where the body is, centred', () => {
    const mask = figureMask(pose(), W, H);
    const frame = new Uint8ClampedArray(W * H * 4);
    for (let p = 0; p < W * H; p++) frame.set(mask[p] ? [200, 40, 10, 255] : [0, 255, 0, 255], p * 4);
    const g = centredGrid(mask, W, H, spec);
    const t = bodyThumbnail(frame, mask, W, g, 48);
    // The centre is body (the trunk): its colour, opaque; a corner is empty.
    const c = (24 * 48 + 24) * 4;
    expect(Array.from(t.subarray(c, c + 4))).toEqual([200, 40, 10, 255]);
    expect(t[3]).toBe(0);
    // No background colour leaks in.
    for (let q = 0; q < t.length; q += 4) if (t[q + 3]) expect(t[q + 1]).toBe(40);
  });

  it('an empty mask has an empty grid', () => {
    const g = centredGrid(new Uint8Array(W * H), W, H, spec);
    expect(g.count).toBe(0);
    expect(g.moments.area).toBe(0);
  });

  it('a mirror-symmetric mask gives a grid equal to its own mirror', () => {
    // Whole- and half-pixel axes both work.
    for (const x of [100, 100.5, 161, 200.5]) {
      const g = gridOf(pose({ x, armLeft: 35, armRight: 35 }));
      expect(Buffer.from(mirrorGrid(g.grid, 96)).equals(Buffer.from(g.grid))).toBe(true);
    }
  });

  it('mirroring the source mirrors the grid', () => {
    for (let seed = 1; seed <= 10; seed++) {
      const m = randomMask(seed);
      const flipped = new Uint8Array(W * H);
      for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) flipped[y * W + (W - 1 - x)] = m[y * W + x]!;
      const a = centredGrid(m, W, H, spec);
      const b = centredGrid(flipped, W, H, spec);
      expect(Buffer.from(mirrorGrid(a.grid, 96)).equals(Buffer.from(b.grid))).toBe(true);
    }
  });
});

describe('Z and Z* of body masks', () => {
  it('Z_ii = 1 for every non-empty mask, and Z is symmetric', () => {
    for (let seed = 1; seed <= 10; seed++) {
      const g = centredGrid(randomMask(seed), W, H, spec).grid;
      expect(maskOverlap(g, g, 96).z).toBe(1);
      const h = centredGrid(randomMask(seed + 100), W, H, spec).grid;
      const ab = maskOverlap(g, h, 96);
      const ba = maskOverlap(h, g, 96);
      expect(ab.z).toBe(ba.z);
      expect(ab.zStar).toBe(ba.zStar);
      expect(ab.z).toBeLessThanOrEqual(1);
    }
  });

  it('a mirror-symmetric pose has Z*_ii = 1; raising one arm lowers it', () => {
    const sym = gridOf(pose({ armLeft: 40, armRight: 40 })).grid;
    expect(maskOverlap(sym, sym, 96).zStar).toBe(1);
    const one = gridOf(pose({ armLeft: -70, armRight: 50 })).grid;
    const r = maskOverlap(one, one, 96);
    expect(r.z).toBe(1);
    expect(r.zStar).toBeLessThan(0.9);
    expect(r.zStar).toBeGreaterThan(0.6);
  });

  it('Z is unchanged by moving the figure; Z* finds the mirrored pose', () => {
    const a = gridOf(pose({ x: 90, armLeft: -70, armRight: 50 })).grid;
    const b = gridOf(pose({ x: 230, top: 50, armLeft: -70, armRight: 50 })).grid;
    expect(maskOverlap(a, b, 96).z).toBe(1);
    // The mirrored pose (arms swapped) is Z* = 1 against the original.
    const m = gridOf(pose({ x: 170, armLeft: 50, armRight: -70 })).grid;
    const r = maskOverlap(a, m, 96);
    expect(r.zStar).toBe(1);
    expect(r.z).toBeLessThan(0.9);
  });

  it('empty masks have Z = Z* = 0', () => {
    const e = new Uint8Array(96 * 96);
    const g = gridOf(pose()).grid;
    expect(maskOverlap(e, e, 96)).toEqual({ z: 0, zStar: 0 });
    expect(maskOverlap(e, g, 96)).toEqual({ z: 0, zStar: 0 });
  });

  it('packs and unpacks grids losslessly', () => {
    for (const G of [96, 40, 33]) {
      const grid = new Uint8Array(G * G);
      const r = rng(G);
      for (let k = 0; k < grid.length; k++) grid[k] = r() < 0.4 ? 1 : 0;
      const words = new Uint32Array(wordsPerMask(G));
      const n = packGrid(grid, G, words);
      expect(n).toBe(grid.reduce((a, b) => a + b, 0));
      expect(Array.from(unpackGrid(words, G))).toEqual(Array.from(grid));
      packGrid(grid, G, words, true);
      expect(Array.from(unpackGrid(words, G))).toEqual(Array.from(mirrorGrid(grid, G)));
      expect(wordsPerMask(G) % 4).toBe(0);
    }
  });
});

describe('WebAssembly mask kernel', () => {
  function frames(n: number, G: number) {
    const grids = new Uint8Array(n * G * G);
    const specG = gridSpecFor(W, H, G);
    for (let f = 0; f < n; f++) {
      // Mostly figures (realistic overlaps), a few random blobs, one empty frame.
      const m = f === 3 ? new Uint8Array(W * H)
        : f % 4 === 1 ? randomMask(f + 7)
          : figureMask(pose({ x: 100 + f * 3, armLeft: -60 + f * 5, armRight: 60 - f * 4 }), W, H);
      grids.set(centredGrid(m, W, H, specG).grid, f * G * G);
    }
    return grids;
  }

  it('equals the TypeScript reference exactly (Z and Z*, tiles, strides, odd sizes)', () => {
    const k = loadMasksKernelNode();
    for (const G of [96, 64, 37, 200]) {
      const n = 23;
      const grids = frames(n, G);
      k.configure(G);
      for (let f = 0; f < n; f++) k.setFrameGrid(f, grids.subarray(f * G * G, (f + 1) * G * G));
      expect(k.nFrames).toBe(n);
      for (const t of [
        { i0: 0, i1: n, j0: 0, j1: n },
        { i0: 2, i1: 19, j0: 5, j1: 22, step: 3 },
        { i0: 7, i1: 8, j0: 0, j1: 8 },
        { i0: 4, i1: 9, j0: 10, j1: 11 },
      ]) {
        const rows = Math.ceil((t.i1 - t.i0) / (t.step ?? 1));
        const cols = Math.ceil((t.j1 - t.j0) / (t.step ?? 1));
        const rz = new Float32Array(rows * cols), rs = new Float32Array(rows * cols);
        const wz = new Float32Array(rows * cols), ws = new Float32Array(rows * cols);
        maskOverlapTileReference(grids, G, t, rz, rs);
        k.tile(t, wz, ws);
        expect(Array.from(wz)).toEqual(Array.from(rz));
        expect(Array.from(ws)).toEqual(Array.from(rs));
        k.scalar = true;
        k.tile(t, wz, ws);
        k.scalar = false;
        expect(Array.from(wz)).toEqual(Array.from(rz));
        expect(Array.from(ws)).toEqual(Array.from(rs));
      }
      // The diagonal is 1 except for the empty frame, and Z* is symmetric.
      const z = new Float32Array(n * n), zs = new Float32Array(n * n);
      k.tile({ i0: 0, i1: n, j0: 0, j1: n }, z, zs);
      for (let i = 0; i < n; i++) {
        expect(z[i * n + i]).toBe(i === 3 ? 0 : 1);
        for (let j = 0; j < n; j++) expect(zs[i * n + j]).toBe(zs[j * n + i]);
      }
    }
  });

  it('grows its store as frames are appended and rejects bad requests', () => {
    const k = loadMasksKernelNode();
    k.configure(96);
    const g = gridOf(pose()).grid;
    for (let f = 0; f < 600; f++) k.setFrameGrid(f, g);
    expect(k.nFrames).toBe(600);
    const z = new Float32Array(600), zs = new Float32Array(600);
    k.row(599, 0, 600, z, zs);
    expect(z.every((v) => v === 1)).toBe(true);
    expect(() => k.setFrameGrid(700, g)).toThrow(/frame 700/);
    expect(() => k.tile({ i0: 0, i1: 601, j0: 0, j1: 1 }, z, zs)).toThrow(/outside/);
    expect(() => k.configure(1)).toThrow(/grid size/);
  });

  it('moments count every pixel once', () => {
    const m = figureMask(pose(), W, H);
    const mm = maskMoments(m, W, H);
    expect(mm.area).toBe(m.reduce((a, b) => a + b, 0));
    expect(mm.x1 - mm.x0).toBeGreaterThan(40);
  });
});
