import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { main } from '../../src/cli/analyze';
import { decodeNpy } from '../../src/similarity/npy';
import { parseAsf } from '../../src/mocap/asf';
import { parseAmc } from '../../src/mocap/amc';
import { clipFromAmc } from '../../src/mocap/clip';
import { bodyState, mirrorState } from '../../src/mocap/state';
import { distanceTileReference } from '../../src/similarity/reference';
import { dataPath, describeData, PROJECT_ROOT, readData } from '../dataDir';

let stderr: string[] = [];
beforeEach(() => {
  stderr = [];
  vi.spyOn(process.stderr, 'write').mockImplementation((chunk: string | Uint8Array) => {
    stderr.push(String(chunk));
    return true;
  });
});
afterEach(() => vi.restoreAllMocks());

const tmp = () => mkdtempSync(join(tmpdir(), 'pp-cli-'));

describe('analyze: usage and bad input', () => {
  it('exits 2 with one line for a usage error', async () => {
    expect(await main(['--amc', 'x.amc'])).toBe(2);
    expect(stderr.join('')).toMatch(/^analyze: --asf and --amc go together\nusage:/);
    expect(await main(['--bvh', 'a.bvh', '--step', '0'])).toBe(2);
    expect(stderr.join('')).toMatch(/--step expects a whole number ≥ 1, got "0"/);
    expect(await main(['--bogus'])).toBe(2);
  });
  it('exits 2 naming file and line for a bad BVH, and a missing file', async () => {
    const dir = tmp();
    writeFileSync(join(dir, 'broken.bvh'), 'HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 x\n');
    expect(await main(['--bvh', join(dir, 'broken.bvh')])).toBe(2);
    expect(stderr).toEqual(['analyze: broken.bvh:4: OFFSET: expected a number, got "x"\n']);
    stderr.length = 0;
    expect(await main(['--bvh', join(dir, 'absent.bvh')])).toBe(2);
    expect(stderr).toEqual(['analyze: absent.bvh: cannot read: ENOENT\n']);
  });
  it('as a process: exit code 2, one stderr line, no stack trace', () => {
    const dir = tmp();
    writeFileSync(join(dir, 'garbage.bvh'), Buffer.from([0, 1, 2, 3, 255, 254]));
    const r = spawnSync(process.execPath, ['--import', 'tsx', join(PROJECT_ROOT, 'src/cli/analyze.ts'), '--bvh', join(dir, 'garbage.bvh')], { encoding: 'utf8', cwd: PROJECT_ROOT });
    expect(r.status).toBe(2);
    expect(r.stderr.trim().split('\n')).toEqual(['analyze: garbage.bvh:1: binary data (NUL byte): not a text motion file']);
  });
});

describeData('analyze on real CMU trials', () => {
  it('writes JSON, PNG and NPY for 07_03 (walking)', async () => {
    const dir = tmp();
    const code = await main(['--asf', dataPath('cmu/asf/07.asf'), '--amc', dataPath('cmu/amc/07_03.amc'),
      '--json', join(dir, 'o.json'), '--png', join(dir, 'o.png'), '--npy', join(dir, 'o'), '--width', '400',
      '--dot', join(dir, 'o.dot'), '--graphml', join(dir, 'o.graphml'), '--quiet']);
    expect(code).toBe(0);
    const r = JSON.parse(readFileSync(join(dir, 'o.json'), 'utf8'));
    expect(r.framesUsed).toBe(415);
    expect(r.fps).toBe(120);
    expect(r.joints).toHaveLength(15);
    expect(r.medianD).toBeCloseTo(0.0104757470786, 6);
    expect(r.thetaHalfAuto).toBe(true);
    expect(r.beta).toBeCloseTo(Math.LN2 / (1 - Math.cos((r.thetaHalf * Math.PI) / 360)), 9);
    expect(r.thetaHalf).toBeGreaterThan(10);
    expect(r.thetaHalf).toBeLessThan(25);
    expect(r.symmetricFraction).toBeGreaterThanOrEqual(0);
    expect(r.symmetricFraction).toBeLessThan(0.2); // walking poses are asymmetric
    for (const k of ['parse_ms', 'state_ms', 'similarity_ms', 'write_ms']) expect(r.timings[k]).toBeGreaterThanOrEqual(0);

    // motion graph (issue 4): walking is an anti-phase cycle with A and A* joined both ways
    expect(r.classification.labels).toContain('anti-phase-cycle');
    expect(r.classification.period_s).toBeGreaterThan(0.9);
    expect(r.classification.period_s).toBeLessThan(1.3);
    expect(r.classification.symmetricFraction).toBeCloseTo(r.symmetricFraction, 1);
    const cycle = r.motifs.find((m: { label: string }) => m.label === 'anti-phase-cycle');
    expect(cycle.from).toBeGreaterThanOrEqual(1);
    expect(cycle.to).toBeLessThanOrEqual(415);
    expect(r.graph.nodes.map((n: { name: string }) => n.name).sort()).toEqual(['A', 'A*']);
    for (const node of r.graph.nodes) expect(Object.keys(node)).toEqual(expect.arrayContaining(['id', 'name', 'symmetric', 'mirrorOf', 'frames']));
    for (const e of r.graph.edges) expect(Object.keys(e)).toEqual(expect.arrayContaining(['id', 'name', 'from', 'to', 'reversible', 'mirrorOf', 'symmetric', 'spans']));
    expect(readFileSync(join(dir, 'o.dot'), 'utf8')).toMatch(/^digraph [\s\S]*"n0" -> "n1"/);
    expect(readFileSync(join(dir, 'o.graphml'), 'utf8')).toMatch(/<graphml[\s\S]*<edge /);

    const png = readFileSync(join(dir, 'o.png'));
    expect(png.subarray(1, 4).toString()).toBe('PNG');
    expect(png.readUInt32BE(16)).toBe(400);
    expect(png.readUInt32BE(20)).toBe(200);

    const D = decodeNpy(readFileSync(join(dir, 'o.D.npy')));
    const Ds = decodeNpy(readFileSync(join(dir, 'o.Dstar.npy')));
    expect(D.shape).toEqual([415, 415]);
    expect(Ds.shape).toEqual([415, 415]);
    // numbers agree with the reference computation
    const sk = parseAsf(readData('cmu/asf/07.asf'), '07.asf');
    const s = bodyState(clipFromAmc(sk, parseAmc(readData('cmu/amc/07_03.amc'), sk, '07_03.amc')));
    const ref = new Float64Array(2);
    const refS = new Float64Array(2);
    distanceTileReference(s.psi, mirrorState(s.psi, s.twin), s.weights, { i0: 5, i1: 6, j0: 413, j1: 415 }, ref, refS);
    expect(D.data[5 * 415 + 414]).toBeCloseTo(ref[1]!, 6);
    expect(Ds.data[5 * 415 + 413]).toBeCloseTo(refS[0]!, 6);
    expect(D.data[100 * 415 + 100]).toBeLessThan(1e-6);
  });

  it('--from/--to are file frame numbers, --step keeps every S-th frame, --theta-half fixes β', async () => {
    const dir = tmp();
    expect(await main(['--asf', dataPath('cmu/asf/135.asf'), '--amc', dataPath('cmu/amc/135_04.amc'),
      '--from', '11', '--to', '410', '--step', '4', '--theta-half', '20', '--json', join(dir, 'r.json'), '--quiet'])).toBe(0);
    const r = JSON.parse(readFileSync(join(dir, 'r.json'), 'utf8'));
    expect(r.framesUsed).toBe(100);
    expect(r.frameRange).toEqual({ from: 11, to: 407, step: 4 });
    expect(r.fps).toBe(30);
    expect(r.thetaHalf).toBe(20);
    expect(r.thetaHalfAuto).toBe(false);
    expect(r.beta).toBeCloseTo(Math.LN2 / (1 - Math.cos((20 * Math.PI) / 360)), 9);
    // motif frames are file frame numbers inside the range
    for (const m of r.motifs) {
      expect(m.from).toBeGreaterThanOrEqual(11);
      expect(m.to).toBeLessThanOrEqual(410);
    }
  });
  it('the calibration pose 135_08 is stillness', async () => {
    const dir = tmp();
    expect(await main(['--asf', dataPath('cmu/asf/135.asf'), '--amc', dataPath('cmu/amc/135_08.amc'), '--json', join(dir, 's.json'), '--quiet'])).toBe(0);
    const r = JSON.parse(readFileSync(join(dir, 's.json'), 'utf8'));
    expect(r.classification.labels).toEqual(['stillness']);
    expect(r.thetaHalf).toBe(5); // auto θ½ clamped: a still clip must not turn noise into contrast
  });

  it('BVH: T-pose trimmed by default, not when --from is given', async () => {
    const dir = tmp();
    expect(await main(['--bvh', dataPath('cmu/bvh/131_01.max.bvh'), '--to', '300', '--json', join(dir, 'a.json'), '--quiet'])).toBe(0);
    expect(JSON.parse(readFileSync(join(dir, 'a.json'), 'utf8')).framesUsed).toBe(300);
    expect(await main(['--bvh', dataPath('cmu/bvh/16_15.daz.bvh'), '--json', join(dir, 'b.json'), '--quiet'])).toBe(0);
    const b = JSON.parse(readFileSync(join(dir, 'b.json'), 'utf8'));
    expect(b.restPoseTrimmed).toBeGreaterThan(0);
    expect(b.framesUsed).toBe(472 - b.restPoseTrimmed);
    expect(b.joints).toHaveLength(13);
    expect(await main(['--bvh', dataPath('cmu/bvh/16_15.daz.bvh'), '--from', '1', '--json', join(dir, 'c.json'), '--quiet'])).toBe(0);
    expect(JSON.parse(readFileSync(join(dir, 'c.json'), 'utf8')).framesUsed).toBe(472);
  });
});
