/**
 * The figure's root trail (src/mocap/rootTrail.ts): the detailed window always holds the
 * current frame and has a fixed size away from the ends, and the overview follows the track
 * (every frame within one stride's travel of it) with a bounded number of points, on a
 * synthesised 100,000-frame walk.
 */
import { describe, expect, it } from 'vitest';
import { overviewTrail, trailWindow } from '../../src/mocap/rootTrail';

/** A wandering walk: 1.3 m/s forward with a slow turn and a gait sway, 120 fps. */
function walk(n: number): Float64Array {
  const xz = new Float64Array(n * 2);
  let x = 0, z = 0, h = 0;
  for (let f = 0; f < n; f++) {
    h += 0.0004 * Math.sin(f / 5000);
    const sway = 0.03 * Math.sin((2 * Math.PI * f) / 132);
    x += (1.3 / 120) * Math.sin(h);
    z += (1.3 / 120) * Math.cos(h);
    xz[f * 2] = x + sway * Math.cos(h);
    xz[f * 2 + 1] = z - sway * Math.sin(h);
  }
  return xz;
}

function distToSegment(px: number, pz: number, ax: number, az: number, bx: number, bz: number): number {
  const dx = bx - ax, dz = bz - az;
  const L = dx * dx + dz * dz;
  const t = L > 0 ? Math.max(0, Math.min(1, ((px - ax) * dx + (pz - az) * dz) / L)) : 0;
  return Math.hypot(px - ax - t * dx, pz - az - t * dz);
}

describe('the root trail', () => {
  it('keeps a fixed-size window around the current frame', () => {
    const n = 100_000;
    const half = 1200;
    for (const f of [0, 1, 600, 1200, 1201, 50_000, 98_799, 98_800, 99_999, 120_000, -5]) {
      const w = trailWindow(f, n, half);
      const c = Math.max(0, Math.min(n - 1, f));
      expect(w.start).toBeLessThanOrEqual(c);
      expect(w.start + w.count).toBeGreaterThan(c);
      expect(w.start).toBeGreaterThanOrEqual(0);
      expect(w.start + w.count).toBeLessThanOrEqual(n);
      expect(w.count).toBeLessThanOrEqual(2 * half + 1);
      if (c >= half && c < n - half) expect(w.count).toBe(2 * half + 1);
    }
    expect(trailWindow(3, 0, half)).toEqual({ start: 0, count: 0 });
    expect(trailWindow(10, 20, half)).toEqual({ start: 0, count: 20 });
  });

  it('thins a 100,000-frame track to a bounded overview that stays on it', () => {
    const n = 100_000;
    const xz = walk(n);
    const o = overviewTrail(xz, n, 2000, 0.004);
    const pts = o.length / 3;
    expect(pts).toBeLessThanOrEqual(2001);
    expect(pts).toBeGreaterThan(1900);
    expect([o[0], o[2]]).toEqual([xz[0], xz[1]].map((v) => Math.fround(v!)));
    expect([o[o.length - 3], o[o.length - 1]]).toEqual([xz[(n - 1) * 2], xz[(n - 1) * 2 + 1]].map((v) => Math.fround(v!)));
    expect(o[1]).toBeCloseTo(0.004, 6);
    // Every frame lies within one stride's travel of the overview polyline.
    const stride = Math.ceil(n / 2000);
    let travel = 0;
    for (let f = 1; f < n; f++) travel = Math.max(travel, Math.hypot(xz[f * 2]! - xz[f * 2 - 2]!, xz[f * 2 + 1]! - xz[f * 2 - 1]!));
    let worst = 0;
    for (let f = 0; f < n; f++) {
      const k = Math.min(pts - 2, Math.floor(f / stride));
      const d = distToSegment(xz[f * 2]!, xz[f * 2 + 1]!, o[k * 3]!, o[k * 3 + 2]!, o[k * 3 + 3]!, o[k * 3 + 5]!);
      worst = Math.max(worst, d);
    }
    expect(worst).toBeLessThanOrEqual(stride * travel);
    expect(worst).toBeLessThan(0.1);
    // A short clip keeps every frame.
    expect(overviewTrail(xz, 500, 2000).length).toBe(500 * 3);
  });
});
