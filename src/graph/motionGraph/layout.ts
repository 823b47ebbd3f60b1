/**
 * Node layout in the composite basis (docs/motion-graphs.md §6.7; thesis Fig. 10).
 */

/**
 * Each state's coordinates in the composite basis (§6.7): the horizontal one is the size of the
 * antisymmetric part, |A| ∝ sqrt(D*_ii) (0 for symmetric states; A to the left, A* to the
 * right), the vertical one a 1-D embedding of the symmetric parts, whose distance is about
 * (D + D*)/2 (since Ψa·Ψb = Sa·Sb + Aa·Ab and Ψa·Ψb* = Sa·Sb − Aa·Ab).
 */
export function compositeLayout(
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
