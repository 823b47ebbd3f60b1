/**
 * Euler angles of a rotation for a given axis order, as the parsers compose them
 * (docs/conventions.md, "Frames and rotations"): axes [A, B, C] mean "about A first, then B,
 * then C, about fixed axes", R = R_C · R_B · R_A. One axis gives the twist about it; two axes
 * the best pair found by completing the order with the missing axis and dropping its angle.
 */
import type { Quat } from '../mocap/quat';

type Axis = 0 | 1 | 2;

function matrix(q: Readonly<Quat>): number[][] {
  const [w, x, y, z] = q;
  return [
    [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
    [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
    [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
  ];
}

/** Angles (radians) about three distinct fixed axes [i, j, k] with R = R_k(γ) R_j(β) R_i(α): [α, β, γ]. */
function taitBryan(q: Readonly<Quat>, i: Axis, j: Axis, k: Axis): [number, number, number] {
  const R = matrix(q);
  // Parity of the permutation: +1 for x→y→z cyclic orders.
  const e = (j - i + 3) % 3 === 1 ? 1 : -1;
  const sb = Math.max(-1, Math.min(1, -e * R[k]![i]!));
  const beta = Math.asin(sb);
  if (Math.abs(sb) < 1 - 1e-12) {
    return [Math.atan2(e * R[k]![j]!, R[k]![k]!), beta, Math.atan2(e * R[j]![i]!, R[i]![i]!)];
  }
  // Gimbal lock: only α ∓ γ is defined; put it all in γ.
  return [0, beta, Math.atan2(-e * R[i]![j]!, R[j]![j]!)];
}

/** Angles (radians), one per axis of `axes`, whose rotations in that order rebuild q (or come closest). */
export function eulerAngles(q: Readonly<Quat>, axes: readonly Axis[]): number[] {
  if (axes.length === 0) return [];
  if (axes.length === 1) {
    const a = axes[0]!;
    return [2 * Math.atan2(q[a + 1]!, q[0])];
  }
  if (axes.length === 2) {
    const [a, b] = axes as [Axis, Axis];
    const c = (3 - a - b) as Axis;
    const [x, , z] = taitBryan(q, a, c, b);
    return [x, z];
  }
  const [a, b, c] = axes as [Axis, Axis, Axis];
  return taitBryan(q, a, b, c);
}
