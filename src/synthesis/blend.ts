/**
 * Smoothing a transition between two paths (docs/synthesis.md §5.2), per joint on its rotation:
 *
 * - **slerp**: a cross-fade over the window from the old path (played on past its end) to the new
 *   one, q = slerp(q_old, q_new, w) with the ease w = 6u⁵ − 15u⁴ + 10u³ (zero slope at both ends; `ease` in src/mocap/synth/math.ts);
 * - **inertialisation** (Bollo, "Inertialization: high-performance animation transitions in
 *   Gears of War", GDC 2018): the new path plays at once, carrying the rotation o that took its
 *   first pose to the old path's last, decayed to nothing along a quintic x(t) that starts with
 *   the old motion's velocity and ends at rest: q = exp(x(t) â) · q_new.
 */
import type { Quat } from '../mocap/quat';

/** Writes slerp(a, b, w) of the quaternions at a[ia], b[ib] into out[io] (shortest arc). */
export function slerpInto(a: ArrayLike<number>, ia: number, b: ArrayLike<number>, ib: number, w: number, out: { [i: number]: number }, io: number): void {
  let bw = b[ib]!, bx = b[ib + 1]!, by = b[ib + 2]!, bz = b[ib + 3]!;
  const aw = a[ia]!, ax = a[ia + 1]!, ay = a[ia + 2]!, az = a[ia + 3]!;
  let cos = aw * bw + ax * bx + ay * by + az * bz;
  if (cos < 0) { cos = -cos; bw = -bw; bx = -bx; by = -by; bz = -bz; }
  let ka: number;
  let kb: number;
  if (cos > 0.9995) {
    ka = 1 - w;
    kb = w;
  } else {
    const th = Math.acos(cos);
    const s = Math.sin(th);
    ka = Math.sin((1 - w) * th) / s;
    kb = Math.sin(w * th) / s;
  }
  const ow = ka * aw + kb * bw, ox = ka * ax + kb * bx, oy = ka * ay + kb * by, oz = ka * az + kb * bz;
  const n = Math.hypot(ow, ox, oy, oz);
  out[io] = ow / n; out[io + 1] = ox / n; out[io + 2] = oy / n; out[io + 3] = oz / n;
}

/** Axis (unit) and angle (radians, in [0, π]) of a rotation quaternion. */
export function axisAngle(q: Readonly<Quat>): { axis: [number, number, number]; angle: number } {
  const [w0, x0, y0, z0] = q;
  const sgn = w0 < 0 ? -1 : 1;
  const w = sgn * w0, x = sgn * x0, y = sgn * y0, z = sgn * z0;
  const s = Math.hypot(x, y, z);
  if (s < 1e-12) return { axis: [1, 0, 0], angle: 0 };
  return { axis: [x / s, y / s, z / s], angle: 2 * Math.atan2(s, w) };
}

/** Angular velocity vector (radians per frame) taking rotation a to b, left-multiplied: b = exp(ω) a. */
export function angularStep(a: ArrayLike<number>, ia: number, b: ArrayLike<number>, ib: number): [number, number, number] {
  // d = b · a⁻¹
  const aw = a[ia]!, ax = -a[ia + 1]!, ay = -a[ia + 2]!, az = -a[ia + 3]!;
  const bw = b[ib]!, bx = b[ib + 1]!, by = b[ib + 2]!, bz = b[ib + 3]!;
  const d: Quat = [
    bw * aw - bx * ax - by * ay - bz * az,
    bw * ax + bx * aw + by * az - bz * ay,
    bw * ay - bx * az + by * aw + bz * ax,
    bw * az + bx * ay - by * ax + bz * aw,
  ];
  const { axis, angle } = axisAngle(d);
  return [axis[0] * angle, axis[1] * angle, axis[2] * angle];
}

/**
 * The decay x(t) of one offset (Bollo's quintic): x(0) = x0 ≥ 0, x'(0) = v0 (clamped so that it
 * never moves away from zero, and the time shortened so that it does not overshoot), x''(0)
 * chosen as in the talk, and x, x', x'' all zero at t = T. Time in frames.
 */
export interface OffsetDecay { x0: number; v0: number; a0: number; A: number; B: number; C: number; T: number }

export function offsetDecay(x0: number, v0In: number, window: number): OffsetDecay {
  const v0 = Math.min(0, v0In);
  let T = window;
  if (v0 < 0) T = Math.min(T, (-5 * x0) / v0);
  T = Math.max(T, 1e-6);
  const a0 = (-8 * v0 * T - 20 * x0) / (T * T);
  const T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  return {
    x0, v0, a0, T,
    A: -(a0 * T2 + 6 * v0 * T + 12 * x0) / (2 * T5),
    B: (3 * a0 * T2 + 16 * v0 * T + 30 * x0) / (2 * T4),
    C: -(3 * a0 * T2 + 12 * v0 * T + 20 * x0) / (2 * T3),
  };
}

export function decayAt(d: OffsetDecay, t: number): number {
  if (t >= d.T) return 0;
  return ((((d.A * t + d.B) * t + d.C) * t + d.a0 / 2) * t + d.v0) * t + d.x0;
}
