/**
 * The measurements behind the graph thresholds on real subjects (docs/readings.md,
 * "Measurements"): where real symmetric poses sit (D*_ii), what a pass through symmetry looks
 * like against a walker's mildest phase, how far a key state's returns drift, how closely a
 * path's traversals and its mirror's follow one route. All as angles (θ with d = 1 − cos(θ/2)).
 * Run: `npx tsx bench/readingsMeasure.ts [--data DIR]`. Trials are read every second frame.
 */
import { existsSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { traversalDistance } from '../src/graph/motionGraph';
import { angleOfDistance } from '../src/similarity/sensitivity';
import { loadTrial, type TrialMatrices } from './graphData';
import { cutRows, loadReadings, readSegmentAlone } from './readingsCheck';

const argv = process.argv.slice(2);
const dataArg = argv.indexOf('--data');
const DATA = dataArg >= 0 ? resolve(argv[dataArg + 1]!) : process.env.PP_DATA_DIR ? resolve(process.env.PP_DATA_DIR) : resolve(import.meta.dirname, '..', '..', 'shared', 'data');
if (!existsSync(join(DATA, 'cmu', 'amc'))) {
  process.stderr.write(`readingsMeasure: no CMU data at ${DATA}\n`);
  process.exit(1);
}
const ang = (d: number) => angleOfDistance(Math.max(0, d));
const q = (v: number[], p: number) => {
  const s = v.slice().sort((a, b) => a - b);
  return s.length ? s[Math.min(s.length - 1, Math.floor(p * (s.length - 1)))]! : NaN;
};
const f1 = (x: number) => (Number.isFinite(x) ? x.toFixed(1) : '—');
const range = (v: number[]) => (v.length ? `${f1(Math.min(...v))}–${f1(Math.max(...v))}` : '—');

const fixture = loadReadings();
const cache = new Map<string, TrialMatrices>();
const trial = (t: string) => {
  if (!cache.has(t)) cache.set(t, loadTrial(DATA, t, 2));
  return cache.get(t)!;
};
const rowsOf = (m: TrialMatrices, from: number, to: number) => [Math.max(0, Math.ceil((from - 1) / m.step)), Math.min(m.n, Math.floor((to - 1) / m.step) + 1)] as const;

/** Local minima of D*_ii over ±0.15 s: the passes nearest to symmetric. */
function passMinima(D: Float32Array, Dstar: Float32Array, n: number): number[] {
  const out: number[] = [];
  for (let i = 9; i < n - 9; i++) {
    let ok = true;
    for (let j = i - 9; j <= i + 9 && ok; j++) if (Dstar[j * n + j]! < Dstar[i * n + i]!) ok = false;
    if (ok) out.push(i);
  }
  return out;
}

/**
 * At a pass c: its asymmetry f (D*_cc), how far apart the two sides get (max D(c−k, c+k) over
 * the first quarter period, as a ratio of angles to f), and the best mirror on the way out
 * (min D*(c−k, c+k) before the departure peaks, as a ratio of distances to f).
 */
function passShape(D: Float32Array, Dstar: Float32Array, n: number, c: number, K: number) {
  const f = Dstar[c * n + c]!;
  let across = 0;
  let peak = 0;
  let seen = Infinity;
  let toPeak = Infinity;
  for (let k = 1; k <= K && c - k >= 0 && c + k < n; k++) {
    across = Math.max(across, D[(c - k) * n + c + k]!);
    seen = Math.min(seen, Dstar[(c - k) * n + c + k]!);
    const left = Math.max(D[(c - k) * n + c]!, D[c * n + c + k]!);
    if (left >= peak) { peak = left; toPeak = seen; }
  }
  return { f: ang(f), depth: ang(across) / Math.max(1e-6, ang(f)), mirror: toPeak / Math.max(1e-9, f) };
}

const out: string[] = [];
out.push('## D*_ii of real poses (degrees)');
out.push('');
out.push('| segments | frames | p10 | p50 | p90 | share ≤ 12° | share ≤ 15° | pass minima |');
out.push('|---|---:|---:|---:|---:|---:|---:|---|');
const groups: [string, (s: { segment: string; reading: string }) => boolean][] = [
  ['symmetric exercises (jumping jacks, squats, up-down, arm circles)', (s) => s.reading.startsWith('symmetric')],
  ['anti-palindromic exercises (twists, jog, knee raises, toe touches)', (s) => s.reading === 'anti-palindrome'],
  ['walking', (s) => s.segment.endsWith('Walk')],
  ['karate drills', (s) => s.reading === 'anti-phase-cycle' && !s.segment.endsWith('Walk')],
];
for (const [name, pick] of groups) {
  const self: number[] = [];
  const minima: number[] = [];
  for (const s of fixture.segments.filter(pick)) {
    const m = trial(s.trial);
    const [a, b] = rowsOf(m, s.from, s.to);
    const c = cutRows(m, a, b);
    for (let i = 0; i < c.n; i++) self.push(ang(c.Dstar[i * c.n + i]!));
    for (const i of passMinima(c.D, c.Dstar, c.n)) minima.push(ang(c.Dstar[i * c.n + i]!));
  }
  const share = (t: number) => `${Math.round((100 * self.filter((x) => x <= t).length) / self.length)} %`;
  out.push(`| ${name} | ${self.length * 2} | ${f1(q(self, 0.1))} | ${f1(q(self, 0.5))} | ${f1(q(self, 0.9))} | ${share(12)} | ${share(15)} | ${range(minima)} (median ${f1(q(minima, 0.5))}) |`);
}

out.push('');
out.push('## Passes through symmetry (mirrored turning points found) against a walker\'s nearest-to-symmetric phases');
out.push('');
out.push('depth: max D across the pass over a quarter period, as an angle, over the pass\'s own asymmetry; mirror: the best D* on the way out over D*_cc (distances).');
out.push('');
out.push('| segments | passes | D*_cc (°) | depth | mirror |');
out.push('|---|---:|---|---|---|');
const passRows = (name: string, items: { f: number; depth: number; mirror: number }[]) =>
  out.push(`| ${name} | ${items.length} | ${range(items.map((x) => x.f))} | ${range(items.map((x) => x.depth))} (median ${f1(q(items.map((x) => x.depth), 0.5))}) | ${items.length ? `${Math.min(...items.map((x) => x.mirror)).toFixed(2)}–${Math.max(...items.map((x) => x.mirror)).toFixed(2)}` : '—'} |`);
{
  const found: { f: number; depth: number; mirror: number }[] = [];
  for (const s of fixture.segments.filter((x) => x.reading === 'anti-palindrome')) {
    const m = trial(s.trial);
    const r = readSegmentAlone(m, s.from, s.to);
    const [a, b] = rowsOf(m, s.from, s.to);
    const c = cutRows(m, a, b);
    const period = (r.classification.period_s ?? 1) * m.fps;
    for (const p of r.turning.filter((x) => x.mirrored)) found.push(passShape(c.D, c.Dstar, c.n, Math.round((p.frame - (1 + a * m.step)) / m.step), Math.round(period / 4)));
  }
  passRows('anti-palindromic exercises, passes read', found);
  const walks: { f: number; depth: number; mirror: number }[] = [];
  for (const s of fixture.segments.filter((x) => x.segment.endsWith('Walk'))) {
    const m = trial(s.trial);
    const P = 1.1 * m.fps;
    for (const i of passMinima(m.D, m.Dstar, m.n)) walks.push(passShape(m.D, m.Dstar, m.n, i, Math.round(P / 4)));
  }
  passRows('walking, every local minimum of D*_ii', walks);
}

out.push('');
out.push('## Returns of one key state (turning points): distance to the nearest earlier turn of the same kind within 3 s (degrees)');
out.push('');
{
  const near: number[] = [];
  for (const s of fixture.segments.filter((x) => x.reading.endsWith('palindrome'))) {
    const m = trial(s.trial);
    const r = readSegmentAlone(m, s.from, s.to);
    const [a, b] = rowsOf(m, s.from, s.to);
    const c = cutRows(m, a, b);
    const tp = r.turning.map((p) => ({ row: Math.round((p.frame - (1 + a * m.step)) / m.step), mirrored: p.mirrored }));
    for (let x = 1; x < tp.length; x++) {
      let best = Infinity;
      for (let y = 0; y < x; y++) if (tp[y]!.mirrored === tp[x]!.mirrored && tp[x]!.row - tp[y]!.row < 3 * m.fps) best = Math.min(best, ang(c.D[tp[x]!.row * c.n + tp[y]!.row]!));
      if (Number.isFinite(best)) near.push(best);
    }
  }
  const hist = [[0, 6], [6, 9], [9, 12], [12, 20], [20, 180]].map(([lo, hi]) => `${lo}–${hi === 180 ? '' : hi}°: ${near.filter((x) => x >= lo! && x < hi!).length}`);
  out.push(`${near.length} returns; ${hist.join(', ')}. Median ${f1(q(near, 0.5))}°.`);
}

out.push('');
out.push('## Paths: traversals of one edge against its first, and mirrored pairs (degrees, mean along the best alignment)');
out.push('');
out.push('| segments | repeats (same way) | reversals (backward) | mirror pairs: D* | mirror pairs: D |');
out.push('|---|---|---|---|---|');
for (const [name, pick] of groups) {
  const same: number[] = [];
  const back: number[] = [];
  const mirD: number[] = [];
  const mirDs: number[] = [];
  for (const s of fixture.segments.filter(pick)) {
    const m = trial(s.trial);
    const r = readSegmentAlone(m, s.from, s.to);
    const [a, b] = rowsOf(m, s.from, s.to);
    const c = cutRows(m, a, b);
    const row = (f: number) => Math.min(c.n - 1, Math.max(0, Math.round((f - (1 + a * m.step)) / m.step)));
    for (const e of r.graph.edges) {
      const first = e.spans[0]!;
      const firstBack = first.backward;
      for (const sp of e.spans.slice(1)) {
        const d = ang(traversalDistance(c.D, c.n, row(first.from), row(first.to), row(sp.from), row(sp.to), sp.backward !== firstBack));
        (sp.backward !== firstBack ? back : same).push(d);
      }
      if (e.mirrorOf && e.id < e.mirrorOf) {
        const f = r.graph.edges.find((x) => x.id === e.mirrorOf)!.spans[0]!;
        mirDs.push(ang(traversalDistance(c.Dstar, c.n, row(first.from), row(first.to), row(f.from), row(f.to), f.backward !== firstBack)));
        mirD.push(ang(traversalDistance(c.D, c.n, row(first.from), row(first.to), row(f.from), row(f.to), f.backward !== firstBack)));
      }
    }
  }
  const cell = (v: number[]) => (v.length ? `${range(v)} (median ${f1(q(v, 0.5))}, ${v.length})` : '—');
  out.push(`| ${name} | ${cell(same)} | ${cell(back)} | ${cell(mirDs)} | ${cell(mirD)} |`);
}
process.stdout.write(out.join('\n') + '\n');
