/**
 * `npm run readings`: the motif reading and the motion graph over every annotated real segment
 * (tests/fixtures/readings.json: the thesis's reading of each) and the synthetic gallery.
 * Each real segment is read twice: analysed alone, and on its frames of the whole trial. Prints
 * a Markdown table (trial, segment, expected, found, per-frame agreement, graph shape) and, as
 * its last line, `real-trial agreement: X %`: the share of agreeing frames over all annotated
 * real segments, both readings counted (frame-weighted).
 *
 * Run: `npm run readings [-- --data DIR]`; its tables are docs/readings.md §2.
 * Trials are read every second frame (60 fps, the rate the graph code reads at anyway).
 */
import { existsSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { readMotion } from '../src/graph/index';
import { SYNTH_MOTION_NAMES } from '../src/mocap/synth';
import { loadSynth, loadTrial, matricesInput, type TrialMatrices } from './graphData';
import { judgeGallery, judgeSegment, loadReadings, readSegmentAlone, readTrial } from './readingsCheck';

const argv = process.argv.slice(2);
const dataArg = argv.indexOf('--data');
const DATA = dataArg >= 0 ? resolve(argv[dataArg + 1]!) : process.env.PP_DATA_DIR ? resolve(process.env.PP_DATA_DIR) : resolve(import.meta.dirname, '..', '..', 'shared', 'data');
const STEP = 2;

const fixture = loadReadings();
const out: string[] = [];
const pct = (x: number) => `${(100 * x).toFixed(0)} %`;

let agreeFrames = 0;
let totalFrames = 0;
let aloneAgree = 0;
let trialAgree = 0;
let segFrames = 0;
let shapesOk = 0;
let shapesAll = 0;
if (!existsSync(join(DATA, 'cmu', 'amc'))) {
  process.stderr.write(`readings: no CMU data at ${DATA} (set PP_DATA_DIR or pass --data DIR); real trials skipped\n`);
} else {
  out.push('| trial | segment | frames | expected | found alone | agreement alone | graph alone | found in trial | agreement in trial | graph in trial |');
  out.push('|---|---|---:|---|---|---:|---|---|---:|---|');
  const trials = [...new Set(fixture.segments.map((s) => s.trial))];
  for (const trial of trials) {
    const m: TrialMatrices = loadTrial(DATA, trial, STEP);
    const whole = readTrial(m);
    for (const seg of fixture.segments.filter((s) => s.trial === trial)) {
      const shape = fixture.shapes[seg.reading] ?? {};
      const alone = judgeSegment(readSegmentAlone(m, seg.from, seg.to), seg, shape);
      const inTrial = judgeSegment(whole, seg, shape);
      const g = (fails: string[]) => (fails.length ? `✗ ${fails.join('; ')}` : '✓');
      out.push(`| ${trial} | ${seg.segment} | ${seg.from}–${seg.to} | ${seg.reading} | ${alone.found} (${pct(alone.foundShare)}) | ${pct(alone.agreement)} | ${g(alone.shapeFailures)} | ${inTrial.found} (${pct(inTrial.foundShare)}) | ${pct(inTrial.agreement)} | ${g(inTrial.shapeFailures)} |`);
      aloneAgree += alone.agreement * alone.frames;
      trialAgree += inTrial.agreement * inTrial.frames;
      segFrames += alone.frames;
      agreeFrames += alone.agreement * alone.frames + inTrial.agreement * inTrial.frames;
      totalFrames += alone.frames + inTrial.frames;
      shapesAll += 2;
      shapesOk += (alone.shapeFailures.length === 0 ? 1 : 0) + (inTrial.shapeFailures.length === 0 ? 1 : 0);
    }
  }
  out.push('');
}

out.push('| gallery motion | built as | classification | graph |');
out.push('|---|---|---|---|');
let galleryOk = 0;
for (const name of SYNTH_MOTION_NAMES) {
  const s = loadSynth(name, {}, STEP);
  const r = readMotion(matricesInput(s));
  const fails = judgeGallery(name, r, s.synth);
  if (fails.length === 0) galleryOk++;
  out.push(`| ${name} | ${s.synth.meta.motif} | ${r.classification.labels.join(', ') || '—'} | ${fails.length ? `✗ ${fails.join('; ')}` : '✓'} |`);
}
out.push('');
out.push(`gallery: ${galleryOk} / ${SYNTH_MOTION_NAMES.length} motions read as built (${pct(galleryOk / SYNTH_MOTION_NAMES.length)})`);
if (totalFrames > 0) {
  out.push(`real segments: agreement alone ${(100 * aloneAgree / segFrames).toFixed(1)} %, in the whole trial ${(100 * trialAgree / segFrames).toFixed(1)} %; graph shape ${shapesOk} / ${shapesAll}`);
  out.push(`real-trial agreement: ${(100 * agreeFrames / totalFrames).toFixed(1)} %`);
}
process.stdout.write(out.join('\n') + '\n');
