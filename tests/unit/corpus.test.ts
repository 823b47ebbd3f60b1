/**
 * Corpus mode: every trial of the shared data (read in place through symbolic links in a temp
 * folder) plus corrupt files this test writes itself, analysed whole, in two shards run as two
 * processes at once and merged, resumed, and as CSV. The whole-corpus runs use --step 4 (every
 * fourth frame, 30 fps) so the suite stays quick; every trial and every code path is kept.
 */
import { spawn } from 'node:child_process';
import { mkdirSync, mkdtempSync, readdirSync, readFileSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { main } from '../../src/cli/analyze';
import { parseArgs } from '../../src/cli/args';
import { plannedTrials, runCorpus } from '../../src/cli/corpus';
import { amcMatchesAsf, findTrials, shardOf } from '../../src/cli/corpusFiles';
import { csvRow, CSV_COLUMNS, finishedFiles, mergeOutputs, readJsonl, type TrialRecord } from '../../src/cli/corpusOutput';
import { createProgress } from '../../src/cli/progress';
import { estimateFrames } from '../../src/cli/loadInput';
import { synthesize } from '../../src/mocap/synth';
import { dataPath, describeData, HAS_DATA, listData, PROJECT_ROOT } from '../dataDir';
import { captureStderr } from './captureStderr';

const tmp = (p: string) => mkdtempSync(join(tmpdir(), `pp-corpus-${p}-`));

const stderr = captureStderr();

describe('pairing, shards and outputs', () => {
  it('pairs an AMC with the ASF of its subject, its name, or its name plus a take number', () => {
    expect(amcMatchesAsf('/c/amc/35_01.amc', '/c/asf/35.asf')).toBe(true);
    expect(amcMatchesAsf('/c/amc/35_01.amc', '/c/asf/135.asf')).toBe(false);
    expect(amcMatchesAsf('/c/unverified-05_pirouette.amc', '/c/05.asf')).toBe(true);
    expect(amcMatchesAsf('/c/walk.amc', '/c/walk.asf')).toBe(true);
    expect(amcMatchesAsf('/c/charleston1.amc', '/c/charleston.asf')).toBe(true);
    expect(amcMatchesAsf('/c/charleston1.amc', '/c/charles.asf')).toBe(false);
    expect(amcMatchesAsf('/c/zombie.amc', '/c/backflip.asf')).toBe(false);
  });

  it('puts each file in one shard, always the same one, and spreads files over the shards', () => {
    const files = Array.from({ length: 400 }, (_, k) => `subjects/${k % 40}/${k}_01.amc`);
    for (const n of [1, 2, 3, 7]) {
      const counts = new Array(n).fill(0);
      for (const f of files) {
        const s = shardOf(f, n);
        expect(s).toBe(shardOf(f, n));
        expect(s).toBeGreaterThanOrEqual(0);
        expect(s).toBeLessThan(n);
        counts[s]++;
      }
      for (const c of counts) expect(c).toBeGreaterThan(400 / n / 2);
    }
  });

  it('--shard, --resume, --out and --merge are checked', () => {
    expect(parseArgs(['--corpus', 'd', '--out', 'r.jsonl', '--shard', '3/4']).shard).toEqual({ index: 3, count: 4 });
    expect(() => parseArgs(['--corpus', 'd', '--out', 'r.jsonl', '--shard', '4/4'])).toThrow(/--shard expects I\/N/);
    expect(() => parseArgs(['--corpus', 'd'])).toThrow(/needs --out/);
    expect(() => parseArgs(['--corpus', 'd', '--out', 'r.txt'])).toThrow(/\.jsonl or \.csv/);
    expect(() => parseArgs(['--corpus', 'd', '--out', 'r.csv', '--png', 'x.png'])).toThrow(/--png is for one file/);
    expect(() => parseArgs(['--bvh', 'a.bvh', '--resume'])).toThrow(/--resume belongs to --corpus/);
    expect(parseArgs(['--merge', 'a.jsonl', '--merge', 'dir', '--out', 'all.csv']).merge).toEqual(['a.jsonl', 'dir']);
  });

  it('writes one CSV line per trial with the header\'s columns, quoting what needs it', () => {
    const r: TrialRecord = {
      trial: '35_01', file: 'a "b", c/35_01.amc', frames: 100, fps: 120,
      classification: { labels: ['anti-phase-cycle', 'stillness'], period_s: 1.1 }, symmetricFraction: 0.25,
      motifs: [{ label: 'stillness', from: 1, to: 9, score: 0.876543 }, { label: 'anti-phase-cycle', from: 3, to: 99, period_s: 1.1 }],
      graph: { nodes: 2, edges: 2 }, timings: { parse_ms: 1, total_ms: 2 },
    };
    const line = csvRow(r);
    expect(line).not.toMatch(/\n/);
    expect(line.startsWith('35_01,"a ""b"", c/35_01.amc",100,120,anti-phase-cycle stillness,1.1,0.25,2,stillness 1-9@0.877; anti-phase-cycle 3-99,2,2,1,,,2,')).toBe(true);
    expect(csvRow({ trial: 'x', file: 'x.bvh', error: 'x.bvh:3: bad\nthing' })).toBe(`x,x.bvh${','.repeat(CSV_COLUMNS.length - 3)},x.bvh:3: bad thing`);
  });

  it('a progress bar on a terminal, one plain line per trial otherwise', () => {
    const plain: string[] = [];
    const p = createProgress(2, { write: (s) => plain.push(s) });
    p.tick('35_01', 1234);
    p.tick('99_01', 5, 'x.amc:3: bad');
    p.finish();
    expect(plain).toEqual(['[1/2] 35_01 ok 1.23 s\n', '[2/2] 99_01 error: x.amc:3: bad\n']);
    const tty: string[] = [];
    let t = 0;
    const bar = createProgress(4, { isTTY: true, columns: 60, write: (s) => tty.push(s) }, () => t);
    t = 1000;
    bar.tick('35_01', 1000);
    t = 2000;
    bar.tick('35_02', 1000, 'bad');
    bar.finish();
    // Each redraw returns to the line's start and clears it (ANSI erase-in-line), then draws.
    const redraw = '\r\x1b[K';
    expect(tty[0]!.startsWith(redraw) && tty[1]!.startsWith(redraw)).toBe(true);
    expect(tty[0]!.slice(redraw.length)).toMatch(/^\[#+\.+\] 1\/4 eta 0:03 35_01$/);
    expect(tty[1]!.slice(redraw.length)).toMatch(/^\[#+\.+\] 2\/4 1 error eta 0:02 35_02$/);
    expect(tty[1]!.split('#').length - 1).toBeGreaterThan(tty[0]!.split('#').length - 1);
    expect(tty[2]).toBe('\n');
  });
});

describe('frame estimates before parsing', () => {
  it('reads the BVH header and spaces out AMC frame lines', () => {
    const dir = tmp('estimate');
    const s = synthesize('walking', { duration: 12 }); // 1440 frames, ~1 MB: more than the probe
    writeFileSync(join(dir, 'w.amc'), s.amc);
    const est = estimateFrames(join(dir, 'w.amc'))!;
    expect(Math.abs(est - s.nFrames) / s.nFrames).toBeLessThan(0.02);
    const small = synthesize('walking', { duration: 1 });
    writeFileSync(join(dir, 's.amc'), small.amc);
    expect(estimateFrames(join(dir, 's.amc'))).toBe(small.nFrames);
    writeFileSync(join(dir, 'm.bvh'), 'HIERARCHY\nROOT Hips\n{\n}\nMOTION\nFrames: 1234\nFrame Time: 0.008333\n');
    expect(estimateFrames(join(dir, 'm.bvh'))).toBe(1234);
    expect(estimateFrames(join(dir, 'absent.amc'))).toBeNull();
  });
});

/** The real data linked into a fresh folder, plus corrupt files written here. */
function buildCorpus(): { dir: string; good: string[]; bad: Record<string, RegExp> } {
  const dir = tmp('data');
  const good: string[] = [];
  for (const kind of ['asf', 'amc', 'bvh']) {
    mkdirSync(join(dir, kind));
    for (const f of listData(`.${kind}`, 'cmu', kind)) {
      symlinkSync(dataPath('cmu', kind, f), join(dir, kind, f));
      if (kind !== 'asf') good.push(`${kind}/${f}`);
    }
  }
  const synth = synthesize('walking', { duration: 2 });
  // A skeleton cut short, paired with a real motion (subject 97 by name).
  writeFileSync(join(dir, 'asf', '97.asf'), synth.asf.slice(0, 900));
  symlinkSync(dataPath('cmu', 'amc', '07_03.amc'), join(dir, 'amc', '97_01.amc'));
  // A motion with a NaN, and one cut in the middle of a line.
  writeFileSync(join(dir, 'asf', '96.asf'), synth.asf);
  writeFileSync(join(dir, 'amc', '96_01.amc'), synth.amc.replace(/^lfemur .*$/m, 'lfemur nan 0 0'));
  writeFileSync(join(dir, 'amc', '96_02.amc'), synth.amc.slice(0, Math.floor(synth.amc.length * 0.6)));
  // A motion whose subject has no skeleton, and a binary file named .bvh.
  writeFileSync(join(dir, 'amc', '98_01.amc'), ':FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\n');
  writeFileSync(join(dir, 'bvh', 'zz_binary.bvh'), Buffer.from([0, 159, 146, 150, 0, 1, 2, 3]));
  const bad = {
    'amc/97_01.amc': /97\.asf:\d+: .*truncated/,
    'amc/96_01.amc': /96_01\.amc:30: bone "lfemur": "nan" is not a finite number/,
    'amc/96_02.amc': /96_02\.amc:\d+: /,
    'amc/98_01.amc': /no skeleton .*98\.asf/,
    'bvh/zz_binary.bvh': /zz_binary\.bvh:1: binary data/,
  };
  return { dir, good, bad };
}

/** Records without timings, as sorted JSON lines: what must not depend on how the run was split. */
function comparable(records: TrialRecord[]): string[] {
  return records.map(({ timings: _t, ...rest }) => JSON.stringify(rest)).sort();
}

function runProcess(args: string[]): Promise<{ code: number | null; stderr: string }> {
  return new Promise((resolve, reject) => {
    const p = spawn(process.execPath, ['--import', 'tsx', join(PROJECT_ROOT, 'src/cli/analyze.ts'), ...args], { cwd: PROJECT_ROOT });
    let err = '';
    p.stderr.on('data', (d) => { err += String(d); });
    p.on('error', reject);
    p.on('exit', (code) => resolve({ code, stderr: err }));
  });
}

describeData('a corpus of every trial in the shared data, with corrupt files mixed in', () => {
  let corpus: ReturnType<typeof buildCorpus>;
  let out: string;
  let whole: TrialRecord[];
  beforeAll(async () => {
    if (!HAS_DATA) return;
    corpus = buildCorpus();
    out = tmp('out');
    const summary = await runCorpus(parseArgs(['--corpus', corpus.dir, '--out', join(out, 'all.jsonl'), '--step', '4', '--jobs', '2']), null);
    expect(summary.errors).toBe(Object.keys(corpus.bad).length);
    whole = readJsonl(join(out, 'all.jsonl'));
  }, 120_000);

  it('finds every AMC/ASF pair and BVH file: each trial is one line, no good trial is lost', () => {
    expect(corpus.good.length).toBeGreaterThanOrEqual(40);
    expect(findTrials(corpus.dir).map((t) => t.file).sort()).toEqual([...corpus.good, ...Object.keys(corpus.bad)].sort());
    expect(whole.map((r) => r.file).sort()).toEqual([...corpus.good, ...Object.keys(corpus.bad)].sort());
    const lines = readFileSync(join(out, 'all.jsonl'), 'utf8').split('\n');
    expect(lines.pop()).toBe('');
    expect(lines).toHaveLength(whole.length);
    for (const r of whole.filter((x) => corpus.good.includes(x.file))) {
      expect(r.error, r.file).toBeUndefined();
      expect(Object.keys(r)).toEqual(['trial', 'file', 'frames', 'fps', 'classification', 'motifs', 'symmetricFraction', 'graph', 'timings']);
      expect(r.frames).toBeGreaterThan(30);
      expect(r.fps).toBe(30); // 120 fps at --step 4
      expect(Array.isArray(r.classification!.labels)).toBe(true);
      expect(r.symmetricFraction).toBeGreaterThanOrEqual(0);
      expect(r.symmetricFraction).toBeLessThanOrEqual(1);
      // Paths join states: a graph with a path has a state (the counts are checked against the one-file CLI below).
      if (r.graph!.edges > 0) expect(r.graph!.nodes, r.file).toBeGreaterThan(0);
      for (const m of r.motifs!) expect(m.to).toBeGreaterThanOrEqual(m.from);
      expect(r.timings!.total_ms).toBeGreaterThan(0);
    }
    expect(whole.find((r) => r.file === 'amc/35_01.amc')).toBeUndefined();
    expect(whole.find((r) => r.file === 'amc/07_03.amc')!.trial).toBe('07_03');
    expect(whole.find((r) => r.file === 'bvh/16_15.daz.bvh')!.trial).toBe('16_15');
    // The corrupt files: one error line each, naming the file (and line) and the problem.
    for (const [file, problem] of Object.entries(corpus.bad)) {
      const r = whole.find((x) => x.file === file)!;
      expect(Object.keys(r)).toEqual(['trial', 'file', 'error']);
      expect(r.error).toMatch(problem);
    }
  });

  it('agrees with the one-file CLI on a trial', async () => {
    const dir = tmp('one');
    expect(await main(['--asf', dataPath('cmu/asf/07.asf'), '--amc', dataPath('cmu/amc/07_03.amc'), '--step', '4', '--json', join(dir, 'r.json'), '--quiet'])).toBe(0);
    const one = JSON.parse(readFileSync(join(dir, 'r.json'), 'utf8'));
    const line = whole.find((r) => r.file === 'amc/07_03.amc')!;
    expect(line.frames).toBe(one.framesUsed);
    expect(line.classification).toEqual(one.classification);
    expect(line.motifs).toEqual(one.motifs);
    expect(line.symmetricFraction).toBe(one.symmetricFraction);
    expect(line.graph).toEqual({ nodes: one.graph.nodes.length, edges: one.graph.edges.length });
  });

  it('two shards run as two processes at once, merged, give the same lines as the whole run', async () => {
    const s0 = join(out, 'shard-0.jsonl');
    const s1 = join(out, 'shard-1.jsonl');
    const common = ['--corpus', corpus.dir, '--step', '4', '--jobs', '1', '--quiet'];
    const [a, b] = await Promise.all([runProcess([...common, '--shard', '0/2', '--out', s0]), runProcess([...common, '--shard', '1/2', '--out', s1])]);
    expect(a.code, a.stderr).toBe(0);
    expect(b.code, b.stderr).toBe(0);
    const r0 = readJsonl(s0);
    const r1 = readJsonl(s1);
    expect(r0.length).toBeGreaterThan(0);
    expect(r1.length).toBeGreaterThan(0);
    expect(r0.filter((r) => r1.some((x) => x.file === r.file))).toEqual([]);
    for (const r of r0) expect(shardOf(r.file, 2)).toBe(0);
    expect(await main(['--merge', s0, '--merge', s1, '--out', join(out, 'merged.jsonl')])).toBe(0);
    const merged = readJsonl(join(out, 'merged.jsonl'));
    expect(merged.map((r) => r.file)).toEqual([...merged.map((r) => r.file)].sort());
    expect(comparable(merged)).toEqual(comparable(whole));
    // A folder of shard files merges the same, into a CSV as well.
    expect(await main(['--merge', out, '--out', join(out, 'merged.csv'), '--quiet'])).toBe(0);
    expect(readFileSync(join(out, 'merged.csv'), 'utf8').trim().split('\n')).toHaveLength(1 + whole.length);
  });

  it('--resume skips what is in the output, keeps a torn last line from breaking it, adds the rest', async () => {
    const partial = join(out, 'resume.jsonl');
    // All but the last five lines, and the start of the first of those as a line cut by a kill.
    const lines = readFileSync(join(out, 'all.jsonl'), 'utf8').trim().split('\n');
    const keep = lines.slice(0, -5);
    writeFileSync(partial, keep.join('\n') + '\n' + lines[lines.length - 5]!.slice(0, 40));
    const planned = plannedTrials(parseArgs(['--corpus', corpus.dir, '--out', partial, '--resume']));
    expect(planned.todo.map((t) => t.file).sort()).toEqual(lines.slice(-5).map((l) => (JSON.parse(l) as TrialRecord).file).sort());
    const s = await runCorpus(parseArgs(['--corpus', corpus.dir, '--out', partial, '--resume', '--step', '4', '--jobs', '2']), null);
    expect(s.skipped).toBe(keep.length);
    expect(s.analysed).toBe(5);
    const records = readJsonl(partial);
    expect(comparable(records)).toEqual(comparable(whole));
    // Nothing left to do: a second resume writes nothing.
    const again = await runCorpus(parseArgs(['--corpus', corpus.dir, '--out', partial, '--resume', '--step', '4']), null);
    expect(again.analysed).toBe(0);
    expect(readJsonl(partial)).toHaveLength(whole.length);
  });

  it('--out .csv writes a flat table with plain progress lines on a non-terminal, and resumes from it', async () => {
    const small = tmp('small');
    mkdirSync(join(small, 'sub'));
    for (const f of ['07.asf', '07_03.amc', '07_05.amc']) symlinkSync(dataPath('cmu', f.endsWith('.asf') ? 'asf' : 'amc', f), join(small, 'sub', f));
    writeFileSync(join(small, 'sub', 'broken.bvh'), 'HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 x\n');
    const csv = join(small, 'r.csv');
    expect(await main(['--corpus', small, '--out', csv, '--step', '4', '--jobs', '2'])).toBe(0);
    const rows = readFileSync(csv, 'utf8').trim().split('\n');
    expect(rows[0]).toBe(CSV_COLUMNS.join(','));
    expect(rows).toHaveLength(4);
    expect(rows.find((r) => r.startsWith('07_03,sub/07_03.amc,104,30,')), rows.join('\n')).toBeDefined();
    expect(rows.find((r) => r.startsWith('broken,sub/broken.bvh,'))).toMatch(/,"broken\.bvh:4: OFFSET: expected a number, got ""x"""$/);
    expect(stderr.filter((l) => /^\[\d\/3\] /.test(l))).toHaveLength(3);
    expect(stderr.join('')).toMatch(/3 trials in .*: 2 analysed, 1 errors, 0 already in/);
    expect(finishedFiles(csv)).toEqual(new Set(['sub/07_03.amc', 'sub/07_05.amc', 'sub/broken.bvh']));
    expect(await main(['--corpus', small, '--out', csv, '--resume', '--quiet'])).toBe(0);
    expect(readFileSync(csv, 'utf8').trim().split('\n')).toHaveLength(4);
    expect(readdirSync(small).sort()).toEqual(['r.csv', 'sub']);
    // mergeOutputs prefers a success to an error for the same file (a retried shard).
    const j1 = join(small, 'a.jsonl');
    const j2 = join(small, 'b.jsonl');
    writeFileSync(j1, JSON.stringify({ trial: 't', file: 'f.amc', error: 'worker stopped' }) + '\n');
    writeFileSync(j2, JSON.stringify({ trial: 't', file: 'f.amc', frames: 3 }) + '\n');
    expect(mergeOutputs([j1, j2], join(small, 'm.jsonl'))).toEqual({ trials: 1, errors: 0 });
    expect(readJsonl(join(small, 'm.jsonl'))).toEqual([{ trial: 't', file: 'f.amc', frames: 3 }]);
  });
});
