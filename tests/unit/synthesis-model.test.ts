/**
 * The synthesis model (docs/synthesis.md §2–4): paths read off the motion graph with their root
 * displacements, backward and mirrored variants, the largest strongly connected component, the
 * transition matrix P and the seeded walk on it. Ground truths: the graph's own spans and root
 * displacements (src/graph), the recording's root track, the definition of P, and counting.
 */
import { describe, expect, it } from 'vitest';
import { bodyState } from '../../src/mocap/state';
import {
  createSynthesisController, DEFAULT_MARKOV, MarkovWalk, seededRandom, steeringReport, transitionRow, type SynthesisModel,
} from '../../src/synthesis';
import { material } from './synthesis-fixtures';
import { describeData } from '../dataDir';

const DEG = Math.PI / 180;

/** Which kept paths each kept path can reach through the adjacency δ(m_i, n_j) (breadth first, from the paths' own from/to). */
function reachable(model: SynthesisModel, from: number): Set<number> {
  const seen = new Set<number>([from]);
  const queue = [from];
  while (queue.length) {
    const i = queue.shift()!;
    model.paths.forEach((p, j) => {
      if (p.from === model.paths[i]!.to && !seen.has(j)) { seen.add(j); queue.push(j); }
    });
  }
  return seen;
}

describe('paths of walking with turns', () => {
  const { clip, model } = material('walking-turns');
  const state = bodyState(clip);

  it('has one path per traversal of each edge and its mirror image, none pruned', () => {
    const spans = model.graph.edges.filter((e) => !e.inferred).reduce((s, e) => s + e.spans.length, 0);
    expect(spans).toBeGreaterThan(10);
    expect(model.paths.filter((p) => !p.mirrored && !p.still)).toHaveLength(spans);
    expect(model.paths.filter((p) => p.mirrored)).toHaveLength(model.paths.filter((p) => !p.mirrored).length);
    expect(model.pruned).toHaveLength(0);
  });

  it('Δx_j is the recorded root displacement in the path\'s own starting heading, as the graph measured it', () => {
    for (const p of model.paths.filter((q) => !q.mirrored && !q.still)) {
      const a = p.frames[0]!;
      const b = p.frames[p.frames.length - 1]!;
      const s = clip.metresPerUnit;
      const dx = (clip.rootPosition[3 * b]! - clip.rootPosition[3 * a]!) * s;
      const dz = (clip.rootPosition[3 * b + 2]! - clip.rootPosition[3 * a + 2]!) * s;
      const h = state.heading[a]!;
      // Turned by −h about +y into the start's body frame (x sideways, z forward).
      expect(p.move[0]).toBeCloseTo(Math.cos(h) * dx - Math.sin(h) * dz, 6);
      expect(p.move[1]).toBeCloseTo(Math.sin(h) * dx + Math.cos(h) * dz, 6);
      // The graph's own measure of the same traversal (src/graph), from its rows.
      const span = model.graph.edges.flatMap((e) => e.spans).find((sp) => sp.from === clip.frameNumbers[a] && sp.to === clip.frameNumbers[b]);
      expect(span?.move).toBeDefined();
      expect(Math.hypot(span!.move![0] - p.move[0], span!.move![1] - p.move[1])).toBeLessThan(0.03);
    }
  });

  it('mirrored paths have x → −x and the opposite turn, between the mirror states', () => {
    const states = new Map(model.states.map((s) => [s.id, s]));
    for (const p of model.paths.filter((q) => q.mirrored)) {
      const twin = model.paths.find((q) => !q.mirrored && q.frames[0] === p.frames[0] && q.frames.length === p.frames.length && q.backward === p.backward)!;
      expect(p.move[0]).toBeCloseTo(-twin.move[0], 9);
      expect(p.move[1]).toBeCloseTo(twin.move[1], 9);
      expect(p.turn).toBeCloseTo(-twin.turn, 9);
      expect(p.from).toBe(states.get(twin.from)!.mirror);
      expect(p.to).toBe(states.get(twin.to)!.mirror);
    }
  });

  it('offers straight steps and curves both ways, so the graph has choices (the programme turns 45° a step)', () => {
    const turns = model.paths.map((p) => p.turn / DEG);
    expect(Math.max(...turns)).toBeGreaterThan(35);
    expect(Math.min(...turns)).toBeLessThan(-35);
    expect(turns.some((t) => Math.abs(t) < 10)).toBe(true);
  });

  it('steers with no added turn', () => {
    const r = steeringReport(model, 0, 30);
    expect(r.canSteer).toBe(true);
    expect(r.message).toMatch(/^steers/);
  });
});

describe('backward paths and the largest strongly connected component', () => {
  it('a reversible edge (jumping jacks) gives each traversal played backward too', () => {
    const { model } = material('jumping-jacks');
    expect(model.graph.edges.some((e) => e.reversible)).toBe(true);
    const back = model.paths.filter((p) => p.backward);
    expect(back.length).toBeGreaterThan(0);
    for (const p of back) {
      const fwd = model.paths.find((q) => !q.backward && q.mirrored === p.mirrored && q.frames[0] === p.frames[p.frames.length - 1])!;
      expect(Array.from(p.frames).reverse()).toEqual(Array.from(fwd.frames));
      expect([p.from, p.to]).toEqual([fwd.to, fwd.from]);
    }
  });

  it('keeps a strongly connected set and prunes what the walk could not come back from (limping: its mirror cycle)', () => {
    for (const name of ['limping', 'side-kicks', 'walking-turns']) {
      const { model } = material(name);
      expect(model.paths.length).toBeGreaterThan(0);
      for (let i = 0; i < model.paths.length; i++) expect(reachable(model, i).size).toBe(model.paths.length);
      // Every pruned path, added back, would break strong connectivity: from it, or to it, some kept path fails.
      for (const p of model.pruned) {
        const all = { ...model, paths: [...model.paths, { ...p, index: model.paths.length }] };
        const fromIt = reachable(all, model.paths.length).size === all.paths.length;
        const toIt = model.paths.every((_, i) => reachable(all, i).has(model.paths.length));
        expect(fromIt && toIt).toBe(false);
      }
    }
    // The limp is never its own mirror: W of its cycle is a cycle of its own, left out.
    expect(material('limping').model.pruned.length).toBeGreaterThan(0);
  });
});

describe('the transition matrix P and the seeded walk', () => {
  const { model } = material('walking-turns');
  const options = { ...DEFAULT_MARKOV, maxTurnDeg: 0 };

  it('P_ij = E(j) δ(m_i, n_j) / Σ_k E(k) δ(m_i, n_k), E(j) = exp(−β_m |f(α_j) − f(t)|²), β_m = 1/ℓ²', () => {
    const pose = { x: 0.4, z: -0.2, heading: 0.7 };
    const target: [number, number] = [2, 1];
    // The first draw: every path may start, from where the figure stands.
    const row = transitionRow(model, null, { pose, mode: 'target', target }, options);
    const beta = 1 / (options.lengthScale_m ** 2);
    const E = model.paths.map((p) => {
      const c = Math.cos(pose.heading), s = Math.sin(pose.heading);
      const g = [c * p.move[0] + s * p.move[1], -s * p.move[0] + c * p.move[1]];
      return Math.exp(-beta * ((g[0]! - (target[0] - pose.x)) ** 2 + (g[1]! - (target[1] - pose.z)) ** 2));
    });
    const sum = E.reduce((a, b) => a + b, 0);
    row.paths.forEach((j, k) => expect(row.p[k]).toBeCloseTo(E[j]! / sum, 9));
    // A later row: only paths starting where the current one ends (δ), summing to 1.
    for (let i = 0; i < model.paths.length; i++) {
      const r = transitionRow(model, i, { pose, mode: 'target', target }, options);
      expect(Array.from(r.paths).every((j) => model.paths[j]!.from === model.paths[i]!.to)).toBe(true);
      expect(r.paths.length).toBe(model.paths.filter((p) => p.from === model.paths[i]!.to).length);
      expect(r.p.reduce((a, b) => a + b, 0)).toBeCloseTo(1, 12);
    }
  });

  it('the random walk (E = 1) chooses uniformly among the paths that may follow', () => {
    const r = transitionRow(model, 0, { pose: { x: 0, z: 0, heading: 0 }, mode: 'random', target: [5, 5] }, options);
    for (const p of r.p) expect(p).toBeCloseTo(1 / r.paths.length, 12);
  });

  it('over 10,000 steps the transition counts match P within 3σ (random walk and steering)', () => {
    for (const mode of ['random', 'target'] as const) {
      const walk = new MarkovWalk(model, seededRandom(7), options);
      walk.mode = mode;
      walk.reset({ x: 0, z: 0, heading: 0 });
      const expected = new Map<string, { n: number; mean: number; variance: number }>();
      let prev: number | null = null;
      for (let step = 0; step < 10000; step++) {
        // A target that moves about, so the rows differ from step to step.
        walk.target = [walk.pose.x + 3 * Math.sin(step / 50), walk.pose.z + 3 * Math.cos(step / 70)];
        const plan = walk.next();
        if (prev !== null) {
          plan.row.paths.forEach((j, k) => {
            const key = `${prev}→${j}`;
            const e = expected.get(key) ?? { n: 0, mean: 0, variance: 0 };
            const p = plan.row.p[k]!;
            e.mean += p;
            e.variance += p * (1 - p);
            if (j === plan.path) e.n++;
            expected.set(key, e);
          });
        }
        prev = plan.path;
      }
      // Per path j over all rows (its marginal frequency), and per pair i → j where it was likely
      // enough to count: with hundreds of pairs a few beyond 3σ are chance, none beyond 4.5σ.
      let tested = 0;
      let beyond = 0;
      const perPath = new Map<string, { n: number; mean: number; variance: number }>();
      for (const [key, e] of expected) {
        const j = key.split('→')[1]!;
        const t = perPath.get(j) ?? { n: 0, mean: 0, variance: 0 };
        t.n += e.n; t.mean += e.mean; t.variance += e.variance;
        perPath.set(j, t);
        if (e.mean < 5) continue;
        tested++;
        const z = Math.abs(e.n - e.mean) / Math.sqrt(e.variance);
        if (z > 3) beyond++;
        expect(z).toBeLessThan(4.5);
      }
      expect(beyond).toBeLessThanOrEqual(Math.max(1, Math.ceil(0.01 * tested)));
      for (const e of perPath.values()) {
        if (e.mean < 5) continue;
        tested++;
        expect(Math.abs(e.n - e.mean)).toBeLessThanOrEqual(3 * Math.sqrt(e.variance));
      }
      expect(tested).toBeGreaterThan(20);
    }
  });

  it('is seeded: the same seed walks the same way, another seed another way', () => {
    const trail = (seed: number) => {
      const c = createSynthesisController(model, { seed });
      c.setTarget(-2, 2);
      for (let k = 0; k < 600; k++) c.step();
      return Array.from(c.trail());
    };
    expect(trail(3)).toEqual(trail(3));
    expect(trail(3)).not.toEqual(trail(4));
  });

  it('bounds the added turn per transition and reports the total; 0 is the pure controller', () => {
    for (const maxTurnDeg of [0, 15]) {
      const c = createSynthesisController(model, { seed: 2, maxTurnDeg });
      c.setTarget(0, -3);
      for (let k = 0; k < 1200; k++) c.step();
      const turns = c.played().map((p) => p.turnDeg);
      for (const t of turns) expect(Math.abs(t)).toBeLessThanOrEqual(maxTurnDeg + 1e-9);
      expect(c.addedTurnDeg()).toBeCloseTo(turns.reduce((s, t) => s + Math.abs(t), 0), 9);
      if (maxTurnDeg === 0) expect(c.addedTurnDeg()).toBe(0);
      else expect(c.addedTurnDeg()).toBeGreaterThan(0);
    }
  });

  it('hold mode stays on still paths where the graph has them (side kicks: the stands between the kicks)', () => {
    const kicks = material('side-kicks').model;
    expect(kicks.paths.some((p) => p.still)).toBe(true);
    const stillShare = (mode: 'hold' | 'random') => {
      const c = createSynthesisController(kicks, { seed: 5, mode });
      let still = 0;
      for (let k = 0; k < 3600; k++) if (kicks.paths[c.step().path]!.still) still++;
      return still / 3600;
    };
    expect(stillShare('hold')).toBeGreaterThan(0.9);
    expect(stillShare('hold')).toBeGreaterThan(stillShare('random') + 0.2);
  });
});

describe('what cannot steer says so', () => {
  it('a straight synthetic walk with no added turn cannot turn round; with the default 15° it can', () => {
    const { model } = material('walking');
    const none = steeringReport(model, 0, 30);
    expect(none.canSteer).toBe(false);
    expect(none.message).toMatch(/^cannot steer at these settings.*allow a turn per path/);
    expect(steeringReport(model, 15, 30).canSteer).toBe(true);
  });

  it('standing still cannot move at all', () => {
    const { model } = material('still');
    const r = steeringReport(model, 15, 30);
    expect(r.canSteer).toBe(false);
    expect(r.message).toMatch(/^cannot (move|walk)/);
  });
});

describeData('real walking: steering needs the turn limit', () => {
  it('07_03 cannot turn round in 30 s on its own paths (each step curves the same way as its twin undoes), and can with 15°', () => {
    const { model } = material('07_03');
    expect(steeringReport(model, 0, 30).canSteer).toBe(false);
    expect(steeringReport(model, 15, 30).canSteer).toBe(true);
  });
});

describe('the controller a page panel drives', () => {
  const { model, clip } = material('walking-turns');

  it('plays frames by time, shows its path, P and the current row, the trail and a status line', () => {
    const c = createSynthesisController(model, { seed: 1, maxTurnDeg: 0 });
    expect(c.status().text).toBe('no target');
    c.setTarget(0.3, 3);
    expect(c.status().text).toBe('ready');
    c.advance(1);
    expect(c.frames).toBe(clip.fps);
    expect(c.trail().length).toBe(2 * c.frames);
    const now = c.currentPath()!;
    expect(now).not.toBeNull();
    const row = c.currentRow();
    expect(row.reduce((a, b) => a + b, 0)).toBeCloseTo(1, 12);
    row.forEach((p, j) => { if (p > 0) expect(model.paths[j]!.from).toBe(now.path.to); });
    const { n, P } = c.transitionMatrix();
    expect(n).toBe(model.paths.length);
    for (let i = 0; i < n; i++) expect(P.subarray(i * n, (i + 1) * n).reduce((a, b) => a + b, 0)).toBeCloseTo(1, 9);
    expect(c.status().text).toMatch(/^still walking \(distance \d+\.\d m\)$/);
    while (!c.status().reached && c.time_s < 30) c.advance(0.5);
    expect(c.status().text).toMatch(/^reached target in \d+\.\d s \(\d+ paths?\)$/);
    const [x, z] = [c.trail().at(-2)!, c.trail().at(-1)!];
    expect(Math.hypot(x - 0.3, z - 3)).toBeLessThan(1.5);
  });

  it('refuses a target that is not two finite numbers, and a length scale that is not positive', () => {
    const c = createSynthesisController(model);
    expect(() => c.setTarget(Number.NaN, 1)).toThrow(/finite/);
    expect(() => c.setLengthScale(0)).toThrow(/positive/);
  });
});
