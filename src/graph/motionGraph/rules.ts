/**
 * Tolerances and relations the graph's rules share (docs/motion-graphs.md §4.5, §6.2, §6.3),
 * each measured on the real trials.
 */
import type { Matrices } from '../signals';
import { angleOfDistance } from '../../similarity/sensitivity';
import type { Visit, VisitKind } from './types';

/** Precedence when two visits fall together: the richer evidence wins (§6.1). */
export const RANK: Record<VisitKind, number> = { still: 5, turn: 4, anchor: 3, start: 2, return: 1, end: 0 };

/** A state's drift is followed from its last few visits. */
export const RECENT_VISITS = 3;
/**
 * A repeated turn comes back within 1.5 × the cluster tolerance (in angle; 2.25 in distance)
 * of its last visits: on the real exercise trials the returns of one turn sit 3–11° from the
 * last, different turns ≥ 20° apart (docs/motion-graphs.md §4.5).
 */
export const DRIFT = 2.25;
/**
 * A mirror relation (A, A*): D* within the proximity θ½ and below D (the state looks more
 * like the other's mirror than like the other: cyan, not white), or D* within twice that
 * (θ½·√2) and under half of D (clearly cyan though faint, as in a slow, lopsided walk).
 */
export function mirrorLike(dstar: number, d: number, tau: number): boolean {
  return (dstar <= tau && dstar < d) || (dstar <= 2 * tau && dstar <= 0.5 * d);
}
/** A path is another's mirror when its D* distance to it is under this share of its D. */
export const MIRROR_PATH = 0.7;

/**
 * Two poses as far from the symmetry axis (their D*_tt as angles within `tol` as an angle):
 * a symmetric landing and the stance it settles into are different states however close.
 */
export function sameSide(m: Matrices, u: number, v: number, tol: number): boolean {
  return Math.abs(angleOfDistance(m.Dstar[u * m.n + u]!) - angleOfDistance(m.Dstar[v * m.n + v]!)) <= angleOfDistance(tol);
}

/**
 * Two turns on one side of the symmetry axis, for following a state's drift: as far from the
 * axis (`sameSide`), or both off it (D*_tt over d(θ_s)) and each far nearer the other than the
 * other's mirror (D ≤ ½ D*) — a knee that comes up higher each time moves away from the axis,
 * yet stays on its side.
 */
export function onOneSide(m: Matrices, u: number, v: number, tol: number, symDist: number): boolean {
  if (sameSide(m, u, v, tol)) return true;
  const { D, Dstar, n } = m;
  return Dstar[u * n + u]! > symDist && Dstar[v * n + v]! > symDist && D[u * n + v]! <= 0.5 * Dstar[u * n + v]!;
}

/**
 * How far apart two poses' symmetric parts are, as a distance: with Ψ = S + A (WΨ = S − A,
 * docs/conventions.md §3), D = |Ψu − Ψv|²/2 and D* = |Ψu − WΨv|²/2, so |Su − Sv|²/2 is
 * (D + D* − (D*_uu + D*_vv)/2)/2. A real pass through symmetry keeps an asymmetry that depends on
 * which way the path crosses (§4.2); what makes two passes one symmetric state X̄ is the pose
 * they are the asymmetric versions of, their symmetric part.
 */
export function symmetricPartDistance(m: Matrices, u: number, v: number): number {
  const { D, Dstar, n } = m;
  return Math.max(0, (D[u * n + v]! + Dstar[u * n + v]! - 0.5 * (Dstar[u * n + u]! + Dstar[v * n + v]!)) / 2);
}

/** Has the path left u's state between u and v (so v is a return, not the same dwell)? */
export function departs(D: Float32Array, n: number, u: Visit, v: Visit, tol: number): boolean {
  const row = u.t * n;
  for (let j = u.b + 1; j < v.a; j++) if (D[row + j]! > tol) return true;
  return false;
}
