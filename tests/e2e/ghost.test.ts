/**
 * The hover ghost (frame j of a hovered cell) in walking: by default it stands on the figure,
 * turned to the figure's heading, the comparison Ψ makes; "ghost where it was" puts it back
 * where the body really was at frame j. Checked against forward kinematics computed here from
 * the same synthesised clip, the alignment taken from the hip joints' positions.
 */
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { jointPositions } from '../../src/mocap/kinematics';
import { clipFromSynth, synthesize } from '../../src/mocap/synth';
import { frameAxis, openBrowser, shot, waitPlotComplete, waitStatus, type Session } from './browser';
import { alignedOnto, expectPose, figureProbe } from './figure';

const site = inject('site');
let s: Session;
const clip = clipFromSynth(synthesize('walking'));

/** Hovers the cell (i, j) of the plot with the mouse; returns the frames the read-out names. */
async function hoverCell(i: number, j: number): Promise<[number, number]> {
  const ax = await frameAxis(s.page);
  const c = (await s.page.locator('[data-testid="triangle-canvas"]').boundingBox())!;
  const x = ax.xOf((i + j) / 2);
  const y = c.y + c.height - ((j - i) / 2) * ax.pxPerFrame;
  await s.page.mouse.move(x, y);
  await s.page.waitForFunction(() => document.querySelector<HTMLElement>('[data-testid="figure"]')!.dataset.ghostFrame !== undefined);
  const readout = await s.page.textContent('[data-testid="hover-readout"]');
  const [fi, fj] = [...(readout ?? '').matchAll(/frame (\d+)/g)].map((m) => Number(m[1]));
  return [fi!, fj!];
}

describe('the hover ghost in walking', () => {
  beforeAll(async () => {
    s = await openBrowser({ width: 1440, height: 900 });
    await s.page.goto(site.isolated);
    await waitStatus(s.page, /^walking — \d+ frames at 120 fps — Z\/Z\* ready$/);
    await waitPlotComplete(s.page);
  });
  afterAll(async () => { await s?.close(); });

  it('stands on the figure, turned to its heading, and is frame j\'s pose', async () => {
    const [i, j] = await hoverCell(100, 580);
    expect(Math.abs(i - 100)).toBeLessThanOrEqual(3);
    expect(Math.abs(j - 580)).toBeLessThanOrEqual(3);
    const drawn = await figureProbe(s.page);
    const fkI = jointPositions(clip, i);
    const fkJ = jointPositions(clip, j);
    // The body walked well over a metre between the two frames…
    expect(Math.hypot(fkJ[0]! - fkI[0]!, fkJ[2]! - fkI[2]!), 'root travel i → j (m)').toBeGreaterThan(1.5);
    expectPose(drawn.pose, fkI, `figure at frame ${i}`);
    // …but every joint of the ghost is within the figure's reach of its root.
    const root = drawn.pose[0]!;
    const far = Math.max(...drawn.ghost!.map((p) => Math.hypot(p[0]! - root[0]!, p[2]! - root[2]!)));
    expect(far, 'farthest ghost joint from the figure\'s root, horizontally (m)').toBeLessThan(0.8);
    // It is frame j's pose turned and moved onto frame i's root and heading.
    expectPose(drawn.ghost!, alignedOnto(fkJ, fkI, drawn.joints), `ghost at frame ${j}, aligned`, 0.03);
    // A rigid move: distances between joints are frame j's.
    const dist = (p: ArrayLike<number>, a: number, b: number) => Math.hypot(p[a * 3]! - p[b * 3]!, p[a * 3 + 1]! - p[b * 3 + 1]!, p[a * 3 + 2]! - p[b * 3 + 2]!);
    const flat = Float32Array.from(drawn.ghost!.flat());
    for (let a = 1; a < drawn.joints.length; a += 3) expect(dist(flat, 0, a)).toBeCloseTo(dist(fkJ, 0, a), 4);
    await s.page.locator('[data-testid="figure"]').scrollIntoViewIfNeeded();
    await shot(s.page, '80-ghost-aligned');
  });

  it('goes back to where the body really was with "ghost where it was"', async () => {
    await s.page.check('[data-testid="ghost-actual"]');
    const [i, j] = await hoverCell(120, 560);
    const drawn = await figureProbe(s.page);
    expectPose(drawn.ghost!, jointPositions(clip, j), `ghost at frame ${j}, where it was`);
    expectPose(drawn.pose, jointPositions(clip, i), `figure at frame ${i}`);
    await shot(s.page, '81-ghost-actual');
    await s.page.uncheck('[data-testid="ghost-actual"]');
    await s.page.mouse.move(5, 5);
    await s.page.mouse.move(1, 1);
    const [i2, j2] = await hoverCell(120, 560);
    const again = await figureProbe(s.page);
    expectPose(again.ghost!, alignedOnto(jointPositions(clip, j2), jointPositions(clip, i2), again.joints), 'aligned again', 0.03);
    expect(s.problems).toEqual([]);
  });
});
