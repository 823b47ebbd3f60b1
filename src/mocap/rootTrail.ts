/**
 * The root's trail on the floor, drawn at a cost that does not grow with the clip's length:
 * an overview of the whole track at most `maxPoints` long (built once per clip), and the track
 * in full around the current frame, a window of fixed size whose bounds are all that changes
 * from one frame to the next (the full track is uploaded once; each frame only moves the range
 * drawn).
 */

/** The frames [start, start + count) of the detailed trail around frame f of n. */
export function trailWindow(f: number, n: number, half: number): { start: number; count: number } {
  if (n <= 0) return { start: 0, count: 0 };
  const c = Math.max(0, Math.min(n - 1, Math.floor(f)));
  const start = Math.max(0, c - half);
  const end = Math.min(n, c + half + 1);
  return { start, count: end - start };
}

/**
 * The whole track thinned to at most maxPoints + 1 points (every stride-th frame and the last):
 * x, y, z triples at height y. A clip of up to maxPoints frames keeps every frame.
 */
export function overviewTrail(rootXZ: ArrayLike<number>, n: number, maxPoints: number, y = 0): Float32Array {
  if (n <= 0) return new Float32Array(0);
  const stride = Math.max(1, Math.ceil(n / Math.max(1, maxPoints)));
  const frames: number[] = [];
  for (let f = 0; f < n; f += stride) frames.push(f);
  if (frames[frames.length - 1] !== n - 1) frames.push(n - 1);
  const out = new Float32Array(frames.length * 3);
  frames.forEach((f, k) => {
    out[k * 3] = rootXZ[f * 2]!;
    out[k * 3 + 1] = y;
    out[k * 3 + 2] = rootXZ[f * 2 + 1]!;
  });
  return out;
}
