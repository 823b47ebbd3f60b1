/**
 * `npm run synthesize` (docs/synthesis.md §7): a run on the synthesiser's walk with turns (its
 * ASF and AMC text written to a temporary folder), its JSON report with exactly the documented
 * fields (and its two extras), the AMC and BVH it writes read back by the project's parsers, and bad input refused
 * with exit code 2 and one line on stderr.
 */
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it, vi } from 'vitest';
import { main } from '../../src/cli/synthesize';
import { parseAsf } from '../../src/mocap/asf';
import { parseAmc } from '../../src/mocap/amc';
import { parseBvh } from '../../src/mocap/bvh';
import { clipFromAmc } from '../../src/mocap/clip';
import { synthesize } from '../../src/mocap/synth';
import { footSkate } from '../../src/synthesis';
import { captureStderr } from './captureStderr';

const dir = mkdtempSync(join(tmpdir(), 'pp-synthesize-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const synth = synthesize('walking-turns');
writeFileSync(join(dir, 'turns.asf'), synth.asf);
writeFileSync(join(dir, 'turns.amc'), synth.amc);

describe('npm run synthesize', () => {
  const stderr = captureStderr();

  it('drives to the target and reports exactly the documented fields, with AMC and BVH outputs', async () => {
    const out = vi.spyOn(process.stdout, 'write').mockImplementation(() => true);
    const code = await main([
      '--asf', join(dir, 'turns.asf'), '--amc', join(dir, 'turns.amc'), '--target', '0.5,3', '--seconds', '30', '--seed', '1',
      '--max-turn', '0', '--json', join(dir, 'run.json'), '--amc-out', join(dir, 'run.amc'), '--bvh-out', join(dir, 'run.bvh'),
    ]);
    const printed = out.mock.calls.map((c) => String(c[0])).join('');
    out.mockRestore();
    expect(code).toBe(0);
    expect(printed).toMatch(/^reached target in \d+\.\d s \(\d+ paths\); steers/);
    const r = JSON.parse(readFileSync(join(dir, 'run.json'), 'utf8')) as Record<string, unknown>;
    expect(Object.keys(r).sort()).toEqual([
      'addedTurnDeg', 'finalDistance_m', 'footSkate', 'maxTransitionJumpDeg', 'paths', 'playedFootSkate', 'pruned', 'reached',
      'skatingLeftOut', 'sourceFootSkate', 'sourceMaxJumpDeg', 'timeToTarget_s',
    ]);
    const paths = r.paths as Array<Record<string, unknown>>;
    expect(paths.length).toBeGreaterThan(1);
    for (const p of paths) {
      expect(Object.keys(p).sort()).toEqual(['backward', 'edge', 'frames', 'fromState', 'mirrored', 'toState']);
      expect(['A', 'A*']).toContain(p.fromState);
    }
    // Consecutive paths join: each starts in the state the last one ended in (δ(m_i, n_j) = 1).
    for (let k = 1; k < paths.length; k++) expect(paths[k]!.fromState).toBe(paths[k - 1]!.toState);
    expect(r.reached).toBe(true);
    expect(r.timeToTarget_s as number).toBeLessThanOrEqual(30);
    expect(r.addedTurnDeg).toBe(0);
    expect(r.pruned).toBe(0);
    expect(r.maxTransitionJumpDeg as number).toBeLessThanOrEqual(1.5 * (r.sourceMaxJumpDeg as number));
    // sourceFootSkate is the source clip's own: the whole recording as recorded, on its own floor.
    const source = clipFromAmc(parseAsf(synth.asf, 'turns.asf'), parseAmc(synth.amc, parseAsf(synth.asf, 'turns.asf'), 'turns.amc'));
    expect(r.sourceFootSkate).toBeCloseTo(footSkate(source), 12);
    expect(r.sourceFootSkate as number).toBeGreaterThan(0);
    expect(r.footSkate as number).toBeLessThanOrEqual(1.5 * (r.sourceFootSkate as number));
    expect(r.skatingLeftOut).toBe(0);
    // The written motion: the final root position, read back from the files, is where the report says.
    const sk = parseAsf(synth.asf, 'turns.asf');
    const amc = clipFromAmc(sk, parseAmc(readFileSync(join(dir, 'run.amc'), 'utf8'), sk, 'run.amc'));
    const bvh = parseBvh(readFileSync(join(dir, 'run.bvh'), 'utf8'), 'run.bvh').clip;
    for (const clip of [amc, bvh]) {
      const f = clip.nFrames - 1;
      const s = clip.metresPerUnit;
      const d = Math.hypot(clip.rootPosition[3 * f]! * s - 0.5, clip.rootPosition[3 * f + 2]! * s - 3);
      expect(d).toBeCloseTo(r.finalDistance_m as number, 4);
    }
    expect(amc.nFrames).toBe(bvh.nFrames);
  });

  it.each([
    [['--target', '1,1'], /no input/],
    [['--asf', 'a.asf', '--amc', 'b.amc'], /no target/],
    [['--bvh', 'x.bvh', '--target', 'north'], /--target expects X,Z/],
    [['--bvh', 'x.bvh', '--target', '1,1', '--beta-m', '-1'], /--beta-m expects a length scale/],
    [['--bvh', 'x.bvh', '--target', '1,1', '--max-turn', 'NaN'], /--max-turn expects degrees/],
    [['--bvh', 'x.bvh', '--target', '1,1', '--amc-out', 'y.amc'], /--amc-out needs an ASF/],
    [['--bvh', 'x.bvh', '--target', '1,1', '--bogus', '1'], /unknown option "--bogus"/],
  ])('refuses %j: exit code 2 and one line on stderr', async (argv, message) => {
    expect(await main(argv)).toBe(2);
    expect(stderr).toHaveLength(1);
    expect(stderr[0]!.trimEnd().split('\n')).toHaveLength(1);
    expect(stderr[0]).toMatch(message);
  });

  it('bad files: a missing one, and an AMC that is not motion, each get exit code 2 and one line', async () => {
    expect(await main(['--bvh', join(dir, 'absent.bvh'), '--target', '1,1'])).toBe(2);
    expect(stderr.join('')).toMatch(/^synthesize: absent\.bvh: cannot read/);
    stderr.length = 0;
    writeFileSync(join(dir, 'junk.amc'), ':FULLY-SPECIFIED\n:DEGREES\n1\nroot 1 2 three\n');
    expect(await main(['--asf', join(dir, 'turns.asf'), '--amc', join(dir, 'junk.amc'), '--target', '1,1'])).toBe(2);
    expect(stderr).toHaveLength(1);
    expect(stderr[0]).toMatch(/^synthesize: junk\.amc/);
  });
});
