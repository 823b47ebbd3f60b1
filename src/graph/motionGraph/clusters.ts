/**
 * States from visits (docs/motion-graphs.md §6.3, §4.5): visits clustered by D in time order,
 * following a real subject's drift; fragments at the clip's ends dropped; excursions from a
 * dwelling state folded into loops of it.
 */
import { DRIFT, RECENT_VISITS, departs, onOneSide, symmetricPartDistance } from './rules';
import type { GraphInput, Visit, VisitKind } from './types';

/**
 * The clusters of visits (indices into `visits`; an emptied cluster is no state), each visit's
 * cluster set in its `node`: complete linkage within the cluster tolerance with drift followed
 * (§4.5), then §6.3's fragments and excursions removed.
 */
export function clusterVisits(g: GraphInput, visits: Visit[]): number[][] {
  const clusters = linkVisits(g, visits);
  joinCycleReturns(visits, clusters, g.mergeFrames);
  dropFragments(visits, clusters);
  foldExcursions(visits, clusters);
  return clusters;
}

/**
 * Clusters visits into states by D, in time order. A real subject's returns drift (the knee
 * comes up a little higher each time): a visit joins the state of its nearest recent visit
 * within the tolerance, and stays within twice the tolerance (in angle) of all the state's
 * visits, so that drift is followed but two states never chain into one. Drift is followed
 * only between visits of one kind on the same side of the symmetry axis (the returns of a
 * repeated turn or stance; a symmetric pass, or landing, and the stance it leaves from or
 * settles into are different states however close).
 */
function linkVisits(g: GraphInput, visits: Visit[]): number[][] {
  const { m } = g;
  const { D, n } = m;
  const clusters: number[][] = [];
  // Two passes through symmetry are one X̄ when their symmetric parts are (§4.5); other
  // visits compare whole poses.
  const between = (x: Visit, y: Visit) => (x.pass && y.pass ? symmetricPartDistance(m, x.t, y.t) : D[x.t * n + y.t]!);
  for (let k = 0; k < visits.length; k++) {
    const v = visits[k]!;
    let best = -1;
    let bestD = Infinity;
    for (let c = 0; c < clusters.length; c++) {
      const ks = clusters[c]!;
      let worst = 0;
      for (const u of ks) worst = Math.max(worst, between(v, visits[u]!));
      let near = Infinity;
      let nearest = ks[ks.length - 1]!;
      for (const u of ks.slice(-RECENT_VISITS)) {
        // Two turns in a row with a path between them are its two ends, never one state.
        if (u === k - 1 && v.kind === 'turn' && visits[u]!.kind === 'turn' && departs(D, n, visits[u]!, v, DRIFT * g.clusterDist)) continue;
        const d = between(v, visits[u]!);
        if (d < near) { near = d; nearest = u; }
      }
      const w = visits[nearest]!;
      const first = visits[ks[0]!]!;
      const alike = v.pass || w.pass ? v.pass === w.pass : onOneSide(m, v.t, w.t, g.clusterDist, g.symDist) && onOneSide(m, v.t, first.t, g.clusterDist, g.symDist);
      const kind = kindOf(v);
      const drift = (kind === 'turn' || kind === 'still') && ks.every((u) => kindOf(visits[u]!) === kind) && alike && worst <= 4 * g.clusterDist;
      const joins = worst <= g.clusterDist || (drift && near <= DRIFT * g.clusterDist);
      if (joins && near < bestD) { bestD = near; best = c; }
    }
    if (best < 0) { best = clusters.length; clusters.push([]); }
    clusters[best]!.push(k);
    v.node = best;
  }
  return clusters;
}

/**
 * A plain cycle's return is a visit of the state its chain matched it against (§6.2): the chain
 * followed the state's drift from one return to the next (arm circles growing, or circling the
 * other way after a pause), so the two are one state whatever the drift has added up to.
 */
function joinCycleReturns(visits: Visit[], clusters: number[][], w: number): void {
  for (const v of visits) {
    if (v.of === undefined) continue;
    const of = v.of;
    let u: Visit | undefined;
    for (const x of visits) {
      if (x !== v && of >= x.a - w && of <= x.b + w && (!u || Math.abs(x.t - of) < Math.abs(u.t - of))) u = x;
    }
    if (!u || u.node === v.node) continue;
    const [keep, drop] = u.node < v.node ? [u.node, v.node] : [v.node, u.node];
    for (const k of clusters[drop]!) visits[k]!.node = keep;
    clusters[keep]!.push(...clusters[drop]!);
    clusters[keep]!.sort((x, y) => x - y);
    clusters[drop] = [];
  }
}

/** A reflected return is the visit it reflects seen again (§6.1): its drift is that visit's. */
function kindOf(v: Visit): VisitKind {
  return v.reflects ?? v.kind;
}

/**
 * A clip that starts or ends in mid-path leaves a state seen once at its first or last
 * frame: a fragment of a path already in the graph, not a state of the movement.
 */
function dropFragments(visits: Visit[], clusters: number[][]): void {
  for (const k of [visits.length - 1, 0]) {
    const v = visits[k];
    if (!v || visits.length < 2 || (v.kind !== 'end' && v.kind !== 'start')) continue;
    if (clusters[v.node]!.length === 1) clusters[v.node] = [];
  }
}

/**
 * An excursion from a state where the path dwells, out to a turning point and back (a kick
 * from its stance), is a loop of that state (the thesis's side kicks: aa), not an edge to a
 * state of its own: a turning point is a state when the path turns between different states
 * (jumping jacks: X̄ ⇄ Ȳ).
 */
function foldExcursions(visits: Visit[], clusters: number[][]): void {
  const seq = visits.map((v, k) => ({ v, k })).filter((x) => clusters[x.v.node]!.length > 0).sort((a, b) => a.v.t - b.v.t);
  const dwells = clusters.map((c) => c.some((k) => visits[k]!.kind === 'still'));
  for (let c = 0; c < clusters.length; c++) {
    const ks = clusters[c]!;
    if (ks.length === 0 || ks.some((k) => visits[k]!.kind !== 'turn')) continue;
    let home = -1;
    // Seen leaving the state and coming back to it at least once: at the clip's ends one
    // neighbour may be missing, but a turn seen only there may as well be a state the path
    // turns between (a squat's crouch between standing dwells, the segment cut at each end).
    let outAndBack = false;
    const spur = ks.every((k) => {
      const p = seq.findIndex((x) => x.k === k);
      const before = seq[p - 1]?.v.node ?? seq[p + 1]?.v.node;
      const after = seq[p + 1]?.v.node ?? before;
      if (before === undefined || before !== after || !dwells[before]) return false;
      if (home >= 0 && home !== before) return false;
      home = before;
      if (seq[p - 1] && seq[p + 1]) outAndBack = true;
      return true;
    });
    if (spur && outAndBack) clusters[c] = [];
  }
}
