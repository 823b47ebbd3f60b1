/**
 * The page's graph job against the graph worker's host, in this thread: a clip's D and D*
 * stream in bands of the upper triangle and come out as the same analysis the command line
 * reads off the full matrices; matrices already in hand (a camera's) are analysed without
 * touching the clip's session.
 */
import { beforeAll, expect, it } from 'vitest';
import type { PageClip } from '../../src/app/clipData';
import { analysisStep, frameBase, type GraphJobUpdate, type GraphResult } from '../../src/app/graphJob';
import { analyzeMotion, DEFAULT_THRESHOLDS, type GraphThresholds, type MotionInput } from '../../src/graph/index';
import { analysisInput } from '../../src/graph/input';
import type { GraphRequest } from '../../src/graph/messages';
import { isAbortError } from '../../src/lib/workerClient';
import { distanceMatrices } from '../../src/node/kernelNode';
import { fillLowerFromUpper } from '../../src/similarity/symmetric';
import { describeData } from '../dataDir';
import { inThreadGraphJob, loadPageClip } from './app-fixtures';

/** The analysis as the command line makes it: full matrices at the analysis step, lower triangle mirrored from the upper. */
function expectedAnalysis(clip: PageClip, thresholds: Partial<GraphThresholds>) {
  const step = analysisStep(clip.nFrames, clip.fps);
  const m = distanceMatrices(clip.state, { i0: 0, i1: clip.nFrames, j0: 0, j1: clip.nFrames, step });
  fillLowerFromUpper(m.D, m.rows);
  fillLowerFromUpper(m.Dstar, m.rows);
  const input = analysisInput({ D: m.D, Dstar: m.Dstar, n: m.rows, fps: clip.fps / step }, { frameOffset: frameBase(clip), frameStep: step }, { ...clip.state, step });
  return analyzeMotion(input, thresholds);
}

function setUp() {
  const updates: GraphJobUpdate[] = [];
  const { job, workers, tileCount } = inThreadGraphJob((u) => updates.push(u));
  /** The first update of `kind` (or an error) from update number `seen` on (default: the ones still to come). */
  const next = (kind: GraphJobUpdate['kind'], seen = updates.length) => new Promise<GraphJobUpdate>((resolve) => {
    const poll = () => {
      const u = updates.slice(seen).find((x) => x.kind === kind || x.kind === 'error');
      if (u) resolve(u); else setTimeout(poll, 1);
    };
    poll();
  });
  return { job, workers, updates, next, tileCount };
}

describeData('the graph job (graph worker in this thread, CMU walks)', () => {
  let clip: PageClip;
  beforeAll(() => { clip = loadPageClip('07_03', '07'); });

  it('streams a clip in bands and reads the same motion graph as the command line', async () => {
    // 01_01: 2751 frames at 120 fps, 1376 rows, more than one band.
    const long = loadPageClip('01_01', '01');
    const { job, workers, next } = setUp();
    job.run(long);
    const u = await next('done');
    expect(u.kind).toBe('done');
    const r = (u as { result: GraphResult }).result;
    const step = analysisStep(long.nFrames, long.fps);
    expect(r.step).toBe(step);
    expect(r.n).toBe(Math.ceil(long.nFrames / step));
    expect(workers[0]!.received.filter((m) => m.type === 'band').length).toBeGreaterThan(1);
    expect(r.analysis).toEqual(expectedAnalysis(long, DEFAULT_THRESHOLDS));
    expect(r.analysis.graph.nodes.length).toBeGreaterThan(0);
    // The worker got the root track at the rows (rowTracks), so traversals carry displacements.
    const begin = workers[0]!.received.find((m) => m.type === 'begin') as Extract<GraphRequest, { type: 'begin' }>;
    expect(begin.rootXZ.length).toBe(2 * r.n);
    expect(begin.heading[1]).toBe(long.state.heading[step]);
    expect(begin.frameOffset).toBe(long.clip.frameNumbers[0]);
    // Shown again: from the cache, no work.
    expect(job.cached(long)?.cached).toBe(true);
    job.dispose();
  });

  it('new thresholds re-run the analysis on the matrices the worker holds, without reading D again', async () => {
    const { job, next, tileCount } = setUp();
    job.run(clip);
    await next('done');
    const read = tileCount();
    const t = { ...DEFAULT_THRESHOLDS, thetaHalf: DEFAULT_THRESHOLDS.thetaHalf * 1.5 };
    job.setThresholds(t);
    const u = await next('done');
    expect(tileCount()).toBe(read);
    const r = (u as { result: GraphResult }).result;
    expect(r.readMs).toBe(0);
    expect(r.thresholds).toEqual(t);
    expect(r.analysis).toEqual(expectedAnalysis(clip, t));
    job.dispose();
  });

  it('analyses matrices in hand without touching the clip, and gives them back intact', async () => {
    const { job, next } = setUp();
    job.run(clip);
    await next('done');
    // Another recording's matrices, e.g. a camera's: every other frame of the same walk.
    const m = distanceMatrices(clip.state, { i0: 0, i1: clip.nFrames, j0: 0, j1: clip.nFrames, step: 3 });
    const input: MotionInput = analysisInput({ D: m.D, Dstar: m.Dstar, n: m.rows, fps: clip.fps / 3 }, { frameOffset: 1, frameStep: 3 });
    const thresholds = { thetaHalf: DEFAULT_THRESHOLDS.thetaHalf * 1.2 };
    const a = await job.analyse(input, thresholds);
    expect(a).toEqual(analyzeMotion(input, thresholds));
    expect(input.D.length).toBe(m.rows * m.rows); // copied to the worker, not transferred away
    // The clip's session is intact: its matrices still serve new thresholds.
    expect(job.clip).toBe(clip);
    job.setThresholds({ ...DEFAULT_THRESHOLDS, thetaS: DEFAULT_THRESHOLDS.thetaS * 1.1 });
    const u = await next('done');
    expect(u.kind).toBe('done');
    job.dispose();
  });

  it('rejects with an AbortError when aborted, before or while the worker analyses', async () => {
    const { job } = setUp();
    const m = distanceMatrices(clip.state, { i0: 0, i1: clip.nFrames, j0: 0, j1: clip.nFrames, step: 4 });
    const input = analysisInput({ D: m.D, Dstar: m.Dstar, n: m.rows, fps: clip.fps / 4 }, { frameOffset: 1, frameStep: 4 });
    const before = new AbortController();
    before.abort();
    expect(isAbortError(await job.analyse(input, {}, before.signal).catch((e: unknown) => e))).toBe(true);
    const during = new AbortController();
    const p = job.analyse(input, {}, during.signal);
    during.abort();
    expect(isAbortError(await p.catch((e: unknown) => e))).toBe(true);
    // The job still answers afterwards.
    expect((await job.analyse(input, {})).graph.nodes.length).toBeGreaterThan(0);
    job.dispose();
  });

  it('a bad input fails with the analysis error; a crashed worker fails the clip with a named error', async () => {
    const { job, workers, updates, next } = setUp();
    const bad = { D: new Float32Array(4), Dstar: new Float32Array(4), n: 3, fps: 60 };
    await expect(job.analyse(bad, {})).rejects.toThrow(/n×n = 9 values/);
    const mark = updates.length;
    job.run(clip);
    await next('reading', mark);
    const crashed = updates.length;
    workers[0]!.crash('out of memory');
    const u = await next('error', crashed);
    expect(u).toMatchObject({ kind: 'error', clip, message: 'the graph worker failed: out of memory' });
    expect(job.clip).toBeNull();
    job.dispose();
  });
});
