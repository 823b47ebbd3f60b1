/**
 * The sprite (docs/synthesis.md §10): a body-image recording of the synthetic performer — who
 * sways sideways while raising both arms, then one, and in a second recording also walks toward
 * and away from the camera — driven on its motion graph toward targets on the floor. The
 * performer's drawn poses are the truth: where the sprite stands must follow the drawn body axis
 * and the drawn feet frame by frame, and the controller must reach targets the recording itself
 * never went to; without depth motion it can only move along x, and says so.
 */
import { describe, expect, it } from 'vitest';
import { figureMask, performancePose, type Performance } from '../../src/camera/figure';
import { centredGrid, centroid, feetBelowCentroid, gridSpecFor, maskMoments } from '../../src/camera/grid';
import { bodyImageGraph } from '../../src/camera/graph';
import { loadMasksKernelNode } from '../../src/node/masksKernelNode';
import { buildSpriteModel, createSpriteController, defaultSpriteOptions, recordSpriteWalk, spriteRow, type SpriteTrack } from '../../src/synthesis';

const W = 320;
const H = 240;
const PERF: Performance = { width: W, height: H, fps: 30, emptyFrames: 8, symmetricFrames: 240, oneArmFrames: 120 };
const N = PERF.emptyFrames + PERF.symmetricFrames + PERF.oneArmFrames;

/** The performance recorded as the camera panel records it: centred grids, centroids, the feet's row under each. */
function recording(perf: Performance) {
  const spec = gridSpecFor(W, H, 96);
  const k = loadMasksKernelNode();
  k.configure(96);
  const cx = new Float64Array(N), cy = new Float64Array(N), foot = new Float64Array(N);
  for (let f = 0; f < N; f++) {
    const pose = performancePose(perf, f);
    const mask = pose ? figureMask(pose, W, H) : new Uint8Array(W * H);
    const grid = centredGrid(mask, W, H, spec).grid;
    k.setFrameGrid(f, grid);
    const c = centroid(maskMoments(mask, W, H));
    cx[f] = c.x; cy[f] = c.y;
    foot[f] = c.y + feetBelowCentroid(grid, spec);
  }
  const z = new Float32Array(N * N), zs = new Float32Array(N * N);
  k.tile({ i0: 0, i1: N, j0: 0, j1: N }, z, zs);
  const analysis = bodyImageGraph(z, zs, N, perf.fps);
  const track: SpriteTrack = { cx, cy, foot, fps: perf.fps, width: W };
  return { graph: analysis.graph, track, cell: spec.cell };
}

const rec = recording(PERF);

describe('a body-image recording drives a sprite', () => {
  const model = buildSpriteModel(rec.graph, rec.track);

  it('builds paths from the graph, leaves out those through frames with no body, and keeps one strongly connected component', () => {
    console.log(`[sprite] ${rec.graph.nodes.length} states, ${rec.graph.edges.length} edges: ${model.paths.length} paths kept, ${model.pruned} pruned, ${model.unseen} through frames with no body`);
    expect(model.paths.length).toBeGreaterThan(4);
    for (const p of model.paths) {
      expect(p.frames.every((f) => f >= PERF.emptyFrames)).toBe(true);
      for (const j of model.next[p.index]!) expect(model.paths[j]!.from).toBe(p.to);
      expect(model.next[p.index]!.length).toBeGreaterThan(0);
    }
    // Every path has its mirror image, displaced the other way.
    const key = (p: { span: [number, number]; backward: boolean }) => `${p.span[0]}-${p.span[1]}-${p.backward}`;
    const plain = new Map(model.paths.filter((p) => !p.mirrored).map((p) => [key(p), p]));
    let pairs = 0;
    for (const m of model.paths.filter((p) => p.mirrored)) {
      const p = plain.get(key(m));
      if (!p) continue;
      pairs++;
      expect(m.move[0]).toBeCloseTo(-p.move[0], 9);
      expect(m.move[1]).toBeCloseTo(p.move[1], 9);
    }
    expect(pairs).toBeGreaterThan(0);
  });

  it('moves the sprite by the drawn body axis: within a path, its x changes as the performer’s did', () => {
    const c = createSpriteController(model, { seed: 3 });
    c.setTarget(W);
    let worst = 0;
    let last: { path: number; x: number; axis: number } | null = null;
    for (let s = 0; s < 300; s++) {
      const f = c.step();
      const axis = performancePose(PERF, f.frame)!.x * (f.mirrored ? -1 : 1);
      if (last && last.path === f.path) worst = Math.max(worst, Math.abs((f.x - last.x) - (axis - last.axis)));
      last = { path: f.path, x: f.x, axis };
    }
    // The mask's centroid follows the axis to within the arms' sideways shift (one arm raised moves it a pixel or two).
    expect(worst).toBeLessThan(3);
  });

  it('reaches targets on either side, farther than the recording ever went, in at least 4 of 5 seeded runs', () => {
    let span = 0;
    for (let f = PERF.emptyFrames; f < N; f++) span = Math.max(span, Math.abs(rec.track.cx[f]! - rec.track.cx[PERF.emptyFrames]!));
    for (const target of [8 * span, -8 * span]) {
      let reached = 0;
      const times: string[] = [];
      for (let seed = 1; seed <= 5; seed++) {
        const c = createSpriteController(model, { seed });
        c.setTarget(target);
        const w = recordSpriteWalk(c, 30);
        if (w.status.reached) {
          reached++;
          // It ends where it arrived: within reach of the target.
          expect(Math.hypot(w.xz[w.xz.length - 2]! - target, w.xz[w.xz.length - 1]!)).toBeLessThanOrEqual(c.options.reach_px);
          expect(w.status.distance_px!).toBeLessThanOrEqual(c.options.reach_px);
        }
        times.push(w.status.text);
      }
      console.log(`[sprite] target ${target.toFixed(0)} px (the recording moved ≤ ${span.toFixed(0)} px): ${times.join('; ')}`);
      expect(reached, times.join('; ')).toBeGreaterThanOrEqual(4);
    }
  });

  it('steers where the random walk only wanders: P prefers the paths that move toward the target', () => {
    const row = spriteRow(model, null, [0, 0], [200, 0], defaultSpriteOptions(rec.track));
    let towards = 0;
    row.paths.forEach((j, k) => { if (model.paths[j]!.move[0] > 0) towards += row.p[k]!; });
    expect(towards).toBeGreaterThan(0.9);
    let random = 0;
    for (let seed = 1; seed <= 5; seed++) {
      const c = createSpriteController(model, { seed, mode: 'random' });
      c.setTarget(200);
      random += recordSpriteWalk(c, 30).status.reached ? 1 : 0;
    }
    expect(random).toBeLessThan(5);
  });

  it('refuses a graph of another recording and a bad target', () => {
    const cut = (v: ArrayLike<number>) => Array.from(v).slice(0, 20);
    const short: SpriteTrack = { ...rec.track, cx: cut(rec.track.cx), cy: cut(rec.track.cy), foot: cut(rec.track.foot!) };
    expect(() => buildSpriteModel(rec.graph, short)).toThrow(/not in the recording/);
    expect(() => createSpriteController(model).setTarget(NaN)).toThrow(/finite/);
  });

  it('never moves in depth (the performer stays at one distance), so it can only be driven along x, and says so', () => {
    // The feet's row changes only by the grid's rounding, less than the reach.
    expect(model.depthSpan_px).toBeLessThan(defaultSpriteOptions(rec.track).reach_px);
    expect(model.depth).toBe(false);
    expect(() => createSpriteController(model).setTarget(50, 40)).toThrow(/only move along x/);
    const c = createSpriteController(model, { seed: 1 });
    c.setTarget(50, 0);
    expect(c.target).toEqual([50, 0]);
  });
});

describe('a recording whose performer also walks toward and away from the camera', () => {
  const DEPTH: Performance = { ...PERF, depth: 0.08 };
  const deep = recording(DEPTH);
  const model = buildSpriteModel(deep.graph, deep.track);
  const feetRow = (f: number) => { const p = performancePose(DEPTH, f)!; return p.top + p.height; };

  it('reads its depth off the feet: within a path, z rises as the drawn feet go up the picture', () => {
    console.log(`[sprite depth] ${deep.graph.nodes.length} states: ${model.paths.length} paths kept, depth span ${model.depthSpan_px.toFixed(0)} px`);
    expect(model.depth).toBe(true);
    const c = createSpriteController(model, { seed: 2 });
    let worst = 0;
    let last: { path: number; z: number; row: number } | null = null;
    for (let s = 0; s < 300; s++) {
      const f = c.step();
      const row = feetRow(f.frame);
      if (last && last.path === f.path) worst = Math.max(worst, Math.abs((f.z - last.z) + (row - last.row)));
      last = { path: f.path, z: f.z, row };
    }
    // To within the grid's cell (the feet's row is read off the centred grid) and the centroid's rounding.
    expect(worst).toBeLessThanOrEqual(deep.cell + 1);
  });

  it('reaches targets off the x axis, nearer and farther than the recording went, in at least 4 of 5 seeded runs', () => {
    const span = model.depthSpan_px;
    for (const target of [[W / 2, 2 * span], [-W / 2, -2 * span], [0, 3 * span]] as const) {
      let reached = 0;
      const texts: string[] = [];
      for (let seed = 1; seed <= 5; seed++) {
        const c = createSpriteController(model, { seed });
        c.setTarget(target[0], target[1]);
        const w = recordSpriteWalk(c, 30);
        if (w.status.reached) {
          reached++;
          const n = w.xz.length;
          expect(Math.hypot(w.xz[n - 2]! - target[0], w.xz[n - 1]! - target[1])).toBeLessThanOrEqual(c.options.reach_px);
        }
        texts.push(w.status.text);
      }
      console.log(`[sprite depth] target (${target[0].toFixed(0)}, ${target[1].toFixed(0)}) px: ${texts.join('; ')}`);
      expect(reached, texts.join('; ')).toBeGreaterThanOrEqual(4);
    }
  });
});
