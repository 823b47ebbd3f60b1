/**
 * The table of docs/motion-graphs.md: analyzeMotion with the default thresholds on every real
 * AMC trial in the data folder (full frame rate; the analysis reads the plot at 60 fps), as
 * Markdown. Run: `npx tsx bench/graphTable.ts [--data DIR] [--gallery]` (--gallery adds the
 * synthetic motions).
 */
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { analyzeMotion, type MotionAnalysis } from '../src/graph/index';
import { SYNTH_MOTION_NAMES } from '../src/mocap/synth';
import { REAL_TRIALS, loadSynth, loadTrial, matricesInput } from './graphData';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const argv = process.argv.slice(2);
const dataArg = argv.indexOf('--data');
const DATA = dataArg >= 0 ? resolve(argv[dataArg + 1]!) : process.env.PP_DATA_DIR ? resolve(process.env.PP_DATA_DIR) : join(ROOT, '..', 'shared', 'data');

function descriptions(): Map<string, string> {
  const file = join(DATA, 'cmu', 'cmu-mocap-index.txt');
  const out = new Map<string, string>();
  if (!existsSync(file)) return out;
  for (const line of readFileSync(file, 'utf8').split('\n')) {
    const tab = line.indexOf('\t');
    if (tab > 0) out.set(line.slice(0, tab).trim(), line.slice(tab + 1).trim());
  }
  return out;
}

/** Labels with the share of the clip each covers (all motifs, overlapping allowed). */
function coverage(a: MotionAnalysis, frames: number): string {
  const cover = new Map<string, number>();
  for (const m of a.motifs) cover.set(m.label, (cover.get(m.label) ?? 0) + m.to - m.from + 1);
  return [...cover.entries()]
    .sort((x, y) => y[1] - x[1])
    .map(([l, c]) => `${l} ${Math.min(100, Math.round((100 * c) / frames))}%`)
    .join(', ');
}

function graphSummary(a: MotionAnalysis): string {
  const g = a.graph;
  const pairs = g.nodes.filter((x) => x.mirrorOf).length / 2;
  const states = g.nodes.map((x) => x.name).join(' ');
  const paths = g.edges.map((e) => (e.reversible ? `${e.name}↔` : e.name)).join(' ');
  const short = (s: string, max: number) => (s.length > max ? s.slice(0, max - 1) + '…' : s);
  return `${g.nodes.length} / ${g.edges.length} / ${pairs} | ${short(states, 40) || '—'} | ${short(paths, 60) || '—'}`;
}

const rows: string[] = [];
rows.push('| trial | CMU description | frames | classification | period (s) | symmetric | motifs (share of frames) | states / paths / mirror pairs | states | paths |');
rows.push('|---|---|---:|---|---:|---:|---|---|---|---|');
if (!existsSync(join(DATA, 'cmu', 'amc'))) {
  process.stderr.write(`no CMU data at ${DATA}\n`);
  process.exit(1);
}
const desc = descriptions();
for (const trial of REAL_TRIALS) {
  if (!existsSync(join(DATA, 'cmu', 'amc', `${trial}.amc`))) continue;
  const m = loadTrial(DATA, trial);
  const a = analyzeMotion(matricesInput(m));
  const c = a.classification;
  rows.push(`| ${trial} | ${desc.get(trial) ?? '(unverified id)'} | ${m.n} | ${c.labels.join(', ') || '—'} | ${c.period_s ?? '—'} | ${c.symmetricFraction.toFixed(2)} | ${coverage(a, m.n)} | ${graphSummary(a)} |`);
}
if (argv.includes('--gallery')) {
  for (const name of SYNTH_MOTION_NAMES) {
    const m = loadSynth(name);
    const a = analyzeMotion(matricesInput(m));
    const c = a.classification;
    rows.push(`| synth: ${name} | ${m.synth.meta.motif} | ${m.n} | ${c.labels.join(', ') || '—'} | ${c.period_s ?? '—'} | ${c.symmetricFraction.toFixed(2)} | ${coverage(a, m.n)} | ${graphSummary(a)} |`);
  }
}
process.stdout.write(rows.join('\n') + '\n');
