/**
 * The motion graph (docs/motion-graphs.md §6; thesis 3.2, 3.5, 3.6.2): nodes are configuration states
 * where the path dwells, turns back or returns; edges are the paths between consecutive
 * visits, clustered by path similarity. Mirror pairs A / A* are found through D*, symmetric
 * states through D*_ii; a path matching another's reverse makes one reversible edge, one
 * matching another's mirror is its (xy)*; distinct paths between the same states get
 * subscripts. Indices are 0-based frame rows until `frameOf` maps them to file frames.
 */
import type { EdgeSpan, GraphEdge, GraphNode, MotionGraph } from './types';
import type { Matrices, TurningPoint } from './signals';
import { brightness } from './motifs';

export type VisitKind = 'still' | 'turn' | 'anchor' | 'return' | 'start' | 'end';

interface Visit {
  /** Representative frame (the turning frame, the middle of a dwell). */
  t: number;
  /** Dwell [a, b], inclusive. */
  a: number;
  b: number;
  kind: VisitKind;
  node: number;
  /** A mirrored turning point: the path passes through symmetry here (anti-palindrome). */
  pass?: boolean;
}

export interface CycleAnchor {
  /** The anchoring phase (frame). */
  t: number;
  /** The cyclic run [a, b] and its period (frames). */
  a: number;
  b: number;
  period: number;
  /** Anti-phase: the state's mirror comes half a period after it. */
  antiPhase: boolean;
}

export interface GraphInput {
  m: Matrices;
  still: [number, number][];
  turning: TurningPoint[];
  /** Cyclic runs: a phase to anchor a cycle that has no natural key state. */
  anchors: CycleAnchor[];
  /** Runs that repeat (cycles, recurring reversals), with their period in frames. */
  periodic: { a: number; b: number; period: number }[];
  symDist: number;
  clusterDist: number;
  /** Proximity (d(θ½)): how close a pass through a mirror state must come. */
  proximity: number;
  /** Valley ratio and minimum departure for a return (as for ridges). */
  valley: number;
  leaveMin: number;
  /** Visits closer than this many frames are one visit. */
  mergeFrames: number;
  symmetric: Uint8Array;
  frameOf: (i: number) => number;
}

/** Precedence when two visits fall together: the richer evidence wins. */
const RANK: Record<VisitKind, number> = { still: 5, turn: 4, anchor: 3, start: 2, return: 1, end: 0 };

const PATH_SAMPLES = 20;
/** A state's drift is followed from its last few visits. */
const RECENT_VISITS = 3;
/**
 * A repeated turn comes back within 1.5 × the cluster tolerance (in angle; 2.25 in distance)
 * of its last visits: on the real exercise trials the returns of one turn sit 3–11° from the
 * last, different turns ≥ 20° apart (docs/motion-graphs.md §4.5).
 */
const DRIFT = 2.25;
/**
 * A mirror relation (A, A*): D* within the proximity θ½ and below D (the state looks more
 * like the other's mirror than like the other: cyan, not white), or D* within twice that
 * (θ½·√2) and under half of D (clearly cyan though faint, as in a slow, lopsided walk).
 */
function mirrorLike(dstar: number, d: number, tau: number): boolean {
  return (dstar <= tau && dstar < d) || (dstar <= 2 * tau && dstar <= 0.5 * d);
}
/** A path is another's mirror when its D* distance to it is under this share of its D. */
const MIRROR_PATH = 0.7;

export function buildMotionGraph(g: GraphInput): MotionGraph {
  const { m } = g;
  const { D, Dstar, n } = m;
  if (n < 2) return { nodes: [], edges: [] };

  // 1. Key-state visits: dwells, turning points, the clip's ends, cycle anchors.
  let visits: Visit[] = [];
  const inStill = new Int32Array(n).fill(-1);
  g.still.forEach(([a, b], k) => { for (let i = a; i <= b; i++) inStill[i] = k; });
  for (const [a, b] of heldDwells(m, g.still, g.mergeFrames, g.clusterDist)) visits.push({ t: (a + b) >> 1, a, b, kind: 'still', node: -1 });
  for (const p of g.turning) if (inStill[p.t]! < 0) visits.push({ t: p.t, a: p.t, b: p.t, kind: 'turn', node: -1, pass: p.mirrored });
  if (inStill[0]! < 0) visits.push({ t: 0, a: 0, b: 0, kind: 'start', node: -1 });
  if (inStill[n - 1]! < 0) visits.push({ t: n - 1, a: n - 1, b: n - 1, kind: 'end', node: -1 });
  for (const c of g.anchors) if (inStill[c.t]! < 0) visits.push({ t: c.t, a: c.t, b: c.t, kind: 'anchor', node: -1 });
  visits = dedupe(visits, g.mergeFrames);

  // 2. A cycle's states where nothing dwells or turns (walking, limping, butterfly): the
  // anchor's returns, one period apart, and for anti-phase motion the passes through its
  // mirror in between — followed from one to the next around the expected phase.
  const extra: Visit[] = [];
  for (const c of g.anchors) for (const j of cycleVisits(m, c, g)) extra.push({ t: j, a: j, b: j, kind: 'return', node: -1 });
  // The clip's first and last frames in or near a cycle are arbitrary phases of it.
  const inCycle = (t: number) => g.periodic.some((c) => t >= c.a - c.period && t <= c.b + c.period);
  visits = visits.filter((v) => !((v.kind === 'start' || v.kind === 'end') && inCycle(v.t)));
  visits = dedupe(visits.concat(extra.filter((v) => inStill[v.t]! < 0)), g.mergeFrames);
  visits = oneDwell(m, visits, DRIFT * g.clusterDist, g.clusterDist);

  // 3. Cluster visits into states by D, in time order. A real subject's returns drift (the
  // knee comes up a little higher each time): a visit joins the state of its nearest recent
  // visit within the tolerance, and stays within twice the tolerance (in angle) of all the
  // state's visits, so that drift is followed but two states never chain into one.
  // Drift is followed only between visits of one kind on the same side of the symmetry axis
  // (the returns of a repeated turn or stance; a symmetric pass, or landing, and the stance it
  // leaves from or settles into are different states however close).
  const clusters: number[][] = [];
  for (let k = 0; k < visits.length; k++) {
    const v = visits[k]!;
    let best = -1;
    let bestD = Infinity;
    for (let c = 0; c < clusters.length; c++) {
      const ks = clusters[c]!;
      let worst = 0;
      for (const u of ks) worst = Math.max(worst, D[v.t * n + visits[u]!.t]!);
      let near = Infinity;
      let nearest = ks[ks.length - 1]!;
      for (const u of ks.slice(-RECENT_VISITS)) {
        // Two turns in a row with a path between them are its two ends, never one state.
        if (u === k - 1 && v.kind === 'turn' && visits[u]!.kind === 'turn' && departs(D, n, visits[u]!, v, DRIFT * g.clusterDist)) continue;
        const d = D[v.t * n + visits[u]!.t]!;
        if (d < near) { near = d; nearest = u; }
      }
      const w = visits[nearest]!;
      const first = visits[ks[0]!]!;
      const alike = v.pass || w.pass ? v.pass === w.pass : sameSide(m, v.t, w.t, g.clusterDist) && sameSide(m, v.t, first.t, g.clusterDist);
      const drift = (v.kind === 'turn' || v.kind === 'still') && ks.every((u) => visits[u]!.kind === v.kind) && alike && worst <= 4 * g.clusterDist;
      const joins = worst <= g.clusterDist || (drift && near <= DRIFT * g.clusterDist);
      if (joins && near < bestD) { bestD = near; best = c; }
    }
    if (best < 0) { best = clusters.length; clusters.push([]); }
    clusters[best]!.push(k);
    v.node = best;
  }
  // A clip that starts or ends in mid-path leaves a state seen once at its first or last
  // frame: a fragment of a path already in the graph, not a state of the movement.
  for (const k of [visits.length - 1, 0]) {
    const v = visits[k];
    if (!v || visits.length < 2 || (v.kind !== 'end' && v.kind !== 'start')) continue;
    if (clusters[v.node]!.length === 1) clusters[v.node] = [];
  }
  // An excursion from a state where the path dwells, out to a turning point and back (a
  // kick from its stance), is a loop of that state (the thesis's side kicks: aa), not an
  // edge to a state of its own: a turning point is a state when the path turns between
  // different states (jumping jacks: X̄ ⇄ Ȳ).
  {
    const seq = visits.map((v, k) => ({ v, k })).filter((x) => clusters[x.v.node]!.length > 0).sort((a, b) => a.v.t - b.v.t);
    const dwells = clusters.map((c) => c.some((k) => visits[k]!.kind === 'still'));
    for (let c = 0; c < clusters.length; c++) {
      const ks = clusters[c]!;
      if (ks.length === 0 || ks.some((k) => visits[k]!.kind !== 'turn')) continue;
      let home = -1;
      const spur = ks.every((k) => {
        const p = seq.findIndex((x) => x.k === k);
        // At the clip's ends one neighbour may be missing.
        const before = seq[p - 1]?.v.node ?? seq[p + 1]?.v.node;
        const after = seq[p + 1]?.v.node ?? before;
        if (before === undefined || before !== after || !dwells[before]) return false;
        if (home >= 0 && home !== before) return false;
        home = before;
        return true;
      });
      if (spur) clusters[c] = [];
    }
  }

  // 4. Nodes: medoid, symmetric flag, mirror pairs.
  const live = clusters.map((c, i) => ({ c, i })).filter((x) => x.c.length > 0);
  const nodeOfCluster = new Int32Array(clusters.length).fill(-1);
  live.forEach((x, k) => { nodeOfCluster[x.i] = k; });
  const members = live.map((x) => x.c.map((k) => visits[k]!));
  for (const v of visits) v.node = nodeOfCluster[v.node]!;
  visits = visits.filter((v) => v.node >= 0);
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
  {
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
  }

  // 5. Paths between consecutive visits; a revisit with no departure is one dwell.
  visits.sort((x, y) => x.t - y.t);
  const merged: Visit[] = [];
  for (const v of visits) {
    const p = merged[merged.length - 1];
    if (p && p.node === v.node && !departs(D, n, p, v, g.clusterDist)) {
      p.b = Math.max(p.b, v.b);
      continue;
    }
    merged.push({ ...v });
  }
  interface PathSpan { from: number; to: number; a: number; b: number; samples: Int32Array }
  const paths: PathSpan[] = [];
  for (let k = 0; k + 1 < merged.length; k++) {
    const u = merged[k]!;
    const v = merged[k + 1]!;
    const a = u.b;
    const b = Math.max(v.a, a + 1);
    paths.push({ from: u.node, to: v.node, a, b, samples: resample(a, b) });
  }

  const mirrorNode = (k: number) => (symmetric[k] ? k : mirror[k]!);
  // A path can only be run backwards from a state where the movement turns round or stops.
  const turns = members.map((vs) => vs.some((v) => v.kind === 'turn' || v.kind === 'still'));

  // 6. Edges: paths between the same two states that follow the same route, forwards or
  // backwards (reversible).
  interface Edge { from: number; to: number; spans: { p: PathSpan; backward: boolean; dist: number }[]; reversible: boolean }
  // Traversals of one route by a real subject differ as its returns to one state do (measured
  // on the exercise trials: repeats 4–11°, reversals 5–11°, as mean D along the alignment).
  const pathTol = DRIFT * g.clusterDist;
  const edges: Edge[] = [];
  for (const p of paths) {
    let best: Edge | null = null;
    let bestD = Infinity;
    let bestBackward = false;
    for (const e of edges) {
      const ref = e.spans[0]!;
      // ref's direction in e's orientation
      const refFwd = ref.backward ? reverse(ref.p.samples) : ref.p.samples;
      if (e.from === p.from && e.to === p.to) {
        const d = pathDistance(D, n, refFwd, p.samples);
        if (d <= pathTol && d < bestD) { bestD = d; best = e; bestBackward = false; }
      }
      if (e.from === p.to && e.to === p.from) {
        const d = pathDistance(D, n, refFwd, reverse(p.samples));
        // Walking's A* → A is the mirror of A → A*, and can look like its reverse too: the
        // better explanation wins.
        const mirrorable = mirrorNode(e.from) === p.from && mirrorNode(e.to) === p.to;
        const dm = mirrorable ? pathDistance(Dstar, n, refFwd, p.samples) : Infinity;
        if ((turns[p.from]! || turns[p.to]!) && d <= pathTol && d < bestD && d < dm) { bestD = d; best = e; bestBackward = true; }
      }
    }
    if (best) {
      best.spans.push({ p, backward: bestBackward, dist: bestD });
      if (bestBackward && best.from !== best.to) best.reversible = true;
    } else {
      edges.push({ from: p.from, to: p.to, spans: [{ p, backward: false, dist: 0 }], reversible: false });
    }
  }

  // 7. Mirrored paths: (xy)* runs from X* to Y* along the mirror of xy's route.
  const edgeMirror = new Int32Array(edges.length).fill(-1);
  const edgeSym = edges.map((e) => {
    let s = 0;
    let c = 0;
    for (const { p } of e.spans) for (let i = p.a; i <= p.b; i++) { s += g.symmetric[i]!; c++; }
    return symmetric[e.from]! && symmetric[e.to]! && s >= 0.8 * c;
  });
  for (let x = 0; x < edges.length; x++) {
    if (edgeMirror[x]! >= 0 || edgeSym[x]) continue;
    const e = edges[x]!;
    const mf = mirrorNode(e.from);
    const mt = mirrorNode(e.to);
    if (mf < 0 || mt < 0) continue;
    let best = -1;
    let bestD = Infinity;
    for (let y = 0; y < edges.length; y++) {
      if (y === x || edgeMirror[y]! >= 0 || edgeSym[y]) continue;
      const f = edges[y]!;
      const fwd = f.from === mf && f.to === mt;
      const bwd = f.from === mt && f.to === mf && (f.reversible || e.reversible);
      if (!fwd && !bwd) continue;
      const ref = orient(e.spans[0]!);
      let other = orient(f.spans[0]!);
      if (!fwd) other = reverse(other);
      // It looks more like the mirror of xy than like xy itself, and is close to it.
      const d = pathDistance(Dstar, n, ref, other);
      if (d <= 2 * g.proximity && d < MIRROR_PATH * pathDistance(D, n, ref, other) && d < bestD) { bestD = d; best = y; }
    }
    if (best >= 0) { edgeMirror[x] = best; edgeMirror[best] = x; }
  }
  // Whole paths pair as mirrors even where their end states were not found to (a real subject's
  // stances on the two sides are a little different; the kicks from them mirror each other
  // more closely): a path whose traversal is close under D* to another's is its mirror, and
  // their asymmetric ends become mirror pairs. A symmetric end is its own mirror.
  const endsMirror = (a: number, b: number) => (symmetric[a]! || symmetric[b]!)
    ? a === b && symmetric[a]!
    : a !== b && (mirror[a] === b || (mirror[a]! < 0 && mirror[b]! < 0));
  for (let x = 0; x < edges.length; x++) {
    if (edgeMirror[x]! >= 0 || edgeSym[x]) continue;
    const e = edges[x]!;
    let best = -1;
    let bestD = Infinity;
    let bestFlip = false;
    for (let y = x + 1; y < edges.length; y++) {
      if (edgeMirror[y]! >= 0 || edgeSym[y]) continue;
      const f = edges[y]!;
      for (const flip of [false, true]) {
        if (flip && !(e.reversible || f.reversible)) continue;
        const [ff, ft] = flip ? [f.to, f.from] : [f.from, f.to];
        if (!endsMirror(e.from, ff) || !endsMirror(e.to, ft)) continue;
        const ref = orient(e.spans[0]!);
        const other = flip ? reverse(orient(f.spans[0]!)) : orient(f.spans[0]!);
        const d = pathDistance(Dstar, n, ref, other);
        if (d <= 2 * g.proximity && d < MIRROR_PATH * pathDistance(D, n, ref, other) && d < bestD) { bestD = d; best = y; bestFlip = flip; }
      }
    }
    if (best < 0) continue;
    edgeMirror[x] = best;
    edgeMirror[best] = x;
    const f = edges[best]!;
    const [ff, ft] = bestFlip ? [f.to, f.from] : [f.from, f.to];
    for (const [a, b] of [[e.from, ff], [e.to, ft]] as const) {
      if (!symmetric[a]! && a !== b && mirror[a]! < 0 && mirror[b]! < 0) { mirror[a] = b; mirror[b] = a; }
    }
  }
  // The mirror of a path run both ways is run both ways (W commutes with reversing time): a
  // short take may show xa once and (xa)* back and forth, the thesis draws both double-headed.
  for (let x = 0; x < edges.length; x++) {
    const y = edgeMirror[x]!;
    if (y >= 0 && edges[y]!.reversible && edges[x]!.from !== edges[x]!.to) edges[x]!.reversible = true;
  }

  // 8. Names in the thesis's notation and node layout in the composite basis.
  const order = members.map((vs, k) => ({ k, first: Math.min(...vs.map((v) => v.t)) })).sort((a, b) => a.first - b.first);
  const names = new Array<string>(N);
  const letters = letterPools();
  for (const { k } of order) {
    if (names[k]) continue;
    const letter = symmetric[k] ? letters.symmetric() : letters.asymmetric();
    names[k] = symmetric[k] ? letter + OVERLINE : letter;
    if (mirror[k]! >= 0) names[mirror[k]!] = letter + '*';
  }
  const layout = compositeLayout(D, Dstar, n, medoid, symmetric, mirror, names);
  const nodes: GraphNode[] = order.map(({ k }) => {
    const vs = members[k]!.slice().sort((x, y) => x.t - y.t);
    return {
      id: nodeId(k),
      name: names[k]!,
      symmetric: symmetric[k]!,
      mirrorOf: mirror[k]! >= 0 ? nodeId(mirror[k]!) : null,
      frames: vs.map((v) => g.frameOf(v.t)),
      dwell: vs.map((v) => [g.frameOf(v.a), g.frameOf(v.b)] as [number, number]),
      score: brightness(vs.reduce((acc, v) => acc + D[v.t * n + medoid[k]!]!, 0) / vs.length, g.proximity),
      x: layout.x[k]!,
      y: layout.y[k]!,
    };
  });

  // Edge order: by first traversal; names from their end states.
  const eOrder = edges.map((e, k) => ({ k, first: Math.min(...e.spans.map((s) => s.p.a)) })).sort((a, b) => a.first - b.first);
  const eNames = new Array<string>(edges.length);
  const base = (e: Edge) => lower(names[e.from]!) + lower(names[e.to]!);
  // Subscripts for distinct paths between the same two states (mirror-named ones excepted).
  const groups = new Map<string, number[]>();
  for (const { k } of eOrder) {
    const mk = edgeMirror[k]!;
    if (mk >= 0 && eOrder.findIndex((o) => o.k === mk) < eOrder.findIndex((o) => o.k === k)) continue;
    const e = edges[k]!;
    const key = e.reversible ? [Math.min(e.from, e.to), Math.max(e.from, e.to)].join('-') : `${e.from}>${e.to}`;
    const l = groups.get(key);
    if (l) l.push(k); else groups.set(key, [k]);
  }
  for (const list of groups.values()) {
    list.forEach((k, idx) => {
      const e = edges[k]!;
      let nm = base(e);
      if (edgeSym[k]) nm = overline(nm);
      if (list.length > 1) nm += subscript(idx + 1);
      eNames[k] = nm;
    });
  }
  for (const { k } of eOrder) {
    if (eNames[k]) continue;
    const mk = edgeMirror[k]!;
    eNames[k] = `(${eNames[mk] ?? base(edges[mk]!)})*`;
  }
  const outEdges: GraphEdge[] = eOrder.map(({ k }) => {
    const e = edges[k]!;
    const spans: EdgeSpan[] = e.spans
      .map(({ p, backward }) => ({ from: g.frameOf(p.a), to: g.frameOf(p.b), backward }))
      .sort((x, y) => x.from - y.from);
    return {
      id: edgeId(k),
      name: eNames[k]!,
      from: nodeId(e.from),
      to: nodeId(e.to),
      reversible: e.reversible,
      mirrorOf: edgeMirror[k]! >= 0 ? edgeId(edgeMirror[k]!) : null,
      symmetric: edgeSym[k]!,
      spans,
      // The first traversal is the route itself; the others' distances to it.
      score: e.spans.length > 1 ? brightness(e.spans.slice(1).reduce((acc, x) => acc + x.dist, 0) / (e.spans.length - 1), g.proximity) : 1,
    };
  });
  return { nodes, edges: outEdges };

  function orient(s: { p: PathSpan; backward: boolean }): Int32Array {
    return s.backward ? reverse(s.p.samples) : s.p.samples;
  }
}

const nodeId = (k: number) => `n${k}`;
const edgeId = (k: number) => `e${k}`;

export const OVERLINE = '\u0305';

function lower(name: string): string {
  return name.replace(new RegExp(OVERLINE, 'g'), '').toLowerCase();
}

function overline(s: string): string {
  let o = '';
  for (const ch of s) o += ch === '*' || ch === '(' || ch === ')' ? ch : ch + OVERLINE;
  return o;
}

const SUB = '₀₁₂₃₄₅₆₇₈₉';
export function subscript(k: number): string {
  return String(k).split('').map((d) => SUB[Number(d)]).join('');
}

/**
 * The thesis's letters: symmetric states from X backwards (X, Y, Z, W, V, …), asymmetric
 * from A forwards; when a pool runs out, letters get a numeric suffix.
 */
function letterPools(): { symmetric: () => string; asymmetric: () => string } {
  const symOrder = 'XYZWVUTSRQPONM'.split('');
  const asymOrder = 'ABCDEFGHIJKL'.split('');
  let s = 0;
  let a = 0;
  return {
    symmetric: () => {
      const k = s++;
      return k < symOrder.length ? symOrder[k]! : symOrder[k % symOrder.length]! + String(Math.floor(k / symOrder.length));
    },
    asymmetric: () => {
      const k = a++;
      return k < asymOrder.length ? asymOrder[k]! : asymOrder[k % asymOrder.length]! + String(Math.floor(k / asymOrder.length));
    },
  };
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
 * Visits of a cycle's anchor state and (anti-phase) of its mirror, both ways from the anchor
 * through the run: each next visit is the best match within ±30 % of the expected step (a
 * period, or half of one when the mirror comes in between), and the period estimate follows
 * the observed steps (tempo drift). The chain stops where the match fails: the cycle ended
 * (or noise hides a visit; the graph then shows less, not a wrong path).
 */
function cycleVisits(m: Matrices, c: CycleAnchor, g: GraphInput): number[] {
  const { D, Dstar, n } = m;
  const seed = c.t * n;
  const out: number[] = [];
  for (const dir of [1, -1]) {
    let P = c.period;
    let t = c.t;
    let k = 0;
    for (;;) {
      k++;
      const mirrored = c.antiPhase && k % 2 === 1;
      const step = c.antiPhase ? P / 2 : P;
      const lo = Math.round(t + dir * 0.7 * step);
      const hi = Math.round(t + dir * 1.3 * step);
      const j0 = Math.max(c.a, Math.min(lo, hi), 0);
      const j1 = Math.min(c.b, Math.max(lo, hi), n - 1);
      if (j1 <= j0) break;
      const M = mirrored ? Dstar : D;
      let best = -1;
      let bestV = Infinity;
      for (let j = j0; j <= j1; j++) {
        const v = M[seed + j]!;
        if (v < bestV) { bestV = v; best = j; }
      }
      // A plain cycle's returns drift as a repeated turn's do (arm circles growing); an
      // anti-phase cycle's own returns stay tight, its mirror does the work.
      const returnTol = c.antiPhase ? g.clusterDist : DRIFT * g.clusterDist;
      const ok = best >= 0 && (mirrored ? mirrorLike(bestV, D[seed + best]!, g.proximity) : bestV <= returnTol)
        // A best match on the window's edge is the window (or the run) cutting a slope.
        && best !== j0 && best !== j1;
      // A missed visit ends the chain: stepping over it would join two paths into one.
      if (!ok) break;
      out.push(best);
      const observed = Math.abs(best - t) * (c.antiPhase ? 2 : 1);
      P = 0.5 * P + 0.5 * observed;
      t = best;
    }
  }
  return out;
}

/**
 * Two poses as far from the symmetry axis (their D*_tt as angles within `tol` as an angle):
 * a symmetric landing and the stance it settles into are different states however close.
 */
function sameSide(m: Matrices, u: number, v: number, tol: number): boolean {
  const ang = (d: number) => 2 * Math.acos(Math.min(1, Math.max(-1, 1 - d)));
  return Math.abs(ang(m.Dstar[u * m.n + u]!) - ang(m.Dstar[v * m.n + v]!)) <= ang(tol);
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

/** Has the path left u's state between u and v (so v is a return, not the same dwell)? */
function departs(D: Float32Array, n: number, u: Visit, v: Visit, tol: number): boolean {
  const row = u.t * n;
  for (let j = u.b + 1; j < v.a; j++) if (D[row + j]! > tol) return true;
  return false;
}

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

function meanPairs(M: Float32Array, n: number, A: Visit[], B: Visit[]): number {
  const sa = A.length > 12 ? A.filter((_, i) => i % Math.ceil(A.length / 12) === 0) : A;
  const sb = B.length > 12 ? B.filter((_, i) => i % Math.ceil(B.length / 12) === 0) : B;
  let s = 0;
  for (const u of sa) for (const v of sb) s += M[u.t * n + v.t]!;
  return s / (sa.length * sb.length);
}

function resample(a: number, b: number): Int32Array {
  const out = new Int32Array(PATH_SAMPLES);
  for (let k = 0; k < PATH_SAMPLES; k++) out[k] = Math.round(a + ((b - a) * k) / (PATH_SAMPLES - 1));
  return out;
}

function reverse(s: Int32Array): Int32Array {
  const o = new Int32Array(s.length);
  for (let k = 0; k < s.length; k++) o[k] = s[s.length - 1 - k]!;
  return o;
}

/**
 * Distance between the traversals [a0, b0] and [a1, b1] (rows) of two paths, the second read
 * backwards when `backward`: the measure paths are clustered and mirrored by (for reports).
 */
export function traversalDistance(M: Float32Array, n: number, a0: number, b0: number, a1: number, b1: number, backward = false): number {
  const q = resample(a1, b1);
  return pathDistance(M, n, resample(a0, b0), backward ? reverse(q) : q);
}

/**
 * Distance between two paths: the mean of M along the best monotone alignment of their
 * samples (dynamic time warping), so that two traversals of one route at different tempi,
 * or with dwell ends cut a little differently, still match.
 */
function pathDistance(M: Float32Array, n: number, p: Int32Array, q: Int32Array): number {
  const L = p.length;
  const cost = DTW_COST.length >= L * L ? DTW_COST : (DTW_COST = new Float64Array(L * L));
  const steps = DTW_STEPS.length >= L * L ? DTW_STEPS : (DTW_STEPS = new Int32Array(L * L));
  for (let a = 0; a < L; a++) {
    const row = p[a]! * n;
    for (let b = 0; b < L; b++) {
      const c = M[row + q[b]!]!;
      const k = a * L + b;
      if (a === 0 && b === 0) { cost[k] = c; steps[k] = 1; continue; }
      let best = Infinity;
      let st = 0;
      // Normalised by the number of steps taken, so the diagonal is not favoured unfairly.
      if (a > 0 && b > 0 && cost[k - L - 1]! < best) { best = cost[k - L - 1]!; st = steps[k - L - 1]!; }
      if (a > 0 && cost[k - L]! < best) { best = cost[k - L]!; st = steps[k - L]!; }
      if (b > 0 && cost[k - 1]! < best) { best = cost[k - 1]!; st = steps[k - 1]!; }
      cost[k] = best + c;
      steps[k] = st + 1;
    }
  }
  return cost[L * L - 1]! / steps[L * L - 1]!;
}
let DTW_COST = new Float64Array(0);
let DTW_STEPS = new Int32Array(0);

/**
 * Composite-basis coordinates (thesis Fig. 10): the horizontal one is the size of the
 * antisymmetric part, |A| ∝ sqrt(D*_ii) (0 for symmetric states; A to the left, A* to the
 * right), the vertical one a 1-D embedding of the symmetric parts, whose distance is about
 * (D + D*)/2 (since Ψa·Ψb = Sa·Sb + Aa·Ab and Ψa·Ψb* = Sa·Sb − Aa·Ab).
 */
function compositeLayout(
  D: Float32Array, Dstar: Float32Array, n: number, medoid: number[], symmetric: boolean[],
  mirror: Int32Array, names: string[],
): { x: Float64Array; y: Float64Array } {
  const N = medoid.length;
  const x = new Float64Array(N);
  const y = new Float64Array(N);
  for (let k = 0; k < N; k++) {
    if (symmetric[k]) continue;
    const r = Math.sqrt(Math.max(0, Dstar[medoid[k]! * n + medoid[k]!]!));
    x[k] = names[k]!.endsWith('*') ? r : -r;
  }
  if (N === 1) return { x, y };
  // Classical MDS to one dimension: power iteration on the double-centred squared distances.
  const d2 = new Float64Array(N * N);
  for (let a = 0; a < N; a++) {
    for (let b = 0; b < N; b++) {
      const i = medoid[a]!;
      const j = medoid[b]!;
      const dS = Math.max(0, (D[i * n + j]! + Dstar[i * n + j]!) / 2);
      d2[a * N + b] = dS;
    }
  }
  const rowMean = new Float64Array(N);
  let all = 0;
  for (let a = 0; a < N; a++) {
    let s = 0;
    for (let b = 0; b < N; b++) s += d2[a * N + b]!;
    rowMean[a] = s / N;
    all += s;
  }
  all /= N * N;
  const B = new Float64Array(N * N);
  for (let a = 0; a < N; a++) for (let b = 0; b < N; b++) B[a * N + b] = -0.5 * (d2[a * N + b]! - rowMean[a]! - rowMean[b]! + all);
  let v = new Float64Array(N).map((_, k) => 1 + k / N);
  let lambda = 0;
  for (let it = 0; it < 100; it++) {
    const w = new Float64Array(N);
    for (let a = 0; a < N; a++) { let s = 0; for (let b = 0; b < N; b++) s += B[a * N + b]! * v[b]!; w[a] = s; }
    const norm = Math.hypot(...w);
    if (norm === 0) break;
    lambda = norm;
    v = w.map((z) => z / norm);
  }
  const scale = Math.sqrt(Math.max(0, lambda));
  for (let k = 0; k < N; k++) y[k] = v[k]! * scale;
  // Mirror pairs share their symmetric part: one height for both.
  for (let k = 0; k < N; k++) {
    const mk = mirror[k]!;
    if (mk > k) { const h = (y[k]! + y[mk]!) / 2; y[k] = h; y[mk] = h; }
  }
  return { x, y };
}

/**
 * Racemisation (thesis 3.6.2): adds the mirror of every state and path that lacks one
 * (W A = A*, W xy = (xy)*), flagged `inferred` so the view draws them dotted. Symmetric
 * states and paths are their own mirrors. Inferred items carry their originals' frames.
 */
export function racemise(graph: MotionGraph): MotionGraph {
  const nodes = graph.nodes.map((nd) => ({ ...nd }));
  const edges = graph.edges.map((e) => ({ ...e }));
  const byId = new Map(nodes.map((nd) => [nd.id, nd]));
  const mirrorOfNode = new Map<string, string>();
  for (const nd of nodes) {
    if (nd.symmetric) { mirrorOfNode.set(nd.id, nd.id); continue; }
    if (nd.mirrorOf) { mirrorOfNode.set(nd.id, nd.mirrorOf); continue; }
    const id = `${nd.id}*`;
    const name = nd.name.endsWith('*') ? nd.name.slice(0, -1) : nd.name + '*';
    const twin: GraphNode = { ...nd, id, name, mirrorOf: nd.id, x: -nd.x, inferred: true };
    nd.mirrorOf = id;
    mirrorOfNode.set(nd.id, id);
    mirrorOfNode.set(id, nd.id);
    byId.set(id, twin);
  }
  const added: GraphNode[] = [...byId.values()].filter((nd) => nd.inferred && !nodes.includes(nd));
  const outEdges: GraphEdge[] = [...edges];
  for (const e of edges) {
    if (e.symmetric || e.mirrorOf) continue;
    const from = mirrorOfNode.get(e.from) ?? e.from;
    const to = mirrorOfNode.get(e.to) ?? e.to;
    const id = `${e.id}*`;
    e.mirrorOf = id;
    outEdges.push({ ...e, id, name: `(${e.name})*`, from, to, mirrorOf: e.id, inferred: true });
  }
  return { nodes: [...nodes, ...added], edges: outEdges };
}
