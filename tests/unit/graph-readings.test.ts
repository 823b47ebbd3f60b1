/**
 * The thesis's reading of every annotated real segment (tests/fixtures/readings.json: chapter
 * 3.4's definitions applied to Fox et al.'s exercise annotation, the karate drills and the
 * walks) against the program's, analysed alone and on its frames of the whole trial: the
 * segment's label and the motion graph's shape. Skipped without the data folder. Trials are
 * read every second frame (60 fps, the rate the graph code reads at) with the WASM kernel.
 *
 * Segments the reading does not get right yet are listed with the reason (docs/readings.md,
 * "What is not read right"); their tests are expected to fail, so a reading that starts
 * getting one right shows up here and the list is shortened.
 */
import { readFileSync } from 'node:fs';
import { expect, it } from 'vitest';
import { loadTrial, type TrialMatrices } from '../../bench/graphData';
import { judgeSegment, loadReadings, readSegmentAlone, readTrial, type ReadingSegment, type SegmentResult } from '../../bench/readingsCheck';
import type { MotionReading } from '../../src/graph/index';
import { DATA_DIR, dataPath, describeData } from '../dataDir';

const fixture = loadReadings();
const key = (s: ReadingSegment) => `${s.trial} ${s.segment} ${s.from}`;

/** The label is not the thesis's on these (alone or in the trial), and why. */
const LABEL_NOT_YET: Record<string, string> = {
  '13_31 Twist 1': 'one slow twist each way, each coming back another way than it went (anti-diagonal at the turn 0.56 of the departure, a reversal needs 0.3); after the pass (frame 193, 14°) the subject lingers near front for 0.45 s (departing 10° while the way in departs 21°), so the mirror of the way in from A lies 32–79 rows past the pass against 12–51 before it: a cyan line only from 0.7 s out, whose extension meets the axis near frame 209, not at the pass',
  '13_31 ToeTouch1 985': 'the touch poses are no mirror pair (D* 40° between 1057 and 1285); the way up from the first touch mirrors the way up from the second in the same time direction (a parallel cyan line, 1102–1153 against 1330–1381, D* 12–16°: reflected path repetition, not reversed); the reversed mirror holds only 70–85 frames either side of 1165, and across the standing pose (1189, 18° off symmetric) D* rises with the departure (to 39°): no mirrored line from the axis',
  '13_31 Twist 1393': 'a 1.8 s fragment: one turn at A (frame 1497, 45° off symmetric), the pass at 1563 (11°), and the other side reached only to 29° when the jog starts; the mirror of the way down from A is found only in the last 0.1 s (1601–1605, D* 17–18.5°): no mirrored line',
  '13_31 Jog 1609': 'the knee lifts are not retraced (anti-diagonal 1.3 times the departure and more), and its three passes are a walker\'s: 13–15° off symmetric, D across them at most 20–24°, D* along them 11–16° (05_01\'s walk: 13.6–13.9°, 22–24°, 10–11°), no turn at A or A*; the subject slows to standing over the last 100 frames',
};

/** The graph lacks the thesis's shape on these (alone, and in the trial unless noted), and why. */
const SHAPE_NOT_YET: Record<string, string> = {
  '13_31 Twist 1': LABEL_NOT_YET['13_31 Twist 1']!,
  '13_31 ToeTouch1 985': LABEL_NOT_YET['13_31 ToeTouch1 985']!,
  '13_31 Twist 1393': LABEL_NOT_YET['13_31 Twist 1393']!,
  '13_31 Jog 1609': LABEL_NOT_YET['13_31 Jog 1609']!,
};

interface Judged { alone: SegmentResult; inTrial: SegmentResult }
const judged = new Map<string, Judged>();

/** Reads each trial once (whole, and every segment of it alone). */
function judge(seg: ReadingSegment): Judged {
  const k = key(seg);
  if (!judged.has(k)) {
    const m: TrialMatrices = loadTrial(DATA_DIR, seg.trial, 2);
    const whole: MotionReading = readTrial(m);
    for (const s of fixture.segments.filter((x) => x.trial === seg.trial)) {
      const shape = fixture.shapes[s.reading] ?? {};
      judged.set(key(s), { alone: judgeSegment(readSegmentAlone(m, s.from, s.to), s, shape), inTrial: judgeSegment(whole, s, shape) });
    }
  }
  return judged.get(k)!;
}

describeData('the thesis\'s readings of the annotated real segments', () => {
  it('the fixture\'s exercise ranges are the annotation\'s (MANIFEST.md, "Exercise segments")', () => {
    const manifest = readFileSync(dataPath('MANIFEST.md'), 'utf8');
    const rows = new Map<string, [string, number, number][]>();
    for (const line of manifest.split('\n')) {
      const m = /^\| (\d\d_\d\d) \| ((?:\w+ \d+-\d+ \([^)]*\);? ?)+)\|$/.exec(line.trim());
      if (!m) continue;
      rows.set(m[1]!, [...m[2]!.matchAll(/(\w+) (\d+)-(\d+)/g)].map((x) => [x[1]!, Number(x[2]), Number(x[3])]));
    }
    expect([...rows.keys()].sort()).toEqual(['13_30', '13_31', '14_14', '14_20']);
    for (const [trial, segs] of rows) {
      const mine = fixture.segments.filter((s) => s.trial === trial).map((s) => [s.from, s.to]);
      expect(mine).toEqual(segs.map(([, a, b]) => [a, b]));
    }
  });

  for (const seg of fixture.segments) {
    const k = key(seg);
    const name = `${seg.trial} ${seg.segment} (${seg.from}–${seg.to})`;
    const labelTest = k in LABEL_NOT_YET ? it.fails : it;
    labelTest(`${name} reads as ${seg.reading}, alone and in its trial`, () => {
      const { alone, inTrial } = judge(seg);
      expect(alone.found).toBe(seg.reading);
      expect(inTrial.found).toBe(seg.reading);
    });
    const shapeTest = k in SHAPE_NOT_YET ? it.fails : it;
    shapeTest(`${name}: the graph has the thesis's shape for ${seg.reading}`, () => {
      const { alone, inTrial } = judge(seg);
      expect(inTrial.shapeFailures).toEqual([]);
      expect(alone.shapeFailures).toEqual([]);
    });
  }

  // The figure `npm run readings` ends with; measured 87.7 % when this was written.
  it('frame-weighted agreement over all segments, alone and in their trials, stays at 86 % or more', () => {
    let agree = 0;
    let total = 0;
    for (const seg of fixture.segments) {
      const { alone, inTrial } = judge(seg);
      agree += alone.agreement * alone.frames + inTrial.agreement * inTrial.frames;
      total += alone.frames + inTrial.frames;
    }
    expect(agree / total).toBeGreaterThanOrEqual(0.86);
  });
});
