/**
 * Quaternion helpers on plain tuples and flat Float64Arrays. Convention (docs/conventions.md §1.1):
 * q = (w, x, y, z), Hamilton product, v' = q v q⁻¹.
 */
export type Quat = [number, number, number, number];
export type Vec3 = [number, number, number];

export function qmul(a: Readonly<Quat>, b: Readonly<Quat>): Quat {
  const [aw, ax, ay, az] = a;
  const [bw, bx, by, bz] = b;
  return [
    aw * bw - ax * bx - ay * by - az * bz,
    aw * bx + ax * bw + ay * bz - az * by,
    aw * by - ax * bz + ay * bw + az * bx,
    aw * bz + ax * by - ay * bx + az * bw,
  ];
}

export function qconj(q: Readonly<Quat>): Quat {
  return [q[0], -q[1], -q[2], -q[3]];
}

export function qnormalize(q: Readonly<Quat>): Quat {
  const n = Math.hypot(q[0], q[1], q[2], q[3]);
  return n > 0 ? [q[0] / n, q[1] / n, q[2] / n, q[3] / n] : [1, 0, 0, 0];
}

/** Rotation by `angle` radians about a principal axis 0 = x, 1 = y, 2 = z. */
export function qaxis(axis: 0 | 1 | 2, angle: number): Quat {
  const h = angle / 2;
  const q: Quat = [Math.cos(h), 0, 0, 0];
  q[axis + 1] = Math.sin(h);
  return q;
}

/**
 * Euler angles about fixed axes, applied in the listed order: for axes [A, B, C] the
 * rotation is R_C · R_B · R_A (docs/conventions.md §1.1, "rotate about A first").
 */
export function qeuler(axes: ReadonlyArray<0 | 1 | 2>, anglesRad: ArrayLike<number>): Quat {
  let q: Quat = [1, 0, 0, 0];
  for (let k = 0; k < axes.length; k++) q = qmul(qaxis(axes[k]!, anglesRad[k]!), q);
  return q;
}

/** v' = q v q⁻¹ for a unit quaternion. */
export function qrotate(q: Readonly<Quat>, v: Readonly<Vec3>): Vec3 {
  const [w, x, y, z] = q;
  // t = 2 (q_vec × v); v' = v + w t + q_vec × t
  const tx = 2 * (y * v[2] - z * v[1]);
  const ty = 2 * (z * v[0] - x * v[2]);
  const tz = 2 * (x * v[1] - y * v[0]);
  return [
    v[0] + w * tx + (y * tz - z * ty),
    v[1] + w * ty + (z * tx - x * tz),
    v[2] + w * tz + (x * ty - y * tx),
  ];
}

/** Puts q on the hemisphere w ≥ 0 (q and −q are one rotation). */
export function qhemisphere(q: Readonly<Quat>): Quat {
  return q[0] < 0 ? [-q[0], -q[1], -q[2], -q[3]] : [q[0], q[1], q[2], q[3]];
}

export function readQuat(a: ArrayLike<number>, offset: number): Quat {
  return [a[offset]!, a[offset + 1]!, a[offset + 2]!, a[offset + 3]!];
}

export function writeQuat(a: { [i: number]: number }, offset: number, q: Readonly<Quat>): void {
  a[offset] = q[0];
  a[offset + 1] = q[1];
  a[offset + 2] = q[2];
  a[offset + 3] = q[3];
}

/**
 * Swing-twist split about world y: returns the twist t = normalize(w, 0, y, 0), or null when
 * it is undefined (rotation by π about a horizontal axis: the pelvis upside down).
 */
export function twistAboutY(q: Readonly<Quat>): Quat | null {
  const n = Math.hypot(q[0], q[2]);
  if (n < 1e-9) return null;
  return [q[0] / n, 0, q[2] / n, 0];
}

/** Heading angle (radians, about +y) of a twist quaternion about y. */
export function twistAngle(t: Readonly<Quat>): number {
  return 2 * Math.atan2(t[2], t[0]);
}

/** Mirror of a rotation across the sagittal plane x → −x: S R S, i.e. (w, x, −y, −z). */
export function qmirror(q: Readonly<Quat>): Quat {
  return [q[0], q[1], -q[2], -q[3]];
}
