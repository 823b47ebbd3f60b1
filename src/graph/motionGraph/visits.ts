/**
 * Key-state visits (docs/motion-graphs.md §6.1–6.2, §4.6): where the path dwells, turns back,
 * starts or ends, and, for cycles where nothing dwells or turns, an anchor phase and its
 * returns one period apart (and its mirror's half a period on).
 */
import type { Matrices } from '../signals';
import { DRIFT, RANK, departs, mirrorLike, sameSide } from './rules';
import type { CycleAnchor, GraphInput, Visit } from './types';

/**
 * The visits of the graph's states, in time order (§6.1: dwells, turning points, the clip's
 * ends and cycle anchors, one per 0.1 s by precedence; §6.2: a cycle's returns followed from
 * its anchor, the clip's ends dropped inside a repeating run; §4.6: a turn into a held pose and
 * the dwell it holds are one visit).
 */
export function keyStateVisits(g: GraphInput): Visit[] {
  const { m } = g;
  const { n } = m;
  let visits: Visit[] = [];
  const inStill = new Int32Array(n).fill(-1);
  g.still.forEach(([a, b], k) => { for (let i = a; i <= b; i++) inStill[i] = k; });
  const dwells = heldDwells(m, g.still, g.mergeFrames, g.clusterDist);
  for (const [a, b] of dwells) visits.push({ t: (a + b) >> 1, a, b, kind: 'still', node: -1 });
  for (const p of g.turning) if (inStill[p.t]! < 0) visits.push({ t: p.t, a: p.t, b: p.t, kind: 'turn', node: -1, pass: p.mirrored });
  if (inStill[0]! < 0) visits.push({ t: 0, a: 0, b: 0, kind: 'start', node: -1 });
  if (inStill[n - 1]! < 0) visits.push({ t: n - 1, a: n - 1, b: n - 1, kind: 'end', node: -1 });
  for (const c of g.anchors) if (inStill[c.t]! < 0) visits.push({ t: c.t, a: c.t, b: c.t, kind: 'anchor', node: -1 });
  visits = dedupe(visits, g.mergeFrames);

  // A cycle's states where nothing dwells or turns (walking, limping, butterfly): the
  // anchor's returns, one period apart, and for anti-phase motion the passes through its
  // mirror in between — followed from one to the next around the expected phase.
  const extra: Visit[] = [];
  for (const c of g.anchors) {
    // A plain cycle that pauses at its anchor's pose (arm circles stopped, then circling the
    // other way) is followed on from the pause too.
    const seeds = [c.t];
    if (!c.antiPhase) {
      for (const [a, b] of dwells) {
        const t = (a + b) >> 1;
        if (t > c.a && t < c.b && m.D[c.t * n + t]! <= g.clusterDist) seeds.push(t);
      }
    }
    for (const t of seeds) {
      for (const r of cycleVisits(m, c, g, t)) extra.push({ t: r.t, a: r.t, b: r.t, kind: 'return', node: -1, of: c.antiPhase ? undefined : r.of });
    }
  }
  // The clip's first and last frames in or near a cycle are arbitrary phases of it.
  const inCycle = (t: number) => g.periodic.some((c) => t >= c.a - c.period && t <= c.b + c.period);
  visits = visits.filter((v) => !((v.kind === 'start' || v.kind === 'end') && inCycle(v.t)));
  extra.push(...reflectedReturns(m, visits, g));
  visits = dedupe(visits.concat(extra.filter((v) => inStill[v.t]! < 0)), g.mergeFrames);
  return oneDwell(m, visits, DRIFT * g.clusterDist, g.clusterDist);
}

/**
 * The states a reversal passes through on its way back (§6.1): within a turning point's reach
 * the path retraces itself, Ψ(t − k) ≈ Ψ(t + k), so the state it left from on one side is
 * reached again at the same distance on the other — or, through a pass, its mirror,
 * Ψ(t − k) ≈ WΨ(t + k) (thesis 3.4.8). Where no key state is read there (the set ends, or the
 * path moves on to another exercise after coming back, or the mirrored turn is too faint to
 * read), the reflection is a return visit: the best match within 0.1 s of 2t − u, if it is the
 * state (within the cluster tolerance) or looks like its mirror (§6.3's rule).
 */
function reflectedReturns(m: Matrices, visits: Visit[], g: GraphInput): Visit[] {
  const { D, Dstar, n } = m;
  const out: Visit[] = [];
  const w = g.mergeFrames;
  for (const p of g.turning) {
    // The turn's visit: its own, or the dwell it turns into (a twist held at its end).
    const k = visits.findIndex((v) => (v.kind === 'turn' && v.t === p.t) || (v.kind === 'still' && p.t >= v.a - w && p.t <= v.b + w));
    if (k < 0) continue;
    const at = visits[k]!;
    for (const dir of [1, -1]) {
      // The visit the path comes from on one side (u), the next one on the other side (next).
      const u = visits[k - dir];
      const next = visits[k + dir];
      if (!u || (u.kind !== 'turn' && u.kind !== 'still')) continue;
      const from = dir > 0 ? u.b : u.a;
      const gap = Math.abs(p.t - from);
      if (gap <= w || gap > p.reach) continue;
      const r = 2 * p.t - from;
      if (dir > 0 ? r <= at.b + w : r >= at.a - w) continue;
      if (next && (dir > 0 ? next.a <= r + w : next.b >= r - w)) continue;
      const M = p.mirrored ? Dstar : D;
      let best = -1;
      let bestV = Infinity;
      for (let j = Math.max(0, r - w); j <= Math.min(n - 1, r + w); j++) {
        const v = M[u.t * n + j]!;
        if (v < bestV) { bestV = v; best = j; }
      }
      if (best < 0) continue;
      const ok = p.mirrored ? mirrorLike(bestV, D[u.t * n + best]!, g.proximity) : bestV <= g.clusterDist;
      if (ok) out.push({ t: best, a: best, b: best, kind: 'return', node: -1, pass: u.pass, reflects: u.kind });
    }
  }
  return out;
}

/** Keeps one visit per neighbourhood of `gap` frames, the highest-ranked one. */
function dedupe(visits: Visit[], gap: number): Visit[] {
  const sorted = visits.slice().sort((x, y) => RANK[y.kind] - RANK[x.kind] || x.t - y.t);
  const kept: Visit[] = [];
  for (const v of sorted) {
    if (kept.some((k) => v.t >= k.a - gap && v.t <= k.b + gap)) continue;
    kept.push(v);
  }
  return kept.sort((x, y) => x.t - y.t);
}

/**
 * Visits of a cycle's anchor state and (anti-phase) of its mirror, both ways from `start` (the
 * anchor, or a pause at its pose) through the run: each next visit is the best match within
 * ±30 % of the expected step for anti-phase motion (half a period, the mirror coming in
 * between), ±50 % of a period for a plain cycle (its tempo may change within a set: §6.2), and
 * the period estimate follows the observed steps (tempo drift). Each visit comes with the frame
 * it was matched against. The chain stops where the match fails: the cycle ended (or noise
 * hides a visit; the graph then shows less, not a wrong path).
 */
function cycleVisits(m: Matrices, c: CycleAnchor, g: GraphInput, start: number): { t: number; of: number }[] {
  const { D, Dstar, n } = m;
  const seed = c.t * n;
  const out: { t: number; of: number }[] = [];
  for (const dir of [1, -1]) {
    let P = c.period;
    let t = start;
    let k = 0;
    for (;;) {
      k++;
      const mirrored = c.antiPhase && k % 2 === 1;
      const step = c.antiPhase ? P / 2 : P;
      const spread = c.antiPhase ? 0.3 : 0.5;
      const lo = Math.round(t + dir * (1 - spread) * step);
      const hi = Math.round(t + dir * (1 + spread) * step);
      const j0 = Math.max(c.a, Math.min(lo, hi), 0);
      const j1 = Math.min(c.b, Math.max(lo, hi), n - 1);
      if (j1 <= j0) break;
      const M = mirrored ? Dstar : D;
      // A plain cycle's state follows its drift (§4.5): each return is matched against the
      // last one. An anti-phase cycle's visits are matched against the anchor.
      const from = c.antiPhase ? seed : t * n;
      let best = -1;
      let bestV = Infinity;
      for (let j = j0; j <= j1; j++) {
        const v = M[from + j]!;
        if (v < bestV) { bestV = v; best = j; }
      }
      // A plain cycle's returns drift as a repeated turn's do (arm circles growing); an
      // anti-phase cycle's own returns stay tight, its mirror does the work.
      const returnTol = c.antiPhase ? g.clusterDist : DRIFT * g.clusterDist;
      const ok = best >= 0 && (mirrored ? mirrorLike(bestV, D[from + best]!, g.proximity) : bestV <= returnTol)
        // A best match on the window's edge is the window (or the run) cutting a slope.
        && best !== j0 && best !== j1;
      // A missed visit ends the chain: stepping over it would join two paths into one.
      if (!ok) break;
      out.push({ t: best, of: t });
      const observed = Math.abs(best - t) * (c.antiPhase ? 2 : 1);
      P = 0.5 * P + 0.5 * observed;
      t = best;
    }
  }
  return out;
}

/**
 * A turn into a held pose (a twist that turns at its end and then holds there): consecutive
 * visits between which the path never leaves the first one's state are one visit, the richer
 * kind, its dwell the union.
 */
function oneDwell(m: Matrices, visits: Visit[], tol: number, sideTol: number): Visit[] {
  const { D, n } = m;
  const out: Visit[] = [];
  for (const v of visits) {
    const u = out[out.length - 1];
    if (u && (u.kind === 'still' || v.kind === 'still') && !u.pass && !v.pass && sameSide(m, u.t, v.t, sideTol)
      && D[u.t * n + v.t]! <= tol && !departs(D, n, u, v, tol)) {
      const keep = RANK[v.kind] > RANK[u.kind] ? v : u;
      out[out.length - 1] = { ...keep, a: Math.min(u.a, v.a), b: Math.max(u.b, v.b) };
      continue;
    }
    out.push(v);
  }
  return out;
}

/**
 * One held pose read as several still spans in a row (a stance that sways, a twist held at
 * its end): spans that touch and stay within the drift tolerance are one dwell.
 */
function heldDwells(m: Matrices, still: [number, number][], gap: number, tol: number): [number, number][] {
  const out: [number, number][] = [];
  for (const [a, b] of still) {
    const last = out[out.length - 1];
    const u = last ? (last[0] + last[1]) >> 1 : -1;
    const v = (a + b) >> 1;
    if (last && a - last[1] <= gap + 1 && m.D[u * m.n + v]! <= tol && sameSide(m, u, v, tol)) last[1] = b;
    else out.push([a, b]);
  }
  return out;
}
