/**
 * The stick figure read back through the page's `figure` probe (src/views/inspect.ts): the
 * joint positions as drawn, compared with forward kinematics computed here from the same file,
 * and the mirror ghost checked to be the pose's mirror image.
 */
import { expect } from 'vitest';
import type { Page } from 'playwright-core';
import type { FigureProbe } from '../../src/views/inspect';

/** The figure as drawn in the last painted frame. */
export async function figureProbe(page: Page): Promise<FigureProbe> {
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const p = await page.evaluate(() => (window as unknown as { ppInspect?: { figure?: () => unknown } }).ppInspect?.figure?.() ?? null);
  expect(p, 'the page registers its figure probe').not.toBeNull();
  return p as FigureProbe;
}

/** Drawn positions against one frame of forward kinematics (joints × 3, metres). */
export function expectPose(drawn: number[][], fk: Float32Array, what: string, tol = 1e-5): void {
  expect(drawn.length * 3, what).toBe(fk.length);
  let worst = 0;
  drawn.forEach((p, j) => { for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(p[c]! - fk[j * 3 + c]!)); });
  expect(worst, `${what}: largest difference from forward kinematics (m)`).toBeLessThan(tol);
}

/** ASF twins by name: lfemur ↔ rfemur; axial joints are their own twin. */
function twins(names: string[]): number[] {
  return names.map((n, i) => {
    const m = /^([lr])(.+)$/.exec(n);
    if (!m) return i;
    const t = names.indexOf(`${m[1] === 'l' ? 'r' : 'l'}${m[2]}`);
    return t < 0 ? i : t;
  });
}

/**
 * The mirror ghost is the pose reflected in a vertical plane through the root, left and right
 * swapped: mirror[twin(j)] = R(pose[j]) for every joint. Returns the plane's horizontal normal
 * (x, z) so the caller can check it is the body's left-right axis.
 */
export function expectMirrorImage(f: FigureProbe): [number, number] {
  const { pose, joints } = f;
  const mirror = f.mirror!;
  expect(mirror, 'the mirror ghost is drawn').not.toBeNull();
  const twin = twins(joints);
  expect(twin.filter((t, i) => t !== i).length, 'the skeleton has sided joints').toBeGreaterThan(10);
  const root = pose[0]!;
  // The widest left-right gap gives the plane's normal; every other pair must agree with it.
  let best = 0;
  let n: [number, number] = [1, 0];
  pose.forEach((a, j) => {
    const b = mirror[twin[j]!]!;
    const dx = a[0]! - b[0]!;
    const dz = a[2]! - b[2]!;
    const len = Math.hypot(dx, dz);
    if (len > best) { best = len; n = [dx / len, dz / len]; }
  });
  expect(best, 'an asymmetric pose (its mirror differs)').toBeGreaterThan(0.05);
  let moved = 0;
  pose.forEach((a, j) => {
    const b = mirror[twin[j]!]!;
    const at = `${joints[j]} → ${joints[twin[j]!]}`;
    // Heights are kept; the offset is along the normal only; the midpoint lies on the plane.
    expect(Math.abs(a[1]! - b[1]!), at).toBeLessThan(1e-4);
    const dx = a[0]! - b[0]!;
    const dz = a[2]! - b[2]!;
    expect(Math.abs(dx * n[1] - dz * n[0]), `${at}: offset along the normal`).toBeLessThan(1e-4);
    const mx = (a[0]! + b[0]!) / 2 - root[0]!;
    const mz = (a[2]! + b[2]!) / 2 - root[2]!;
    expect(Math.abs(mx * n[0] + mz * n[1]), `${at}: midpoint on the plane through the root`).toBeLessThan(1e-4);
    if (Math.hypot(dx, dz) > 0.02) moved++;
  });
  expect(moved, 'joints the reflection moves').toBeGreaterThan(8);
  return n;
}

/** |cos| of the angle between two horizontal directions. */
export function alignment(a: [number, number], b: [number, number]): number {
  return Math.abs(a[0] * b[0] + a[1] * b[1]) / (Math.hypot(...a) * Math.hypot(...b));
}

/** The horizontal direction from the right hip joint to the left one, in a drawn pose. */
export function hipAxis(f: FigureProbe): [number, number] {
  const l = f.pose[f.joints.indexOf('lhipjoint')]!;
  const r = f.pose[f.joints.indexOf('rhipjoint')]!;
  return [l[0]! - r[0]!, l[2]! - r[2]!];
}

/**
 * Frame j's pose (forward kinematics, joints × 3) placed as the plot compares it with frame i's:
 * turned about the vertical through its root until its hips face the way frame i's hips face,
 * and moved onto frame i's root; heights kept. Heading from the hip joints' positions, not from
 * the page's heading track.
 */
export function alignedOnto(fkJ: Float32Array, fkI: Float32Array, joints: string[]): Float32Array {
  const l = joints.indexOf('lhipjoint');
  const r = joints.indexOf('rhipjoint');
  const yaw = (p: Float32Array) => Math.atan2(-(p[l * 3 + 2]! - p[r * 3 + 2]!), p[l * 3]! - p[r * 3]!);
  const d = yaw(fkI) - yaw(fkJ);
  const c = Math.cos(d);
  const s = Math.sin(d);
  const out = new Float32Array(fkJ.length);
  for (let k = 0; k < fkJ.length; k += 3) {
    const x = fkJ[k]! - fkJ[0]!;
    const z = fkJ[k + 2]! - fkJ[2]!;
    out[k] = fkI[0]! + x * c + z * s;
    out[k + 1] = fkJ[k + 1]!;
    out[k + 2] = fkI[2]! - x * s + z * c;
  }
  return out;
}
