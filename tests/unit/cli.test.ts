import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { inflateSync } from 'node:zlib';
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { main, OVERVIEW_MAX } from '../../src/cli/analyze';
import { decodeNpy } from '../../src/similarity/npy';
import { parseAsf } from '../../src/mocap/asf';
import { parseAmc } from '../../src/mocap/amc';
import { clipFromAmc } from '../../src/mocap/clip';
import { bodyState, mirrorState, type BodyState } from '../../src/mocap/state';
import { distanceTileReference } from '../../src/similarity/reference';
import { angleOfDistance, distanceOfAngle } from '../../src/similarity/sensitivity';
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

/** An 8-bit RGBA PNG as written by the CLI (filter type 0 on every row), decoded. */
function readPng(bytes: Buffer): { width: number; height: number; rgba: Uint8Array } {
  expect(bytes.subarray(0, 8)).toEqual(Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]));
  let width = 0;
  let height = 0;
  const idat: Buffer[] = [];
  for (let o = 8; o < bytes.length;) {
    const len = bytes.readUInt32BE(o);
    const type = bytes.toString('ascii', o + 4, o + 8);
    const data = bytes.subarray(o + 8, o + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      expect([data[8], data[9]]).toEqual([8, 6]); // 8 bit, RGBA
    } else if (type === 'IDAT') idat.push(data);
    o += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat));
  expect(raw.length).toBe((width * 4 + 1) * height);
  const rgba = new Uint8Array(width * height * 4);
  for (let y = 0; y < height; y++) {
    expect(raw[y * (width * 4 + 1)]).toBe(0);
    rgba.set(raw.subarray(y * (width * 4 + 1) + 1, (y + 1) * (width * 4 + 1)), y * width * 4);
  }
  return { width, height, rgba };
}

/**
 * Pixels of the rotated triangle whose centre lies well inside one cell, with that cell's pair,
 * from the geometry of docs/conventions.md §5 (cell (i, j) centred at x = (i + j)/2, height
 * (j − i)/2, in frames; the picture is n frames wide and n/2 high).
 */
function cellPixels(width: number, height: number, n: number, count: number): { px: number; py: number; i: number; j: number }[] {
  const out: { px: number; py: number; i: number; j: number }[] = [];
  for (let k = 0; out.length < count && k < 200_000; k++) {
    const px = (k * 7919) % width;
    const py = (k * 104_729) % height;
    const x = ((px + 0.5) / width) * n - 0.5;
    const h = ((height - py - 0.5) / height) * (n / 2);
    const i = x - h;
    const j = x + h;
    const ri = Math.round(i);
    const rj = Math.round(j);
    if (Math.abs(i - ri) > 0.3 || Math.abs(j - rj) > 0.3 || ri < 0 || rj > n - 1 || ri > rj) continue;
    out.push({ px, py, i: ri, j: rj });
  }
  return out;
}

/** The CLI's picture against the reference: red = 255·exp(−βD), green = blue = 255·exp(−βD*). */
function expectPictureOf(png: { width: number; height: number; rgba: Uint8Array }, s: BodyState, n: number, step: number, beta: number): void {
  const mirror = mirrorState(s.psi, s.twin);
  const cells = cellPixels(png.width, png.height, n, 300);
  expect(cells.length).toBe(300);
  let lit = 0;
  for (const c of cells) {
    const d = new Float64Array(1);
    const ds = new Float64Array(1);
    distanceTileReference(s.psi, mirror, s.weights, { i0: c.i * step, i1: c.i * step + 1, j0: c.j * step, j1: c.j * step + 1 }, d, ds);
    const o = (c.py * png.width + c.px) * 4;
    const at = `pixel (${c.px}, ${c.py}) = pair (${c.i * step}, ${c.j * step})`;
    expect(Math.abs(png.rgba[o]! - 255 * Math.exp(-beta * d[0]!)), at).toBeLessThanOrEqual(1);
    expect(Math.abs(png.rgba[o + 1]! - 255 * Math.exp(-beta * ds[0]!)), at).toBeLessThanOrEqual(1);
    expect(png.rgba[o + 2], at).toBe(png.rgba[o + 1]);
    expect(png.rgba[o + 3], at).toBe(255);
    if (png.rgba[o]! > 40 || png.rgba[o + 1]! > 40) lit++;
  }
  // Not a black picture that happens to match a far-apart sample.
  expect(lit).toBeGreaterThan(30);
  // Outside the triangle (top corners) nothing is drawn.
  expect(png.rgba[3]).toBe(0);
  expect(png.rgba[(png.width - 1) * 4 + 3]).toBe(0);
}

/** Frames whose pose is symmetric under θ_s (D*_ii ≤ 1 − cos(θ_s/2)), by the reference. */
function symmetricShare(s: BodyState, thetaS: number): number {
  const mirror = mirrorState(s.psi, s.twin);
  const d = new Float64Array(1);
  const ds = new Float64Array(1);
  let k = 0;
  for (let f = 0; f < s.nFrames; f++) {
    distanceTileReference(s.psi, mirror, s.weights, { i0: f, i1: f + 1, j0: f, j1: f + 1 }, d, ds);
    if (ds[0]! <= distanceOfAngle(thetaS)) k++;
  }
  return k / s.nFrames;
}

function amcState(subject: string, trial: string): BodyState {
  const sk = parseAsf(readData(`cmu/asf/${subject}.asf`), `${subject}.asf`);
  return bodyState(clipFromAmc(sk, parseAmc(readData(`cmu/amc/${trial}.amc`), sk, `${trial}.amc`)));
}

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
  it('--help prints the usage with every option on stdout and exits 0 without reading anything', async () => {
    const out: string[] = [];
    vi.spyOn(process.stdout, 'write').mockImplementation((chunk: string | Uint8Array) => { out.push(String(chunk)); return true; });
    for (const flag of ['--help', '-h']) {
      out.length = 0;
      // The other arguments would be an error (no input, an unknown file): help wins.
      expect(await main([flag, '--bvh', '/nonexistent/x.bvh'])).toBe(0);
      const text = out.join('');
      expect(text).toMatch(/^usage: npm run analyze -- \(--asf S\.asf --amc T\.amc \| --bvh T\.bvh\)/);
      for (const option of ['--from', '--to', '--step', '--theta-half', '--theta-symmetric', '--json', '--png', '--width', '--npy', '--dot', '--graphml', '--quiet']) {
        expect(text, option).toContain(`[${option}`);
      }
    }
    expect(stderr).toEqual([]);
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
    const t0 = performance.now();
    const code = await main(['--asf', dataPath('cmu/asf/07.asf'), '--amc', dataPath('cmu/amc/07_03.amc'),
      '--json', join(dir, 'o.json'), '--png', join(dir, 'o.png'), '--npy', join(dir, 'o'), '--width', '400',
      '--dot', join(dir, 'o.dot'), '--graphml', join(dir, 'o.graphml'), '--quiet']);
    const wallMs = performance.now() - t0;
    expect(code).toBe(0);
    const r = JSON.parse(readFileSync(join(dir, 'o.json'), 'utf8'));
    expect(r.framesUsed).toBe(415);
    expect(r.fps).toBe(120);
    expect(r.joints).toHaveLength(15);
    // The exact median of D over i < j of this clip, from the independent reference vectors
    // (vectors/07_03.amc.json): the CLI reads a sample of the pairs, so agreement is to 0.5 %.
    const exactMedian = (JSON.parse(readData('vectors/07_03.amc.json')) as { medianD_upper: number }).medianD_upper;
    expect(Math.abs(r.medianD / exactMedian - 1)).toBeLessThan(0.005);
    expect(r.thetaHalfAuto).toBe(true);
    expect(Math.abs(r.thetaHalf - angleOfDistance(exactMedian))).toBeLessThan(0.05);
    expect(r.beta).toBeCloseTo(Math.LN2 / (1 - Math.cos((r.thetaHalf * Math.PI) / 360)), 9);
    // Symmetric frames under the default θ_s = 12°, counted by the reference: walking's poses
    // are asymmetric, a few near double support excepted.
    const s = amcState('07', '07_03');
    expect(r.thetaSymmetric).toBe(12);
    expect(r.symmetricFraction).toBeCloseTo(symmetricShare(s, 12), 12);
    expect(r.symmetricFraction).toBeLessThan(0.2);
    // Stage timings are milliseconds of this run: each one a part of the wall time the test saw.
    const stages = ['parse_ms', 'state_ms', 'similarity_ms', 'analysis_ms', 'write_ms'];
    expect(Object.keys(r.timings).sort()).toEqual([...stages].sort());
    for (const k of stages) expect(Number.isFinite(r.timings[k]), k).toBe(true);
    expect(Math.min(...stages.map((k) => r.timings[k]))).toBeGreaterThanOrEqual(0);
    expect(stages.reduce((a, k) => a + r.timings[k], 0)).toBeLessThanOrEqual(wallMs);
    // Reading a 312 KB file is work: not a zero or a stale value.
    expect(r.timings.parse_ms).toBeGreaterThan(0);

    // motion graph: walking is an anti-phase cycle with A and A* joined both ways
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

    const png = readPng(readFileSync(join(dir, 'o.png')));
    expect([png.width, png.height]).toEqual([400, 200]);
    expectPictureOf(png, s, 415, 1, r.beta);

    const D = decodeNpy(readFileSync(join(dir, 'o.D.npy')));
    const Ds = decodeNpy(readFileSync(join(dir, 'o.Dstar.npy')));
    expect(D.shape).toEqual([415, 415]);
    expect(Ds.shape).toEqual([415, 415]);
    // numbers agree with the reference computation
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
  it('--theta-symmetric sets the angle under which a pose counts as symmetric', async () => {
    const dir = tmp();
    const s = amcState('07', '07_03');
    const runAt = async (deg: number) => {
      expect(await main(['--asf', dataPath('cmu/asf/07.asf'), '--amc', dataPath('cmu/amc/07_03.amc'), '--theta-symmetric', String(deg),
        '--json', join(dir, `s${deg}.json`), '--quiet'])).toBe(0);
      return JSON.parse(readFileSync(join(dir, `s${deg}.json`), 'utf8'));
    };
    const wide = await runAt(30);
    expect(wide.thetaSymmetric).toBe(30);
    expect(wide.symmetricThreshold).toBeCloseTo(1 - Math.cos((15 * Math.PI) / 180), 12);
    expect(wide.symmetricFraction).toBeCloseTo(symmetricShare(s, 30), 12);
    // Walking's mirror angle D*_ii lies between about 18° and 31°: at the default 12° no pose is
    // symmetric, at 30° nearly all are, at 20° some.
    expect(wide.symmetricFraction).toBeGreaterThan(0.8);
    // The motion graph reads the same threshold: its share of symmetric poses follows.
    expect(wide.classification.symmetricFraction).toBeGreaterThan(0.5);
    const middle = await runAt(20);
    expect(middle.symmetricFraction).toBeCloseTo(symmetricShare(s, 20), 12);
    expect(middle.symmetricFraction).toBeGreaterThan(0.02);
    expect(middle.symmetricFraction).toBeLessThan(0.5);
    expect((await runAt(12)).symmetricFraction).toBe(0);
    expect(await main(['--bvh', 'x.bvh', '--theta-symmetric', '180'])).toBe(2);
    expect(stderr.join('')).toMatch(/--theta-symmetric expects an angle in degrees \(0, 180\), got "180"/);
  });

  it('a clip over the overview limit (14_14, 4653 frames): overview for the statistics and picture, full-resolution NPY', async () => {
    const dir = tmp();
    try {
      expect(await main(['--asf', dataPath('cmu/asf/14.asf'), '--amc', dataPath('cmu/amc/14_14.amc'), '--json', join(dir, 'l.json'),
        '--png', join(dir, 'l.png'), '--width', '600', '--npy', join(dir, 'l'), '--quiet'])).toBe(0);
      const r = JSON.parse(readFileSync(join(dir, 'l.json'), 'utf8'));
      const N = 4653;
      expect(N).toBeGreaterThan(OVERVIEW_MAX);
      expect(r.framesUsed).toBe(N);
      expect(r.overviewStep).toBe(Math.ceil(N / OVERVIEW_MAX));
      const s = amcState('14', '14_14');
      const mirror = mirrorState(s.psi, s.twin);
      // The matrices are the whole clip, every frame: pairs at odd frames are not in the overview.
      const D = decodeNpy(readFileSync(join(dir, 'l.D.npy')));
      const Ds = decodeNpy(readFileSync(join(dir, 'l.Dstar.npy')));
      expect(D.shape).toEqual([N, N]);
      expect(Ds.shape).toEqual([N, N]);
      for (const [i, j] of [[0, 1], [1, 4652], [2327, 2328], [4651, 3], [777, 4001]] as const) {
        const d = new Float64Array(1);
        const ds = new Float64Array(1);
        distanceTileReference(s.psi, mirror, s.weights, { i0: i, i1: i + 1, j0: j, j1: j + 1 }, d, ds);
        expect(Math.abs(D.data[i * N + j]! - d[0]!), `D(${i}, ${j})`).toBeLessThan(1e-6);
        expect(Math.abs(Ds.data[i * N + j]! - ds[0]!), `D*(${i}, ${j})`).toBeLessThan(1e-6);
      }
      // Automatic θ½ of a long clip: its grid and sample of pairs against the exact median of D
      // over all 10.8 million pairs i < j (from the full matrix, checked just above).
      const upper = new Float32Array((N * (N - 1)) / 2);
      for (let i = 0, k = 0; i < N; i++) { upper.set(D.data.subarray(i * N + i + 1, (i + 1) * N), k); k += N - i - 1; }
      upper.sort();
      const m = upper.length >> 1;
      const exact = (upper[m - 1]! + upper[m]!) / 2;
      expect(r.thetaHalfAuto).toBe(true);
      expect(Math.abs(r.medianD / exact - 1)).toBeLessThan(0.01);
      expect(Math.abs(r.thetaHalf - angleOfDistance(exact))).toBeLessThan(0.2);
      // The picture is the overview: cell (i, j) is the pair of frames (2i, 2j).
      const png = readPng(readFileSync(join(dir, 'l.png')));
      expect([png.width, png.height]).toEqual([600, 300]);
      expectPictureOf(png, s, Math.ceil(N / r.overviewStep), r.overviewStep, r.beta);
      // The motion graph is read on the overview; its frames are file frames of the whole clip.
      expect(r.motifs.length).toBeGreaterThan(0);
      for (const mo of r.motifs) {
        expect(mo.from).toBeGreaterThanOrEqual(1);
        expect(mo.to).toBeLessThanOrEqual(N);
      }
      expect(r.motifs.some((mo: { to: number }) => mo.to > OVERVIEW_MAX)).toBe(true);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });

  it('automatic θ½ is clamped at 45° for a clip of unrelated poses', async () => {
    // Every frame a random pose of subject 07's skeleton: the median angle between two frames
    // is far above 45°, where Z would turn every pair grey.
    const dir = tmp();
    const sk = parseAsf(readData('cmu/asf/07.asf'), '07.asf');
    let seed = 12345;
    const rnd = () => { seed = (Math.imul(seed, 1664525) + 1013904223) >>> 0; return seed / 2 ** 32; };
    const lines = [':FULLY-SPECIFIED', ':DEGREES'];
    for (let f = 1; f <= 200; f++) {
      lines.push(String(f));
      for (const b of sk.bones) {
        if (b.name === 'root') lines.push(`root 0 17 0 ${[0, 1, 2].map(() => (rnd() * 360 - 180).toFixed(3)).join(' ')}`);
        else if (b.dof.length) lines.push(`${b.name} ${b.dof.map(() => (rnd() * 300 - 150).toFixed(3)).join(' ')}`);
      }
    }
    writeFileSync(join(dir, '07_99.amc'), lines.join('\n') + '\n');
    expect(await main(['--asf', dataPath('cmu/asf/07.asf'), '--amc', join(dir, '07_99.amc'), '--json', join(dir, 'c.json'), '--quiet'])).toBe(0);
    const r = JSON.parse(readFileSync(join(dir, 'c.json'), 'utf8'));
    expect(angleOfDistance(r.medianD)).toBeGreaterThan(60);
    expect(r.thetaHalfAuto).toBe(true);
    expect(r.thetaHalf).toBe(45);
    expect(r.beta).toBeCloseTo(Math.LN2 / distanceOfAngle(45), 9);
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
