/**
 * Small vector, scalar and rotation helpers of the synthesiser (plain tuples, degrees where a
 * name says so). Pure module.
 */
import { qaxis, qeuler, qnormalize, qrotate, type Quat, type Vec3 } from '../quat';
import { DEG } from '../../lib/constants';

export const TAU = 2 * Math.PI;

export const add = (a: Vec3, b: Vec3): Vec3 => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
export const sub = (a: Vec3, b: Vec3): Vec3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const scale = (a: Vec3, s: number): Vec3 => [a[0] * s, a[1] * s, a[2] * s];
export const dot = (a: Vec3, b: Vec3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
export const cross = (a: Vec3, b: Vec3): Vec3 => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
export const len = (a: Vec3) => Math.hypot(a[0], a[1], a[2]);
export const unit = (a: Vec3): Vec3 => { const n = len(a); return n > 0 ? scale(a, 1 / n) : [0, 0, 0]; };
export const lerp = (a: number, b: number, s: number) => a + (b - a) * s;
export const lerp3 = (a: Vec3, b: Vec3, s: number): Vec3 => [lerp(a[0], b[0], s), lerp(a[1], b[1], s), lerp(a[2], b[2], s)];
export const mirrorV = (a: Vec3): Vec3 => [-a[0], a[1], a[2]];
export const clamp01 = (u: number) => (u < 0 ? 0 : u > 1 ? 1 : u);
/** C² ease 0 → 1 on [0, 1] (zero velocity and acceleration at both ends). */
export const ease = (u: number) => { const x = clamp01(u); return x * x * x * (x * (6 * x - 15) + 10); };
/** Phase folded into [0, 1). */
export const wrap = (p: number) => p - Math.floor(p);
/** Phase folded into [−0.5, 0.5). */
export const wrapC = (p: number) => p - Math.floor(p + 0.5);
/** Smooth bump of height 1 at 0, zero for |p| ≥ w (p a centred phase). */
export const bump = (p: number, w: number) => (Math.abs(p) >= w ? 0 : 0.5 * (1 + Math.cos((Math.PI * p) / w)));

export function rotAbout(v: Vec3, axis: Vec3, angle: number): Vec3 {
  const a = unit(axis);
  const s = Math.sin(angle / 2);
  return qrotate([Math.cos(angle / 2), a[0] * s, a[1] * s, a[2] * s], v);
}
export const rotX = (v: Vec3, deg: number): Vec3 => qrotate(qaxis(0, deg * DEG), v);
export const rotZ = (v: Vec3, deg: number): Vec3 => qrotate(qaxis(2, deg * DEG), v);
export const eulerQ = (deg: Vec3): Quat => qeuler([0, 1, 2], [deg[0] * DEG, deg[1] * DEG, deg[2] * DEG]);

export function nlerpQ(a: Quat, b: Quat, s: number): Quat {
  const sign = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0 ? -1 : 1;
  return qnormalize([lerp(a[0], sign * b[0], s), lerp(a[1], sign * b[1], s), lerp(a[2], sign * b[2], s), lerp(a[3], sign * b[3], s)]);
}
