/**
 * The page's state without a page: actions, loading (pairing across batches, failures that keep
 * loaded work), the graph controller on a real graph job (worker in this thread), and playback
 * of a span. Clips are real CMU trials read as the parse worker reads them.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { createActions } from '../../src/app/actions';
import type { PageClip } from '../../src/app/clipData';
import { GraphController, type GraphItem } from '../../src/app/graphController';
import { Loader, type ClipReader } from '../../src/app/loading';
import { startPlayback } from '../../src/app/playback';
import { createAppStore, currentClip, type AppStore } from '../../src/app/store';
import { motifsToCsv } from '../../src/graph/index';
import { InputError } from '../../src/mocap/errors';
import type { ParsedClip } from '../../src/mocap/parsedClip';
import { describeData } from '../dataDir';
import { inThreadGraphJob, loadPageClip, until } from './app-fixtures';

/** A file by name; an AMC's content starts as CMU's do (the loader checks it before pairing). */
const file = (name: string) => new File([name.endsWith('.amc') ? '#!OML:ASF\n:FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\n' : '…'], name);

/** Reads clips the parse worker would give for these names; `07_99.amc` fails at line 12. */
function reader(clips: Record<string, ParsedClip>, asked: string[] = []): ClipReader {
  return {
    async clip(req) {
      const name = req.type === 'amc' ? req.amc.name : req.type === 'bvh' ? req.file.name : req.name;
      asked.push(req.type === 'amc' ? `${req.asf.name}+${name}` : name);
      await new Promise((r) => setTimeout(r, 0));
      if (name === '07_99.amc') throw new InputError('07_99.amc', 12, 'expected 62 values, found 3');
      const c = clips[name];
      if (!c) throw new Error(`no clip ${name}`);
      return c;
    },
    async skeleton(f) {
      return { file: f.name, bones: 31 };
    },
  };
}

const parsed = ({ id: _id, ...rest }: PageClip): ParsedClip => rest;

describe('actions', () => {
  it('seek and step clamp to the clip and pause; failures show as file:line until dismissed', () => {
    const store = createAppStore();
    const actions = createActions(store);
    actions.seek(40);
    expect(store.state.cursor).toBe(0); // no clip: frame 0
    const loader = new Loader(store, actions, () => reader({}));
    loader.addClip({ ...stubClip(100), name: 'a.bvh' }, true);
    store.set({ playing: true });
    actions.seek(250.4);
    expect(store.state).toMatchObject({ cursor: 99, playing: false });
    actions.step(-150);
    expect(store.state.cursor).toBe(0);
    actions.seekEnd();
    expect(store.state.cursor).toBe(99);
    actions.report(new InputError('x.amc', 7, 'not a number'), 'fallback');
    actions.report(new Error('boom'), 'y.bvh');
    expect(store.state.errors.map((e) => `${e.file}:${e.line}: ${e.problem}`)).toEqual(['x.amc:7: not a number', 'y.bvh:0: boom']);
    actions.dismissError(store.state.errors[0]!.id);
    expect(store.state.errors.map((e) => e.file)).toEqual(['y.bvh']);
    actions.report(new InputError('z.asf', 3, 'no root'), 'fallback');
    actions.dismissAllErrors();
    expect(store.state.errors).toEqual([]);
  });
});

/** A clip of n frames with nothing in it but its length (for what only counts frames). */
function stubClip(n: number): ParsedClip {
  return {
    name: 'stub', files: [], origin: 'bvh', fps: 120, nFrames: n,
    clip: { frameNumbers: new Int32Array(n) } as unknown as ParsedClip['clip'],
    state: {} as ParsedClip['state'], positions: new Float32Array(0), speed: new Float32Array(n), notes: [],
  };
}

describeData('loading and the motion graph of real trials', () => {
  let walk: PageClip;
  let slow: PageClip;
  beforeAll(() => {
    walk = loadPageClip('07_03', '07');
    slow = loadPageClip('07_05', '07');
  });

  it('pairs an AMC with a skeleton opened later, reports a bad file and keeps what was loaded', async () => {
    const store = createAppStore();
    const actions = createActions(store);
    const asked: string[] = [];
    const loader = new Loader(store, actions, () => reader({ '07_03.amc': parsed(walk), '07_05.amc': parsed(slow) }, asked));
    await loader.openFiles([file('07_03.amc')]);
    expect(store.state.clips).toHaveLength(0);
    expect(store.state.notes.join(' ')).toMatch(/07_03\.amc needs its skeleton \(07\.asf\)/);
    await loader.openFiles([file('07.asf'), file('07_05.amc')]);
    expect(asked).toEqual(['07.asf+07_03.amc', '07.asf+07_05.amc']);
    expect(store.state.clips.map((c) => c.name)).toEqual(['07_03.amc', '07_05.amc']);
    // The first clip of the batch is shown, from frame 0, its plot on its way.
    expect(currentClip(store.state)?.name).toBe('07_03.amc');
    expect(store.state.plot.phase).toBe('computing');
    expect(store.state.reading).toBeNull();
    expect(store.state.loadStartedAt).not.toBeNull();
    await loader.openFiles([file('07_99.amc')]);
    expect(store.state.errors.map((e) => `${e.file}:${e.line}`)).toEqual(['07_99.amc:12']);
    expect(store.state.clips).toHaveLength(2);
    // Removing the shown clip shows the last one left.
    loader.removeClip(store.state.currentId!);
    expect(currentClip(store.state)?.name).toBe('07_05.amc');
  });

  it('reports an empty, binary or non-AMC file at once, not as waiting for its skeleton', async () => {
    const store = createAppStore();
    const actions = createActions(store);
    const asked: string[] = [];
    const loader = new Loader(store, actions, () => reader({ '07_03.amc': parsed(walk) }, asked));
    await loader.openFiles([
      new File([], 'empty.amc'),
      new File([new Uint8Array(Array.from({ length: 3000 }, (_, k) => (k * 37) % 256))], 'noise.amc'),
      new File(['Dear diary,\n\ntoday I walked.\n'], 'diary.amc'),
      file('07_03.amc'),
    ]);
    expect(store.state.errors.map((e) => `${e.file}:${e.line}: ${e.problem}`)).toEqual([
      'empty.amc:0: the file is empty',
      'noise.amc:1: binary data (NUL byte): not a text motion file',
      'diary.amc:1: "Dear" before any frame: not an AMC file?',
    ]);
    // Only the good one waits for its skeleton, and pairs when it comes.
    expect(store.state.notes).toEqual(['07_03.amc needs its skeleton (07.asf): open it too']);
    await loader.openFiles([file('07.asf')]);
    expect(asked).toEqual(['07.asf+07_03.amc']);
    expect(store.state.clips.map((c) => c.name)).toEqual(['07_03.amc']);
  });

  it('the graph controller reads the graph once the plot is ready, lights and plays what is pointed at, and keeps results per clip', async () => {
    const store = createAppStore();
    const actions = createActions(store);
    const loader = new Loader(store, actions, () => reader({}));
    const graph = new GraphController(store, (onUpdate) => inThreadGraphJob(onUpdate).job);
    const a = loader.addClip(parsed(walk), true);
    const b = loader.addClip(parsed(slow), false);
    store.set({ loadStartedAt: performance.now() - 5 });
    actions.plotReady(3);
    expect(store.state.plot).toMatchObject({ phase: 'ready', timing: { plotMs: 3 } });
    graph.plotReady();
    await until(() => store.state.graph.phase === 'done' || store.state.graph.phase === 'error');
    const g = store.state.graph;
    expect(g.phase).toBe('done');
    const r = g.result!;
    expect(r.clip.id).toBe(a.id);
    expect(g.timing).toMatchObject({ readMs: r.readMs, analyseMs: r.analyseMs });

    // A state's visits, lit as page frames [from, to): file frames less the base, ends inclusive.
    const node = r.analysis.graph.nodes.find((n) => n.dwell.length >= 2)!;
    expect(node).toBeDefined();
    const item: GraphItem = { kind: 'node', id: node.id, frames: node.frames, spans: node.dwell.map(([from, to]) => ({ from, to })) };
    graph.hover(item);
    expect(store.state.highlights).toEqual({ kind: 'state', spans: node.dwell.map(([from, to]) => ({ from: from - r.base, to: to - r.base + 1, backward: undefined })) });
    graph.hover(null);
    expect(store.state.highlights).toBeNull();

    // Clicks play one visit after another (a passing one is shown as a pose).
    const cursors: number[] = [];
    for (let k = 0; k <= node.dwell.length; k++) {
      graph.play(item);
      cursors.push(store.state.cursor);
      const [from, to] = node.dwell[k % node.dwell.length]!;
      expect(store.state.selection).toEqual({ from: from - r.base, to: to - r.base + 1 });
      if (to - from + 1 < 0.15 * walk.fps) expect(store.state).toMatchObject({ playing: false, playSpan: null, cursor: node.frames[k % node.dwell.length]! - r.base });
      else expect(store.state).toMatchObject({ playing: true, playSpan: { from: from - r.base, to: to - r.base + 1 }, cursor: from - r.base });
    }
    expect(cursors[node.dwell.length]).toBe(cursors[0]);

    // The motifs as the export buttons save them.
    const csv = graph.exportFile('motifs-csv', null, () => '')!;
    expect(csv).toEqual({ text: motifsToCsv(r.analysis.motifs), type: 'text/csv', name: '07_03_motifs.csv' });

    // Another clip: its graph waits for its plot; back again: the result at once, from the cache.
    actions.selectClip(b.id);
    expect(store.state.graph).toMatchObject({ phase: 'waiting', result: null });
    expect(store.state).toMatchObject({ highlights: null, playSpan: null, plot: { phase: 'computing' } });
    actions.selectClip(a.id);
    expect(store.state.graph.phase).toBe('done');
    expect(store.state.graph.result).toMatchObject({ cached: true, analysis: r.analysis });
    graph.job.dispose();
  });
});

describe('playback of a span', () => {
  it('stops at the span\'s last frame; moving away or pausing forgets the span', () => {
    const frames: FrameRequestCallback[] = [];
    const g = globalThis as { requestAnimationFrame?: (cb: FrameRequestCallback) => number };
    const saved = g.requestAnimationFrame;
    g.requestAnimationFrame = (cb) => frames.push(cb);
    try {
      const store: AppStore = createAppStore();
      const loader = new Loader(store, createActions(store), () => reader({}));
      loader.addClip(stubClip(600), true);
      startPlayback(store);
      store.set({ cursor: 100, playSpan: { from: 100, to: 160 }, playing: true });
      expect(frames).toHaveLength(1);
      store.set({ cursor: 140 });
      expect(store.state.playSpan).not.toBeNull();
      store.set({ cursor: 163 });
      expect(store.state).toMatchObject({ cursor: 159, playing: false, playSpan: null });
      store.set({ cursor: 300, playSpan: { from: 300, to: 400 }, playing: true });
      store.set({ cursor: 20 });
      expect(store.state).toMatchObject({ playSpan: null, playing: true, cursor: 20 });
      store.set({ playSpan: { from: 20, to: 80 } });
      store.set({ playing: false });
      expect(store.state.playSpan).toBeNull();
    } finally {
      g.requestAnimationFrame = saved;
    }
  });
});
