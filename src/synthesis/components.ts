/**
 * The largest strongly connected component of the path adjacency (docs/synthesis.md §3): path i
 * may be followed by path j when i ends where j starts, δ(m_i, n_j) = 1. Within one strongly
 * connected component every path can follow every other after a few steps, so a walk kept in
 * the largest one never dead-ends (Kovar, Gleicher & Pighin, "Motion graphs", 2002).
 */

/**
 * Indices (ascending) of the paths in the largest strongly connected component; ties go to the
 * one with the longer total duration. A path alone counts only when it can follow itself (a loop).
 */
export function largestComponent(from: readonly string[], to: readonly string[], duration: ArrayLike<number>): number[] {
  const n = from.length;
  const starting = new Map<string, number[]>();
  for (let j = 0; j < n; j++) {
    const list = starting.get(from[j]!) ?? [];
    list.push(j);
    starting.set(from[j]!, list);
  }
  const next = (i: number): number[] => starting.get(to[i]!) ?? [];
  // Tarjan's algorithm, iterative (a long take can have hundreds of paths).
  const order = new Int32Array(n).fill(-1);
  const low = new Int32Array(n);
  const onStack = new Uint8Array(n);
  const stack: number[] = [];
  let counter = 0;
  let best: number[] = [];
  let bestTime = -1;
  for (let s = 0; s < n; s++) {
    if (order[s]! >= 0) continue;
    const work: Array<{ v: number; k: number }> = [{ v: s, k: 0 }];
    order[s] = low[s] = counter++;
    stack.push(s);
    onStack[s] = 1;
    while (work.length) {
      const top = work[work.length - 1]!;
      const succ = next(top.v);
      if (top.k < succ.length) {
        const w = succ[top.k++]!;
        if (order[w]! < 0) {
          order[w] = low[w] = counter++;
          stack.push(w);
          onStack[w] = 1;
          work.push({ v: w, k: 0 });
        } else if (onStack[w]) low[top.v] = Math.min(low[top.v]!, order[w]!);
        continue;
      }
      work.pop();
      if (work.length) { const parent = work[work.length - 1]!.v; low[parent] = Math.min(low[parent]!, low[top.v]!); }
      if (low[top.v] !== order[top.v]) continue;
      const comp: number[] = [];
      let w: number;
      do { w = stack.pop()!; onStack[w] = 0; comp.push(w); } while (w !== top.v);
      if (comp.length === 1 && !next(comp[0]!).includes(comp[0]!)) continue;
      let time = 0;
      for (const c of comp) time += duration[c]!;
      if (comp.length > best.length || (comp.length === best.length && time > bestTime)) { best = comp; bestTime = time; }
    }
  }
  return best.sort((a, b) => a - b);
}
