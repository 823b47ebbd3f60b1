/**
 * The page's drive (docs/synthesis.md §9), in Node: the form's settings read or refused by name,
 * the recording in chunks the same motion as in one go, and a drive of the store's clip on its
 * graph result ending where the command line's code ends on the same clip, seed and settings,
 * the walk added as a clip of its own and its exports read back.
 */
import { describe, expect, it } from 'vitest';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { DriveJob, readDriveSettings, type DriveState } from '../../src/app/drive';
import type { GraphResult } from '../../src/app/graphJob';
import type { PageClip, ParsedClip } from '../../src/app/clipData';
import { createAppStore, showClipPatch } from '../../src/app/store';
import { runSynthesize } from '../../src/cli/synthesize';
import { ANALYSIS_FPS, analyzeMotion, DEFAULT_THRESHOLDS } from '../../src/graph/index';
import { analysisInput } from '../../src/graph/input';
import { parseAmc } from '../../src/mocap/amc';
import { parseAsf } from '../../src/mocap/asf';
import { parseBvh } from '../../src/mocap/bvh';
import { clipFromAmc } from '../../src/mocap/clip';
import { InputError } from '../../src/mocap/errors';
import { bodyState, selectFrames } from '../../src/mocap/state';
import { clipFromSynth, synthesize } from '../../src/mocap/synth';
import { distanceMatrices } from '../../src/node/kernelNode';
import { prepareClip } from '../../src/similarity/prepare';
import { buildSynthesisModel, createSynthesisController, recordingInChunks, recordSynthesis, synthesisSource } from '../../src/synthesis';

const fields = { x: '3', z: '0', lengthScale: '0.5', seed: '1', maxTurn: '15' };

describe('the drive form', () => {
  it('reads numbers in their ranges', () => {
    expect(readDriveSettings({ ...fields, x: ' -1.5 ', z: '2e0' }, false)).toEqual({
      target: [-1.5, 2], lengthScale_m: 0.5, seed: 1, maxTurnDeg: 15, random: false, seconds: 30,
    });
  });
  it.each([
    ['x', 'three', 'target x'], ['z', 'NaN', 'target z'], ['x', '', 'target x'], ['z', '1e9', 'target z'],
    ['lengthScale', '0', 'β_m'], ['seed', '1.5', 'seed'], ['maxTurn', '200', 'max turn'],
  ] as const)('refuses %s = "%s", naming the field', (k, v, label) => {
    let err: unknown;
    try { readDriveSettings({ ...fields, [k]: v }, false); } catch (e) { err = e; }
    expect(err).toBeInstanceOf(InputError);
    expect((err as InputError).problem).toMatch(new RegExp(`^${label} expects .*, got "${v}"$`));
  });
});

const synth = synthesize('walking-turns');
const parsed = prepareClip(clipFromSynth(synth), 'synth', 'walking-turns', []);
const source: PageClip = { ...parsed, synth: { name: 'walking-turns', title: '', motif: '', reading: '', asf: synth.asf, amc: synth.amc }, id: 'clip1' };

/** The analysis the page's graph job makes of the clip (rows at the analysis rate, root track). */
function graphResult(clip: PageClip): GraphResult {
  const state = bodyState(clip.clip);
  const step = Math.max(1, Math.round(state.fps / ANALYSIS_FPS));
  const rows = selectFrames(state, 0, state.nFrames, step);
  const m = distanceMatrices({ psi: Float32Array.from(rows.psi), twin: rows.twin, weights: rows.weights });
  const analysis = analyzeMotion(analysisInput({ D: m.D, Dstar: m.Dstar, n: rows.nFrames, fps: rows.fps },
    { frameOffset: clip.clip.frameNumbers[0]!, frameStep: step }, { rootXZ: state.rootXZ, heading: state.heading, step }));
  return { clip, analysis, thresholds: DEFAULT_THRESHOLDS, base: 1, step, n: rows.nFrames, readMs: 0, analyseMs: 0, cached: false };
}

describe('driving the store’s clip', () => {
  const result = graphResult(source);

  it('records in chunks the same motion as in one go', () => {
    const model = buildSynthesisModel(synthesisSource(source.clip), result.analysis.graph);
    const run = () => { const c = createSynthesisController(model, { seed: 3 }); c.reset([0, 0], 0, 3); c.setTarget(-1.8, -2.4); return c; };
    const whole = recordSynthesis(run(), { seconds: 20 });
    const steps = recordingInChunks(run(), { seconds: 20 }, 100);
    const yielded: number[] = [];
    let r = steps.next();
    while (!r.done) { yielded.push(r.value); r = steps.next(); }
    expect(yielded.length).toBeGreaterThan(1);
    expect(yielded.every((n, k) => n === 100 * (k + 1))).toBe(true);
    expect(r.value.clip.nFrames).toBe(whole.clip.nFrames);
    expect(r.value.clip.rotations).toEqual(whole.clip.rotations);
    expect(r.value.clip.rootPosition).toEqual(whole.clip.rootPosition);
  });

  it('waits for the graph, then walks to the target as the command line does, adding the walk as a clip', async () => {
    const store = createAppStore();
    store.set({ clips: [source], ...showClipPatch(store.state, source.id) });
    const added: ParsedClip[] = [];
    const states: DriveState[] = [];
    const job = new DriveJob(store, (p, show) => {
      added.push(p);
      const c: PageClip = { ...p, id: `clip${store.state.clips.length + 1}` };
      store.set({ clips: [...store.state.clips, c], ...(show ? showClipPatch(store.state, c.id) : {}) });
      return c;
    }, (s) => states.push(s));
    const settings = readDriveSettings({ ...fields, x: '-1.8', z: '-2.4' }, false);
    expect(await job.run(settings)).toBeNull();
    expect(job.state.text).toBe('Drive: the motion graph of walking-turns is not ready yet');
    store.set({ graph: { ...store.state.graph, phase: 'done', result } });
    expect(job.state.text).toBe('Drive: ready to walk walking-turns on its motion graph');
    const o = (await job.run(settings))!;
    expect(states.some((s) => s.phase === 'running' && /walking… \d+\.\d s/.test(s.text))).toBe(true);

    const dir = mkdtempSync(join(tmpdir(), 'pp-drive-'));
    try {
      writeFileSync(join(dir, 't.asf'), synth.asf);
      writeFileSync(join(dir, 't.amc'), synth.amc);
      const { report } = await runSynthesize({ asf: join(dir, 't.asf'), amc: join(dir, 't.amc'), target: [-1.8, -2.4], start: [0, 0], seconds: 30, seed: 1, betaM: 0.5, maxTurnDeg: 15 });
      expect(o.reached).toBe(report.reached);
      expect(Math.hypot(o.root[0] + 1.8, o.root[1] + 2.4)).toBeCloseTo(report.finalDistance_m, 9);
      expect(o.paths).toEqual(report.paths);
      expect(job.state.text).toBe(`reached target in ${report.timeToTarget_s!.toFixed(1)} s (${job.state.last!.recording.status.paths} paths)`);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
    // P at the end: each row a distribution over the paths that start where that row's path ends;
    // the marked row is the path played last.
    const { n: np, P, row } = o.transitions;
    expect(np).toBe(o.model.paths.length);
    expect(row).toBe(o.recording.played.at(-1)!.path.index);
    expect(P.subarray(row * np, row * np + np).some((p) => p > 0)).toBe(true);
    for (let i = 0; i < np; i++) {
      const nonzero = [...P.subarray(i * np, i * np + np)].flatMap((p, j) => (p > 0 ? [j] : []));
      expect(nonzero.every((j) => o.model.next[i]!.includes(j))).toBe(true);
      if (nonzero.length > 0) expect(P.subarray(i * np, i * np + np).reduce((a, b) => a + b, 0)).toBeCloseTo(1, 9);
    }
    expect(added.map((p) => p.name)).toEqual(['walking-turns → (-1.8, -2.4)']);
    expect(store.state.currentId).toBe(o.clip.id);
    // Its words stay while the walk is shown; another clip shown says whether it can be driven.
    expect(job.state.text).toMatch(/^reached target in/);
    const other: PageClip = { ...parsed, name: 'another', id: 'clip9' };
    store.set({ clips: [...store.state.clips, other], ...showClipPatch(store.state, other.id) });
    expect(job.state.text).toBe('Drive: the motion graph of another is not ready yet');
    expect(job.state.last).toBe(o);
    store.set(showClipPatch(store.state, o.clip.id));
    // Driving the walk's clip again drives its source.
    expect(job.sourceClip()).toBe(source);
    // The BVH export reads back to the walk's root track.
    const bvh = parseBvh(job.exportFile('bvh')!.text, 'drive.bvh').clip;
    const n = bvh.nFrames;
    expect(n).toBe(o.recording.clip.nFrames);
    expect(bvh.rootPosition[3 * (n - 1)]! * bvh.metresPerUnit).toBeCloseTo(o.root[0], 4);
    expect(bvh.rootPosition[3 * (n - 1) + 2]! * bvh.metresPerUnit).toBeCloseTo(o.root[1], 4);
    expect(JSON.parse(job.exportFile('paths-json')!.text).paths).toEqual(o.paths);
    expect(job.exportFile('amc')!.text).toMatch(/:FULLY-SPECIFIED/);
  });

  it('walks at random for the whole time; stopped before it walks, it adds nothing', async () => {
    const store = createAppStore();
    store.set({ clips: [source], ...showClipPatch(store.state, source.id), graph: { ...store.state.graph, phase: 'done', result } });
    const added: string[] = [];
    const job = new DriveJob(store, (p) => { added.push(p.name); return { ...p, id: `clip${added.length + 1}` }; });
    const random = readDriveSettings({ ...fields, seed: '4' }, true);
    const pending = job.run(random);
    job.stop();
    expect(await pending).toBeNull();
    expect(job.state.text).toBe('Drive: stopped (nothing walked yet)');
    expect(added).toEqual([]);
    const o = (await job.run(random))!;
    expect(added).toEqual(['walking-turns → random walk (seed 4)']);
    // No target: it walks the whole 30 s (to the frame), not stopping anywhere.
    expect(o.recording.clip.nFrames).toBe(Math.floor(30 * source.fps) + 1);
    expect(job.state.text).toBe(`random walk: 30.0 s (${o.recording.played.length} paths)`);
    expect(Math.hypot(...o.root)).toBeGreaterThan(0.5);
  });

  it('stopped while it walks, it keeps the walk so far: added as a clip, the same frames a full walk begins with, exportable', async () => {
    const store = createAppStore();
    store.set({ clips: [source], ...showClipPatch(store.state, source.id), graph: { ...store.state.graph, phase: 'done', result } });
    const added: ParsedClip[] = [];
    // Stop is pressed once the walk is under way (a few chunks in), as a user would.
    const job: DriveJob = new DriveJob(store, (p) => { added.push(p); return { ...p, id: `clip${added.length + 1}` }; }, (st) => {
      if (st.phase === 'running' && /walking… ([2-9]|\d\d)\.\d s/.test(st.text)) job.stop();
    });
    const random = readDriveSettings({ ...fields, seed: '4' }, true);
    const o = (await job.run(random))!;
    expect(job.state.phase).toBe('stopped');
    expect(job.state.text).toMatch(/^stopped after \d+\.\d s \(\d+ paths?\), random walk; the walk so far is added$/);
    const n = o.recording.clip.nFrames;
    expect(n).toBeGreaterThanOrEqual(2 * source.fps);
    expect(n).toBeLessThan(30 * source.fps);
    expect(added.map((p) => p.name)).toEqual(['walking-turns → random walk (seed 4) (stopped)']);
    // What it kept is what the whole walk played first.
    const model = buildSynthesisModel(synthesisSource(source.clip), result.analysis.graph);
    const c = createSynthesisController(model, { seed: 4, mode: 'random' });
    c.reset([0, 0], 0, 4);
    const whole = recordSynthesis(c, { seconds: 30, stopWhenReached: false });
    expect(o.recording.clip.rotations).toEqual(whole.clip.rotations.subarray(0, o.recording.clip.rotations.length));
    expect(parseBvh(job.exportFile('bvh')!.text, 'stopped.bvh').clip.nFrames).toBe(n);
  });

  it('an ASF/AMC clip keeps its ASF: the walk is written as AMC on it, and read back by the project’s parser its Ψ is the played frames’ to 1e-6', async () => {
    // The clip as the parse worker reads two files: the ASF's text kept with it.
    const sk = parseAsf(synth.asf, 'turns.asf');
    const read = prepareClip(clipFromAmc(sk, parseAmc(synth.amc, sk, 'turns.amc'), 'turns.amc'), 'amc', 'turns.amc', ['turns.asf', 'turns.amc']);
    const files: PageClip = { ...read, asf: { name: 'turns.asf', text: synth.asf }, id: 'clipA' };
    const store = createAppStore();
    store.set({ clips: [files], ...showClipPatch(store.state, files.id), graph: { ...store.state.graph, phase: 'done', result: graphResult(files) } });
    const added: ParsedClip[] = [];
    const job = new DriveJob(store, (p) => { added.push(p); return { ...p, id: `clip${added.length + 1}` }; });
    const o = (await job.run(readDriveSettings({ ...fields, x: '1.5', z: '2' }, false)))!;
    expect(o.reached).toBe(true);
    expect(job.canExport('amc')).toBe(true);
    expect(job.exportFile('asf')).toEqual({ name: 'turns.asf', mime: 'text/plain', text: synth.asf });
    const back = clipFromAmc(sk, parseAmc(job.exportFile('amc')!.text, sk, 'walk.amc'), 'walk');
    expect(back.nFrames).toBe(o.recording.clip.nFrames);
    const played = bodyState(o.recording.clip).psi;
    const again = bodyState(back).psi;
    let worst = 0;
    for (let k = 0; k < played.length; k++) worst = Math.max(worst, Math.abs(played[k]! - again[k]!));
    expect(worst).toBeLessThan(1e-6);
    // The walk's clip carries the skeleton too; a BVH source has none to write AMC on.
    expect(added[0]!.asf).toEqual(files.asf);
    const bvh = parseBvh(job.exportFile('bvh')!.text, 'walk.bvh').clip;
    const fromBvh: PageClip = { ...prepareClip(bvh, 'bvh', 'walk.bvh', ['walk.bvh']), id: 'clipB' };
    store.set({ clips: [files, fromBvh], ...showClipPatch(store.state, fromBvh.id), graph: { ...store.state.graph, phase: 'done', result: graphResult(fromBvh) } });
    const ob = await job.run(readDriveSettings({ ...fields, x: '1', z: '1' }, false));
    expect(ob).not.toBeNull();
    expect(job.canExport('amc')).toBe(false);
    expect(job.exportFile('amc')).toBeNull();
    expect(job.exportFile('bvh')).not.toBeNull();
  });
});
