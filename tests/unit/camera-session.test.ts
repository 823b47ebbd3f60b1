import { describe, expect, it } from 'vitest';
import { backgroundImage, figureFrame, figureMask, performancePose, type Performance } from '../../src/camera/figure';
import { centredGrid, gridSpecFor } from '../../src/camera/grid';
import { loadMasksKernelNode } from '../../src/node/masksKernelNode';
import { maskOverlapTileReference } from '../../src/camera/overlap';
import { AUTO_Z_HALF_MAX, AUTO_Z_HALF_MIN, autoContrastZHalf, rasterWindow, windowCellAt } from '../../src/camera/raster';
import { contrastLut } from '../../src/similarity/colour';
import { MaskSession } from '../../src/camera/session';
import { decodeY4m, encodeY4m, y4mFrameBytes, y4mHeader } from '../../src/camera/y4m';

const W = 320;
const H = 240;
const PERF: Performance = { width: W, height: H, fps: 30, emptyFrames: 6, symmetricFrames: 40, oneArmFrames: 40 };
const N = PERF.emptyFrames + PERF.symmetricFrames + PERF.oneArmFrames;
const spec = gridSpecFor(W, H, 96);

/** The performance's centred grids, frame by frame. */
function grids(): Uint8Array[] {
  const out: Uint8Array[] = [];
  for (let k = 0; k < N; k++) {
    const p = performancePose(PERF, k);
    out.push(centredGrid(p ? figureMask(p, W, H) : new Uint8Array(W * H), W, H, spec).grid);
  }
  return out;
}

function sessionOf(g: Uint8Array[], window: number): MaskSession {
  const s = new MaskSession(loadMasksKernelNode(), { grid: 96, window });
  g.forEach((grid, k) => s.append(grid, { time: k / 30, area: grid.reduce((a, b) => a + b, 0), cx: 0, cy: 0, threshold: 16 }));
  return s;
}

describe('recording session', () => {
  const g = grids();
  const all = new Uint8Array(N * 96 * 96);
  g.forEach((grid, k) => all.set(grid, k * 96 * 96));
  const refZ = new Float32Array(N * N), refZs = new Float32Array(N * N);
  maskOverlapTileReference(all, 96, { i0: 0, i1: N, j0: 0, j1: N }, refZ, refZs);

  it('one row per frame builds the same window as computing it whole', () => {
    const s = sessionOf(g, 30);
    expect(s.length).toBe(N);
    expect(s.end).toBe(N - 1);
    for (let j = N - 30; j < N; j++) {
      for (let i = j - 29; i <= j; i++) {
        const p = s.windowPair(i, j)!;
        expect(p.z).toBe(refZ[i * N + j]);
        expect(p.zStar).toBe(refZs[i * N + j]);
      }
    }
    // Outside the window: not known.
    expect(s.windowPair(N - 31, N - 1)).toBeNull();
  });

  it('scrubbing back and changing the window length recompute the same values', () => {
    const s = sessionOf(g, 30);
    s.showUpTo(40);
    expect(s.end).toBe(40);
    expect(s.windowPair(20, 40)!.z).toBe(refZ[20 * N + 40]);
    s.setWindow(60);
    expect(s.window).toBe(60);
    expect(s.windowPair(0, 40)!.zStar).toBe(refZs[0 * N + 40]);
    // Frames appended while scrubbed are recorded; going live again shows them.
    s.append(g[10]!, { time: 9, area: 1, cx: 0, cy: 0, threshold: 16 });
    expect(s.length).toBe(N + 1);
    s.showUpTo(s.length - 1);
    // The new frame N is frame 10's mask again.
    expect(s.windowPair(N - 1, N)!.z).toBe(refZ[(N - 1) * N + 10]);
    expect(s.windowPair(N, N)!.z).toBe(1);
    const n = s.length;
    const z = new Float32Array(n * n), zs = new Float32Array(n * n);
    s.tile({ i0: 0, i1: n, j0: 0, j1: n }, z, zs);
    expect(n).toBe(N + 1);
    expect(z[5 * n + 7]).toBe(refZ[5 * N + 7]);
  });

  it('keeps the masks: a recorded grid reads back as recorded', () => {
    const s = sessionOf(g, 30);
    expect(Array.from(s.grid(20))).toEqual(Array.from(g[20]!));
    expect(() => s.frame(N)).toThrow(/no frame/);
  });
});

describe('live triangle raster', () => {
  const s = sessionOf(grids(), 60);
  const view = s.windowView();

  it('maps pixels to frame pairs with the identity axis at the bottom and time to the right', () => {
    const Wn = view.window;
    // Bottom row, even columns: the diagonal cells of consecutive frames.
    expect(windowCellAt(view, 0, Wn - 1)).toEqual({ i: view.end - Wn + 1, j: view.end - Wn + 1 });
    expect(windowCellAt(view, 2 * Wn - 2, Wn - 1)).toEqual({ i: view.end, j: view.end });
    // The apex: the oldest against the newest frame.
    const apex = windowCellAt(view, Wn - 1, 0)!;
    expect(apex.j - apex.i).toBe(Wn - 1);
    // Outside the triangle.
    expect(windowCellAt(view, 0, 0)).toBeNull();
  });

  it('draws the identity axis white for the symmetric part and red for the one-arm part', () => {
    const out = new Uint32Array(2 * view.window * view.window);
    const lut = contrastLut(null);
    // Scrub to the end of the symmetric part, then to the end of the one-arm part.
    const colourAt = (end: number) => {
      s.showUpTo(end);
      rasterWindow(s.windowView(), lut, out);
      const px = out[(view.window - 1) * 2 * view.window + 2 * view.window - 2]!;
      return { r: px & 255, g: (px >>> 8) & 255, b: (px >>> 16) & 255, a: px >>> 24 };
    };
    const sym = colourAt(PERF.emptyFrames + PERF.symmetricFrames - 1);
    expect(sym).toEqual({ r: 255, g: 255, b: 255, a: 255 });
    const one = colourAt(N - 1);
    expect(one.r).toBe(255);
    expect(one.g).toBe(one.b);
    expect(one.g).toBeLessThan(230);
    // The empty frames at the start: Z = 0, black.
    const empty = colourAt(2);
    expect(empty).toEqual({ r: 0, g: 0, b: 0, a: 255 });
  });
});

describe('the live plot\'s automatic contrast', () => {
  const g = grids();
  const all = new Uint8Array(N * 96 * 96);
  g.forEach((grid, k) => all.set(grid, k * 96 * 96));
  const refZ = new Float32Array(N * N), refZs = new Float32Array(N * N);
  maskOverlapTileReference(all, 96, { i0: 0, i1: N, j0: 0, j1: N }, refZ, refZs);
  const W = 60;

  /** Red bytes of the window's cells i < j under a display table (the Z channel as drawn). */
  function redBytes(view: ReturnType<MaskSession['windowView']>, zHalf: number | null): number[] {
    const lut = contrastLut(zHalf);
    const out: number[] = [];
    for (let j = view.end - W + 2; j <= view.end; j++) for (let i = view.end - W + 1; i < j; i++) out.push(lut.byte(refZ[i * N + j]!));
    return out;
  }
  const spread = (v: number[]) => {
    const m = v.reduce((a, b) => a + b, 0) / v.length;
    return Math.sqrt(v.reduce((a, b) => a + (b - m) ** 2, 0) / v.length);
  };

  it('puts Z½ at the median Z of the window\'s pairs, read from the plain definition', () => {
    const s = sessionOf(g, W);
    const z: number[] = [];
    for (let j = N - W + 1; j < N; j++) for (let i = N - W; i < j; i++) z.push(refZ[i * N + j]!);
    z.sort((a, b) => a - b);
    const median = z[Math.floor((z.length - 1) / 2)]!;
    expect(median).toBeGreaterThan(AUTO_Z_HALF_MIN); // body masks of one figure overlap: Z is high
    expect(autoContrastZHalf(s.windowView())).toBeCloseTo(median, 2);
  });

  it('shows more of the plot\'s structure than Z as it is', () => {
    const view = sessionOf(g, W).windowView();
    const off = spread(redBytes(view, null));
    const auto = spread(redBytes(view, autoContrastZHalf(view)));
    // Z as it is spans a narrow band of bright reds (washed out); the median at half brightness
    // spreads the same cells over at least twice the range.
    expect(auto).toBeGreaterThan(2 * off);
  });

  it('keeps a still figure\'s sensor noise faint: Z½ at most its cap', () => {
    // One pose held, each frame's mask with a few pixels flipped at its edge, as sensor noise does.
    const pose = g[PERF.emptyFrames + 5]!;
    let seed = 7;
    const rand = () => ((seed = (seed * 1103515245 + 12345) >>> 0) / 2 ** 32);
    const still: Uint8Array[] = [];
    for (let k = 0; k < 40; k++) {
      const m = pose.slice();
      for (let p = 0; p < m.length; p++) {
        const edge = (m[p - 1] ?? 0) !== (m[p + 1] ?? 0);
        if (edge && rand() < 0.05) m[p] = m[p] ? 0 : 1;
      }
      still.push(m);
    }
    const view = sessionOf(still, 40).windowView();
    const zHalf = autoContrastZHalf(view);
    expect(zHalf).toBe(AUTO_Z_HALF_MAX);
    // Every pair of the held pose stays bright: above 0.75 of full red.
    const lut = contrastLut(zHalf);
    for (let j = 1; j < 40; j++) for (let i = 0; i < j; i++) expect(lut.byte(s0(view, i, j))).toBeGreaterThan(0.75 * 255);
  });

  it('is off before two frames', () => {
    expect(autoContrastZHalf(sessionOf(g.slice(PERF.emptyFrames, PERF.emptyFrames + 1), W).windowView())).toBeNull();
  });
});

/** Z of frames (i, j) of a window that holds the whole (short) recording. */
function s0(view: ReturnType<MaskSession['windowView']>, i: number, j: number): number {
  return view.ringZ[(j % view.window) * view.window + (i % view.window)]!;
}

describe('y4m writer', () => {
  it('writes a stream Chromium reads: header, FRAME markers, 4:2:0 planes that round-trip', () => {
    const bg = backgroundImage(64, 48);
    const frames = [0, 10, 20].map((k) => figureFrame(performancePose({ ...PERF, width: 64, height: 48 }, k), 64, 48, bg, 0));
    const bytes = encodeY4m(frames, 64, 48, 30);
    const header = y4mHeader(64, 48, 30);
    expect(String.fromCharCode(...header)).toBe('YUV4MPEG2 W64 H48 F30:1 Ip A1:1 C420jpeg\n');
    expect(bytes.length).toBe(header.length + 3 * y4mFrameBytes(64, 48));
    const back = decodeY4m(bytes);
    expect(back.frames.length).toBe(3);
    expect(back.fps).toBe(30);
    // Luma is exact to rounding; chroma is averaged over 2×2, so compare flat areas.
    let worst = 0;
    for (let y = 2; y < 46; y++) for (let x = 2; x < 62; x++) {
      const q = (y * 64 + x) * 4;
      // Only pixels whose 2×2 chroma block is uniform.
      const bx = x & ~1, by = y & ~1;
      let flat = true;
      for (const [dx, dy] of [[0, 0], [1, 0], [0, 1], [1, 1]]) {
        const o = ((by + dy!) * 64 + bx + dx!) * 4;
        if (frames[0]![o] !== frames[0]![q] || frames[0]![o + 2] !== frames[0]![q + 2]) flat = false;
      }
      if (!flat) continue;
      for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(back.frames[0]![q + c]! - frames[0]![q + c]!));
    }
    expect(worst).toBeLessThanOrEqual(3);
    expect(() => y4mHeader(63, 48, 30)).toThrow(/even/);
  });
});
