/**
 * The motif labels and the motion graph say the same thing (docs/motion-graphs.md §7). The plot is read first; where the graph then finds a path traversed
 * forwards and backwards along one route — a reversible edge — the thesis's definition of a
 * palindrome holds on those frames (3.2.4, 3.4.5), even where the perpendicular lines were too
 * faint to read as turning points and only the parallel ones were: those frames are
 * palindromic, of the kind the edge's end states give.
 */
import type { MotifLabel, MotionGraph } from './types';
import { PERIODIC, type Span } from './motifs';

/** The palindromic label a reversible edge stands for (null: not palindromic). */
export function edgeReading(graph: MotionGraph, edgeId: string): MotifLabel | null {
  const e = graph.edges.find((x) => x.id === edgeId);
  if (!e || !e.reversible || e.from === e.to) return null;
  if (!e.spans.some((s) => s.backward) || !e.spans.some((s) => !s.backward)) return null;
  const a = graph.nodes.find((x) => x.id === e.from)!;
  const b = graph.nodes.find((x) => x.id === e.to)!;
  // X̄ ⇄ A where A has its mirror A*: the path from the symmetric pass to one side, whose
  // mirror runs to the other — anti-palindromic (3.4.8, the jog's ax and (ax)*).
  const sym = a.symmetric ? a : b.symmetric ? b : null;
  const side = sym === a ? b : a;
  if (sym && !side.symmetric && side.mirrorOf !== null) return 'anti-palindrome';
  return e.symmetric || (a.symmetric && b.symmetric) ? 'symmetric-palindrome' : 'asymmetric-palindrome';
}

/**
 * Family spans (rows) made to agree with the graph: rows on traversals of a palindromic edge
 * that the plot read as a cycle, or as nothing, take the edge's palindromic label. Rows the
 * plot already read as palindromic keep their label. `rowOf` maps a file frame to a row.
 */
export function agreeWithGraph(
  family: Span[], graph: MotionGraph, n: number, rowOf: (frame: number) => number, minRun: number, tau: number,
): Span[] {
  const label: (MotifLabel | null)[] = new Array(n).fill(null);
  const evidence = new Float64Array(n).fill(tau);
  for (const s of family) {
    for (let i = Math.max(0, s.a); i <= Math.min(n - 1, s.b); i++) { label[i] = s.label; evidence[i] = s.evidence ?? tau; }
  }
  const plot = label.slice();
  let changed = false;
  for (const e of graph.edges) {
    const reading = edgeReading(graph, e.id);
    if (!reading) continue;
    // The evidence is how closely the traversals retrace one route (the edge's score).
    const d = -Math.log2(Math.max(1e-6, e.score)) * tau;
    // Run once each way, and both times over cycles, it is a single reversal of a set of
    // cycles (arm circles turned to circle the other way), which leaves each circle a cycle
    // (§5.1).
    const keepCycles = e.spans.length <= 2 && e.spans.every((sp) => mostlyCycle(plot, rowOf(sp.from), rowOf(sp.to)));
    for (const sp of e.spans) {
      for (let i = Math.max(0, rowOf(sp.from)); i <= Math.min(n - 1, rowOf(sp.to)); i++) {
        const l = label[i] ?? null;
        if (l === null || (!keepCycles && l.endsWith('cycle'))) { label[i] = reading; evidence[i] = d; changed = true; }
      }
    }
  }
  if (!changed) return family;
  // Rebuild the runs; each keeps the period of the spans it overlaps.
  const out: Span[] = [];
  let i = 0;
  while (i < n) {
    const l = label[i] ?? null;
    if (l === null) { i++; continue; }
    let b = i;
    while (b + 1 < n && label[b + 1] === l) b++;
    const periods = family.filter((s) => s.period !== undefined && s.a <= b && s.b >= i).map((s) => s.period!);
    const period = periods.length ? periods.sort((x, y) => x - y)[periods.length >> 1] : undefined;
    let ev = 0;
    for (let k = i; k <= b; k++) ev += evidence[k]!;
    const span: Span = { label: l, a: i, b, evidence: ev / (b - i + 1) };
    if (period !== undefined && PERIODIC.has(l)) span.period = period;
    out.push(span);
    i = b + 1;
  }
  return out.filter((s) => s.b - s.a + 1 >= minRun);
}

/** Are most of the rows [a, b] read as a cycle by the plot? */
function mostlyCycle(label: readonly (MotifLabel | null)[], a: number, b: number): boolean {
  let c = 0;
  let k = 0;
  for (let i = Math.max(0, a); i <= Math.min(label.length - 1, b); i++, k++) if (label[i]?.endsWith('cycle')) c++;
  return k > 0 && c > 0.5 * k;
}
