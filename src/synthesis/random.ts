/**
 * The walk's seeded random numbers (docs/synthesis.md §4): sfc32, a small fast generator that
 * passes the usual statistical batteries, its state filled from the seed by splitmix32. The same
 * seed gives the same walk on every machine and in the browser, the CLI and the tests.
 */

/** Uniform numbers in [0, 1). */
export type Random = () => number;

export function seededRandom(seed: number): Random {
  let s = seed >>> 0;
  const split = (): number => {
    s = (s + 0x9e3779b9) >>> 0;
    let z = s;
    z = Math.imul(z ^ (z >>> 16), 0x21f0aaad);
    z = Math.imul(z ^ (z >>> 15), 0x735a2d97);
    return (z ^ (z >>> 15)) >>> 0;
  };
  let a = split();
  let b = split();
  let c = split();
  let d = split();
  return () => {
    const t = (((a + b) | 0) + d) | 0;
    d = (d + 1) | 0;
    a = b ^ (b >>> 9);
    b = (c + (c << 3)) | 0;
    c = (c << 21) | (c >>> 11);
    c = (c + t) | 0;
    return (t >>> 0) / 4294967296;
  };
}

/** An index drawn with probability p[k] (p sums to 1; rounding left over goes to the last non-zero). */
export function drawIndex(p: ArrayLike<number>, random: Random): number {
  let u = random();
  let last = -1;
  for (let k = 0; k < p.length; k++) {
    if (!(p[k]! > 0)) continue;
    last = k;
    u -= p[k]!;
    if (u < 0) return k;
  }
  return last;
}
