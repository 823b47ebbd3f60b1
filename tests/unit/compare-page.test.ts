/**
 * The page's comparison of two loaded clips (src/app/compare.ts), with the tiles computed by
 * the plain-TypeScript reference instead of the page's pool. Ground truth: the clip's own
 * triangle (a clip against itself), the mirror identity (a clip against its mirror has
 * D* = D of itself), and the command line's --compare-* report on the same recordings.
 */
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import type { PageClip } from '../../src/app/clipData';
import { compareClips, type CompareTiles } from '../../src/app/compare';
import { main } from '../../src/cli/analyze';
import { mirrorState } from '../../src/mocap/state';
import { clipFromSynth, synthesize } from '../../src/mocap/synth';
import { mirrorClip } from '../../src/mocap/transform';
import type { Clip } from '../../src/mocap/types';
import { prepareClip } from '../../src/similarity/prepare';
import { distanceTileReference } from '../../src/similarity/reference';
import { tileShape } from '../../src/similarity/tile';
import { captureStderr } from './captureStderr';

captureStderr();

let ids = 0;
function pageClip(clip: Clip, name: string): PageClip {
  return { ...prepareClip(clip, 'synth', name, []), id: `c${++ids}` };
}

/** D and D* by the reference, on whatever state the comparison hands over. */
const referenceTiles: CompareTiles = async (owner, req) => {
  const s = owner.state;
  const { rows, cols } = tileShape(req);
  const D = new Float32Array(rows * cols);
  const Dstar = new Float32Array(rows * cols);
  const mirror = mirrorState(s.psi, s.twin, new Float32Array(s.psi.length));
  distanceTileReference(s.psi, mirror, s.weights, req, D, Dstar);
  return { D, Dstar, rows, cols };
};

describe('comparing two loaded clips', () => {
  const walkSynth = synthesize('walking', { duration: 3 });
  const walk = pageClip(clipFromSynth(walkSynth), 'walking');

  it('of a clip with itself gives the triangle\'s values and a diagonal warp of cost 0', async () => {
    const c = await compareClips(walk, walk, { tiles: referenceTiles });
    expect(c.step).toBe(1);
    expect([c.rows, c.cols]).toEqual([walk.nFrames, walk.nFrames]);
    // The clip's own D and D*, pair by pair, from its own state.
    const s = walk.state;
    const own = { D: new Float32Array(c.rows * c.cols), Dstar: new Float32Array(c.rows * c.cols) };
    distanceTileReference(s.psi, mirrorState(s.psi, s.twin, new Float32Array(s.psi.length)), s.weights,
      { i0: 0, i1: walk.nFrames, j0: 0, j1: walk.nFrames }, own.D, own.Dstar);
    let worst = 0;
    for (let k = 0; k < own.D.length; k++) worst = Math.max(worst, Math.abs(own.D[k]! - c.D[k]!), Math.abs(own.Dstar[k]! - c.Dstar[k]!));
    expect(worst).toBeLessThan(1e-6);
    const p = c.reading.path;
    expect(p.a.length).toBe(walk.nFrames);
    for (let k = 0; k < p.a.length; k++) expect(p.b[k]).toBe(p.a[k]);
    expect(p.cost).toBeLessThan(1e-6);
    expect(c.droppedA).toEqual([]);
  });

  it('of a clip with its mirror reads the mirror side: D* there is D of the clip itself', async () => {
    // One arm waving: asymmetric, so its mirror is another movement (a walk's mirror is the
    // same walk half a cycle on, which the warp would follow through D).
    const waveSynth = synthesize('arm-wave');
    const wave = pageClip(clipFromSynth(waveSynth), 'arm-wave');
    const mirrored = pageClip(mirrorClip(clipFromSynth(waveSynth)), 'arm-wave mirrored');
    const self = await compareClips(wave, wave, { tiles: referenceTiles });
    const c = await compareClips(wave, mirrored, { tiles: referenceTiles });
    let worst = 0;
    for (let k = 0; k < c.D.length; k++) worst = Math.max(worst, Math.abs(c.Dstar[k]! - self.D[k]!));
    expect(worst).toBeLessThan(1e-5);
    // and the plain D is not: the mirror performance is another movement.
    let far = 0;
    for (let k = 0; k < c.D.length; k++) far = Math.max(far, Math.abs(c.D[k]! - self.D[k]!));
    expect(far).toBeGreaterThan(0.01);
  });

  it('reads two recordings as the command line\'s --compare-amc does', async () => {
    const other = synthesize('walking', { duration: 2.5, period: 1.3 });
    const b = pageClip(clipFromSynth(other), 'slow walking');
    const c = await compareClips(walk, b, { tiles: referenceTiles });
    const dir = mkdtempSync(join(tmpdir(), 'pp-compare-page-'));
    writeFileSync(join(dir, 'w.asf'), walkSynth.asf);
    writeFileSync(join(dir, 'a.amc'), walkSynth.amc);
    writeFileSync(join(dir, 'b.amc'), other.amc);
    expect(await main(['--asf', join(dir, 'w.asf'), '--amc', join(dir, 'a.amc'), '--compare-amc', join(dir, 'b.amc'), '--json', join(dir, 'r.json'), '--quiet'])).toBe(0);
    const r = JSON.parse(readFileSync(join(dir, 'r.json'), 'utf8')) as { overviewShape: number[]; dtw: { cost: number; length: number; mirroredFraction: number }; thetaHalf: number };
    expect([c.rows, c.cols]).toEqual(r.overviewShape);
    expect(c.reading.path.a.length).toBe(r.dtw.length);
    expect(c.reading.path.cost).toBeCloseTo(r.dtw.cost, 3);
    expect(c.reading.mirroredFraction).toBeCloseTo(r.dtw.mirroredFraction, 6);
    // (the kernel and the reference agree to float32 rounding)
    expect(c.reading.thetaHalf).toBeCloseTo(r.thetaHalf, 3);
  });

  it('subsamples both axes alike to fit the picture', async () => {
    const long = pageClip(clipFromSynth(synthesize('walking', { duration: 15 })), 'long walking');
    const c = await compareClips(long, walk, { tiles: referenceTiles });
    expect(c.step).toBe(Math.ceil(long.nFrames / 800));
    expect(c.cols).toBe(Math.ceil(long.nFrames / c.step));
    expect(c.rows).toBe(Math.ceil(walk.nFrames / c.step));
  });
});
