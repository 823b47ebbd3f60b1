/**
 * The graph's nodes (docs/motion-graphs.md §6.3): each non-empty cluster of visits is a state
 * with a medoid pose; a state is symmetric by its poses or its passes; asymmetric states pair
 * as mirrors A / A* by D*.
 */
import { mirrorLike } from './rules';
import type { GraphInput, States, Visit } from './types';

/**
 * States of the non-empty clusters, numbered in cluster order, and the visits that belong to
 * one (their `node` now the state's number). Symmetric (§6.3): the median D*_ii of its visits,
 * or its medoid's, under d(θ_s), or most of its visits passes (the thesis's X̄ of an
 * anti-palindrome, 3.4.8). Mirror pairs: asymmetric states whose mean D* between visits looks
 * like the mirror (rules.ts `mirrorLike`), best pairs first, each state in at most one pair.
 */
export function statesOfClusters(g: GraphInput, visits: Visit[], clusters: number[][]): { states: States; visits: Visit[] } {
  const { D, Dstar, n } = g.m;
  const live = clusters.map((c, i) => ({ c, i })).filter((x) => x.c.length > 0);
  const nodeOfCluster = new Int32Array(clusters.length).fill(-1);
  live.forEach((x, k) => { nodeOfCluster[x.i] = k; });
  const members = live.map((x) => x.c.map((k) => visits[k]!));
  for (const v of visits) v.node = nodeOfCluster[v.node]!;
  const kept = visits.filter((v) => v.node >= 0);
  const medoid = members.map((vs) => medoidOf(D, n, vs.map((v) => v.t)));
  // A state is symmetric when its poses are, or when the path passes through symmetry there
  // (mostly mirrored turning points: the thesis's X̄ of an anti-palindrome, 3.4.8).
  const symmetric = medoid.map((t, k) => {
    const vals = members[k]!.map((v) => Dstar[v.t * n + v.t]!).sort((a, b) => a - b);
    const passes = members[k]!.filter((v) => v.pass).length;
    return vals[vals.length >> 1]! <= g.symDist || Dstar[t * n + t]! <= g.symDist || passes >= 0.5 * members[k]!.length;
  });
  const N = members.length;
  const mirror = new Int32Array(N).fill(-1);
  const cand: { a: number; b: number; d: number }[] = [];
  for (let a = 0; a < N; a++) {
    if (symmetric[a]) continue;
    for (let b = a + 1; b < N; b++) {
      if (symmetric[b]) continue;
      const d = meanPairs(Dstar, n, members[a]!, members[b]!);
      if (mirrorLike(d, meanPairs(D, n, members[a]!, members[b]!), g.proximity)) cand.push({ a, b, d });
    }
  }
  cand.sort((x, y) => x.d - y.d);
  for (const { a, b } of cand) if (mirror[a]! < 0 && mirror[b]! < 0) { mirror[a] = b; mirror[b] = a; }
  return { states: { members, medoid, symmetric, mirror }, visits: kept };
}

/** The visit frame with the least summed D to the others (on at most about 40 of them). */
function medoidOf(D: Float32Array, n: number, ts: number[]): number {
  if (ts.length <= 2) return ts[0]!;
  let best = ts[0]!;
  let bestS = Infinity;
  const sample = ts.length > 40 ? ts.filter((_, i) => i % Math.ceil(ts.length / 40) === 0) : ts;
  for (const a of sample) {
    let s = 0;
    for (const b of sample) s += D[a * n + b]!;
    if (s < bestS) { bestS = s; best = a; }
  }
  return best;
}

/** Mean of M between two states' visits (on at most about 12 of each). */
function meanPairs(M: Float32Array, n: number, A: Visit[], B: Visit[]): number {
  const sa = A.length > 12 ? A.filter((_, i) => i % Math.ceil(A.length / 12) === 0) : A;
  const sb = B.length > 12 ? B.filter((_, i) => i % Math.ceil(B.length / 12) === 0) : B;
  let s = 0;
  for (const u of sa) for (const v of sb) s += M[u.t * n + v.t]!;
  return s / (sa.length * sb.length);
}
