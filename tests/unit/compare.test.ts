/**
 * Cross-recording similarity: the rectangle of D and D* between two recordings (through the
 * kernel), dynamic time warping, the rectangle picture and the CLI's --compare-* mode.
 * Ground truth: the reference D/D*, the clip's own triangle, the mirror identity
 * D(W Ψ_a, W Ψ_b) = D(Ψ_a, Ψ_b), and time stretches whose true alignment is known.
 */
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { main } from '../../src/cli/analyze';
import { parseArgs } from '../../src/cli/args';
import { createKernelEngine } from '../../src/cli/engine';
import { parseAmc } from '../../src/mocap/amc';
import { parseAsf } from '../../src/mocap/asf';
import { parseBvh } from '../../src/mocap/bvh';
import { clipFromAmc } from '../../src/mocap/clip';
import { bodyState, mirrorState, type BodyState } from '../../src/mocap/state';
import { clipFromSynth, synthesize } from '../../src/mocap/synth';
import { mirrorClip } from '../../src/mocap/transform';
import type { Clip } from '../../src/mocap/types';
import { crossRequest, crossState } from '../../src/similarity/cross';
import { dynamicTimeWarp } from '../../src/similarity/dtw';
import { decodeNpy } from '../../src/similarity/npy';
import { rasterRectangle, rectanglePixelToPair, rectangleSize } from '../../src/similarity/picture';
import { distanceTileReference } from '../../src/similarity/reference';
import { dataPath, describeData, readData } from '../dataDir';
import { largestDifference as maxDiff } from './kernel-fixtures';
import { captureStderr } from './captureStderr';

captureStderr();

const TOL = 1e-6;

function amcClip(asf: string, amc: string): Clip {
  const sk = parseAsf(readData('cmu', 'asf', asf), asf);
  return clipFromAmc(sk, parseAmc(readData('cmu', 'amc', amc), sk, amc));
}

/** The rectangle of B's frames (rows) against A's (columns), through the kernel. */
async function rectangle(a: BodyState, b: BodyState, step = 1) {
  const cross = crossState(a, b);
  const engine = createKernelEngine();
  engine.setState({ psi: cross.psi, twin: cross.twin, weights: cross.weights });
  const r = await engine.rect(crossRequest(cross, step));
  return { cross, rows: r.rows, cols: r.cols, D: Float32Array.from(r.D), Dstar: Float32Array.from(r.Dstar) };
}

/** A's own n × n D and D* (the triangle's values), through the same engine. */
async function square(a: BodyState) {
  const engine = createKernelEngine();
  engine.setState({ psi: Float32Array.from(a.psi), twin: a.twin, weights: a.weights });
  const r = await engine.square(1);
  return { D: Float32Array.from(r.D), Dstar: Float32Array.from(r.Dstar) };
}


/** A state whose frame k is frame src[k] of `s`: a time stretch with a known alignment. */
function resampled(s: BodyState, src: number[]): BodyState {
  const J = s.joints.length;
  const psi = new Float64Array(src.length * J * 4);
  src.forEach((f, k) => psi.set(s.psi.subarray(f * J * 4, (f + 1) * J * 4), k * J * 4));
  return { ...s, name: `${s.name} (stretched)`, nFrames: src.length, psi };
}

describe('dynamic time warping', () => {
  it('finds the cheapest monotone path and its cost on a small matrix', () => {
    // rows = B (3 frames), cols = A (4): the cheap cells are (0,0) (0,1) (1,2) (2,3).
    const D = Float32Array.from([
      0, 0, 5, 5,
      5, 5, 0, 5,
      5, 5, 5, 0,
    ]);
    const p = dynamicTimeWarp(D, 3, 4);
    expect(Array.from(p.a)).toEqual([0, 1, 2, 3]);
    expect(Array.from(p.b)).toEqual([0, 0, 1, 2]);
    expect(p.cost).toBe(0);
    expect(p.meanCost).toBe(0);
    // A single row or column is the only path there is.
    expect(Array.from(dynamicTimeWarp(Float32Array.from([1, 2, 3]), 1, 3).a)).toEqual([0, 1, 2]);
    const col = dynamicTimeWarp(Float32Array.from([1, 2, 3]), 3, 1);
    expect(Array.from(col.b)).toEqual([0, 1, 2]);
    expect(col.cost).toBe(6);
    expect(col.meanCost).toBe(2);
  });

  it('is monotone, connected and runs corner to corner on random costs; rejects bad input', () => {
    let s = 7;
    const rnd = () => { s = (Math.imul(s, 1664525) + 1013904223) >>> 0; return s / 2 ** 32; };
    const rows = 37;
    const cols = 53;
    const D = Float32Array.from({ length: rows * cols }, rnd);
    const p = dynamicTimeWarp(D, rows, cols);
    expect([p.a[0], p.b[0]]).toEqual([0, 0]);
    expect([p.a[p.a.length - 1], p.b[p.b.length - 1]]).toEqual([cols - 1, rows - 1]);
    let sum = 0;
    for (let k = 0; k < p.a.length; k++) {
      sum += D[p.b[k]! * cols + p.a[k]!]!;
      if (k === 0) continue;
      const da = p.a[k]! - p.a[k - 1]!;
      const db = p.b[k]! - p.b[k - 1]!;
      expect([0, 1]).toContain(da);
      expect([0, 1]).toContain(db);
      expect(da + db).toBeGreaterThan(0);
    }
    expect(p.cost).toBeCloseTo(sum, 4);
    // No path is cheaper than the optimum: brute force on a tiny matrix.
    const small = Float32Array.from({ length: 4 * 5 }, rnd);
    const best = (r: number, c: number): number => (r === 0 && c === 0 ? small[0]! : small[r * 5 + c]! + Math.min(
      r > 0 && c > 0 ? best(r - 1, c - 1) : Infinity, r > 0 ? best(r - 1, c) : Infinity, c > 0 ? best(r, c - 1) : Infinity));
    expect(dynamicTimeWarp(small, 4, 5).cost).toBeCloseTo(best(3, 4), 5);
    expect(() => dynamicTimeWarp(Float32Array.from([0, NaN]), 1, 2)).toThrow(/is NaN/);
    expect(() => dynamicTimeWarp(new Float32Array(3), 2, 2)).toThrow(/needs 2 × 2/);
  });
});

describe('the rectangle picture', () => {
  it('puts A across and B up, the longer side at the requested size, the path in yellow', () => {
    expect(rectangleSize(100, 400, 800)).toEqual({ width: 800, height: 200 });
    expect(rectangleSize(400, 100, 800)).toEqual({ width: 200, height: 800 });
    // rows = 2 (B), cols = 3 (A); D = 0 only at (b = 0, a = 2): bottom-right is red.
    const D = Float32Array.from([1, 1, 0, 1, 1, 1]);
    const Ds = Float32Array.from([1, 1, 1, 0, 1, 1]); // D* = 0 at (b = 1, a = 0): top-left is cyan
    const img = rasterRectangle(D, Ds, 2, 3, 50, 30);
    expect([img.width, img.height]).toEqual([30, 20]);
    const px = (x: number, y: number) => Array.from(img.rgba.subarray((y * img.width + x) * 4, (y * img.width + x) * 4 + 4));
    expect(px(29, 19)).toEqual([255, 0, 0, 255]);
    expect(px(0, 0)).toEqual([0, 255, 255, 255]);
    expect(px(15, 5)).toEqual([0, 0, 0, 255]);
    expect(rectanglePixelToPair(29, 19, 30, 20, 2, 3)).toEqual([2, 0]);
    expect(rectanglePixelToPair(0, 0, 30, 20, 2, 3)).toEqual([0, 1]);
    expect(rectanglePixelToPair(30, 0, 30, 20, 2, 3)).toBeNull();
    const withPath = rasterRectangle(D, Ds, 2, 3, 50, 30, { a: [0, 1, 2], b: [0, 1, 1] });
    const yellow = (x: number, y: number) => Array.from(withPath.rgba.subarray((y * 30 + x) * 4, (y * 30 + x) * 4 + 3));
    expect(yellow(5, 14)).toEqual([255, 255, 0]); // (a 0, b 0): the bottom-left cell's centre
    expect(yellow(15, 4)).toEqual([255, 255, 0]); // (a 1, b 1)
    expect(yellow(25, 4)).toEqual([255, 255, 0]); // (a 2, b 1)
    expect(yellow(10, 9)).toEqual([255, 255, 0]); // on the segment between the first two
    expect(yellow(25, 14)).toEqual([255, 0, 0]); // off the path: the plot's own colour
  });
});

describe('shared joints', () => {
  it('keeps the joints both recordings have, limb joints only with their twins, and refuses disjoint ones', () => {
    const mk = (joints: string[], twin: number[]): BodyState => ({
      name: joints.join('+'), fps: 120, nFrames: 1, joints, weights: new Float64Array(joints.length).fill(1 / joints.length),
      twin: Int32Array.from(twin), side: [], psi: new Float64Array(joints.length * 4).fill(0.5), heading: new Float64Array(1),
      rootXZ: new Float64Array(2), rootY: new Float64Array(1), missing: [],
    });
    const a = mk(['root', 'thorax', 'lfemur', 'rfemur', 'lhumerus', 'rhumerus'], [0, 1, 3, 2, 5, 4]);
    const b = mk(['root', 'lfemur', 'rfemur', 'lhumerus'], [0, 2, 1, 3]);
    const c = crossState(a, b);
    expect(c.joints).toEqual(['root', 'lfemur', 'rfemur']);
    expect(Array.from(c.twin)).toEqual([0, 2, 1]);
    expect(Array.from(c.weights)).toEqual([1 / 3, 1 / 3, 1 / 3]);
    expect(c.droppedA).toEqual(['thorax', 'lhumerus', 'rhumerus']);
    expect(c.droppedB).toEqual(['lhumerus']);
    expect(c.psi).toHaveLength(2 * 3 * 4);
    expect(() => crossState(a, mk(['head'], [0]))).toThrow(/share no joint/);
  });
});

describeData('cross-recording D and D* on real and synthesised motion', () => {
  it('a clip against itself gives its triangle\'s values, D and D*', async () => {
    const s = bodyState(amcClip('07.asf', '07_03.amc'));
    const r = await rectangle(s, s);
    const own = await square(s);
    expect([r.rows, r.cols]).toEqual([s.nFrames, s.nFrames]);
    expect(maxDiff(r.D, own.D)).toBeLessThan(TOL);
    expect(maxDiff(r.Dstar, own.Dstar)).toBeLessThan(TOL);
    // and the reference on a corner of it
    const ref = new Float64Array(20 * 30);
    const refS = new Float64Array(20 * 30);
    distanceTileReference(s.psi, mirrorState(s.psi, s.twin), s.weights, { i0: 100, i1: 120, j0: 300, j1: 330 }, ref, refS);
    for (let i = 0; i < 20; i++) for (let j = 0; j < 30; j++) {
      expect(Math.abs(r.D[(100 + i) * r.cols + 300 + j]! - ref[i * 30 + j]!)).toBeLessThan(TOL);
      expect(Math.abs(r.Dstar[(100 + i) * r.cols + 300 + j]! - refS[i * 30 + j]!)).toBeLessThan(TOL);
    }
  });

  it('a clip against its mirror image: Z* of the pair is Z of the clip itself (and Z is its Z*)', async () => {
    const clip = amcClip('135.asf', '135_04.amc');
    const s = bodyState(clip);
    const m = bodyState(mirrorClip(clip));
    const step = 3;
    const r = await rectangle(s, m, step);
    const own = await rectangle(s, s, step);
    const beta = 40;
    let worst = 0;
    let worstStar = 0;
    for (let k = 0; k < r.D.length; k++) {
      worst = Math.max(worst, Math.abs(Math.exp(-beta * r.Dstar[k]!) - Math.exp(-beta * own.D[k]!)));
      worstStar = Math.max(worstStar, Math.abs(Math.exp(-beta * r.D[k]!) - Math.exp(-beta * own.Dstar[k]!)));
    }
    expect(worst).toBeLessThan(1e-4);
    expect(worstStar).toBeLessThan(1e-4);
    // A kick is asymmetric: its mirror is not the clip (the test is not trivially satisfied).
    let differs = 0;
    for (let k = 0; k < r.D.length; k++) if (Math.abs(r.D[k]! - own.D[k]!) > 0.01) differs++;
    expect(differs / r.D.length).toBeGreaterThan(0.2);
  });

  it('the warping path against a copy stretched 1.5× by repeating frames is exactly the repetition', async () => {
    const s = bodyState(amcClip('07.asf', '07_03.amc'));
    const src = Array.from({ length: Math.floor(s.nFrames * 1.5) }, (_, k) => Math.floor(k / 1.5));
    const b = resampled(s, src);
    const r = await rectangle(s, b);
    const p = dynamicTimeWarp(r.D, r.rows, r.cols);
    expect(Array.from(p.b)).toEqual(src.map((_, k) => k));
    expect(Array.from(p.a)).toEqual(src);
    expect(p.meanCost).toBeLessThan(1e-6);
  });

  it('the warping path between one synthesised walk sampled at 120 and at 180 fps recovers the 1.5× stretch', async () => {
    const load = (fps: number) => {
      return bodyState(clipFromSynth(synthesize('walking', { fps, duration: 3, seed: 5 })));
    };
    const a = load(120);
    const b = load(180);
    const r = await rectangle(a, b);
    const p = dynamicTimeWarp(r.D, r.rows, r.cols);
    let worst = 0;
    let sxy = 0;
    let sxx = 0;
    for (let k = 0; k < p.a.length; k++) {
      worst = Math.max(worst, Math.abs(p.a[k]! - (p.b[k]! * 120) / 180));
      sxy += p.a[k]! * p.b[k]!;
      sxx += p.b[k]! * p.b[k]!;
    }
    expect(worst).toBeLessThanOrEqual(2); // frames of A
    expect(sxy / sxx).toBeCloseTo(120 / 180, 2); // slope through the origin
  });

  it('the CLI: --compare-amc writes the rectangle as PNG and NPY and the warp in the JSON', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'pp-compare-'));
    expect(await main(['--asf', dataPath('cmu/asf/07.asf'), '--amc', dataPath('cmu/amc/07_03.amc'), '--compare-amc', dataPath('cmu/amc/07_05.amc'),
      '--json', join(dir, 'c.json'), '--png', join(dir, 'c.png'), '--npy', join(dir, 'c'), '--width', '300', '--quiet'])).toBe(0);
    const r = JSON.parse(readFileSync(join(dir, 'c.json'), 'utf8'));
    expect(r.a).toMatchObject({ amc: '07_03.amc', framesUsed: 415, fps: 120 });
    expect(r.b).toMatchObject({ amc: '07_05.amc', framesUsed: 517 });
    expect(r.overviewShape).toEqual([517, 415]);
    expect(r.dtw.path[0]).toEqual([1, 1]);
    expect(r.dtw.path[r.dtw.path.length - 1]).toEqual([415, 517]);
    expect(r.dtw.length).toBe(r.dtw.path.length);
    expect(r.dtw.mirroredFraction).toBeLessThan(0.2); // the same side leads in both walks' alignment
    const png = readFileSync(join(dir, 'c.png'));
    expect(png.readUInt32BE(16)).toBe(Math.round((300 * 415) / 517));
    expect(png.readUInt32BE(20)).toBe(300);
    const D = decodeNpy(readFileSync(join(dir, 'c.D.npy')));
    const Ds = decodeNpy(readFileSync(join(dir, 'c.Dstar.npy')));
    expect(D.shape).toEqual([517, 415]);
    const a = bodyState(amcClip('07.asf', '07_03.amc'));
    const b = bodyState(amcClip('07.asf', '07_05.amc'));
    // Row 200 of B against columns 10..13 of A, by the reference.
    const psi = new Float64Array([...a.psi.subarray(10 * 60, 14 * 60), ...b.psi.subarray(200 * 60, 201 * 60)]);
    const ref = new Float64Array(4);
    const refS = new Float64Array(4);
    distanceTileReference(psi, mirrorState(psi, a.twin), a.weights, { i0: 4, i1: 5, j0: 0, j1: 4 }, ref, refS);
    for (let k = 0; k < 4; k++) {
      expect(Math.abs(D.data[200 * 415 + 10 + k]! - ref[k]!)).toBeLessThan(TOL);
      expect(Math.abs(Ds.data[200 * 415 + 10 + k]! - refS[k]!)).toBeLessThan(TOL);
    }
    // The path's cost is the sum of D along it (overview = full resolution here).
    let sum = 0;
    for (const [fa, fb] of r.dtw.path as [number, number][]) sum += D.data[(fb - 1) * 415 + fa - 1]!;
    expect(r.dtw.cost).toBeCloseTo(sum, 3);
  });

  it('the CLI compares across formats over the shared joints, and checks its options', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'pp-compare-'));
    expect(await main(['--asf', dataPath('cmu/asf/16.asf'), '--amc', dataPath('cmu/amc/16_15.amc'), '--compare-bvh', dataPath('cmu/bvh/16_15.daz.bvh'),
      '--json', join(dir, 'x.json'), '--quiet'])).toBe(0);
    const r = JSON.parse(readFileSync(join(dir, 'x.json'), 'utf8'));
    expect(r.droppedJoints).toEqual({ a: ['thorax', 'upperneck'], b: [] });
    expect(r.joints).toHaveLength(13);
    const daz = parseBvh(readData('cmu', 'bvh', '16_15.daz.bvh'), '16_15.daz.bvh');
    expect(r.b.framesUsed).toBe(daz.clip.nFrames);
    // The same take in two releases. The Daz release has one T-pose row before the AMC's first
    // frame (MANIFEST: BVH rows = AMC frames + 1): the warp finds that offset almost everywhere.
    const offsetOne = (r.dtw.path as [number, number][]).filter(([fa, fb]) => fb - fa === 1).length;
    expect(offsetOne / r.dtw.path.length).toBeGreaterThan(0.95);
    expect(r.dtw.meanAngle).toBeLessThan(15);
    expect(() => parseArgs(['--bvh', 'a.bvh', '--compare-asf', 'b.asf'])).toThrow(/--compare-asf needs --compare-amc/);
    expect(() => parseArgs(['--bvh', 'a.bvh', '--compare-amc', 'b.amc'])).toThrow(/needs --compare-asf/);
    expect(() => parseArgs(['--bvh', 'a.bvh', '--compare-bvh', 'b.bvh', '--dot', 'g.dot'])).toThrow(/--dot is for one recording/);
  });
});

