/**
 * Driving a figure to a target (docs/synthesis.md §4–6): 3 m away in five directions, within
 * 0.5 m in at most 30 s in at least 4 of 5 seeded runs, read off the written clip's root track;
 * playback that does not pop (per-frame joint-angle jumps at transitions, foot skating, each
 * within 1.5× the source clip's own); written AMC and BVH that the project's parsers read back
 * to the played frames.
 */
import { describe, expect, it } from 'vitest';
import { parseAmc } from '../../src/mocap/amc';
import { parseBvh } from '../../src/mocap/bvh';
import { clipFromAmc } from '../../src/mocap/clip';
import { bodyState } from '../../src/mocap/state';
import type { Clip } from '../../src/mocap/types';
import { buildSynthesisModel, footSkate, synthesisSource, writeAmc, writeBvh } from '../../src/synthesis';
import { graphOfClip } from '../../src/cli/synthesisGraph';
import { drive, material, sourceMeasures, targetOf, transitionJump, type Drive } from './synthesis-fixtures';
import { describeData, readData } from '../dataDir';

const RUNS = 5;

function fiveDrives(name: string, maxTurnDeg: number): Drive[] {
  const { model } = material(name);
  return Array.from({ length: RUNS }, (_, k) => drive(model, targetOf(k, RUNS), { seed: k + 1, maxTurnDeg }));
}

function checkClip(name: string, maxTurnDeg: number): void {
  let drives: Drive[] = [];
  it(`${name}, max turn ${maxTurnDeg}°: reaches a target 3 m away within 0.5 m in ≤ 30 s in ≥ 4 of 5 runs`, () => {
    drives = fiveDrives(name, maxTurnDeg);
    const reached = drives.filter((d) => d.reachedAt_s !== null && d.reachedAt_s <= 30);
    expect(reached.length, `closest: ${drives.map((d) => d.closest_m.toFixed(2)).join(', ')} m`).toBeGreaterThanOrEqual(4);
    // The controller's own account agrees with the clip.
    for (const d of drives) expect(d.rec.status.reached).toBe(d.reachedAt_s !== null);
  });

  it(`${name}, max turn ${maxTurnDeg}°: joint-angle jumps at transitions within 1.5× the source's own`, () => {
    const src = sourceMeasures(material(name));
    for (const d of drives) {
      expect(d.rec.transitions.length).toBeGreaterThan(0);
      expect(transitionJump(d.rec)).toBeLessThanOrEqual(1.5 * src.jump);
    }
  });

  it(`${name}, max turn ${maxTurnDeg}°: foot skating within 1.5× the source clip's own`, () => {
    // The source clip's own share, over the whole recording as recorded, on its floor; the figure
    // walks on the same floor. A clip whose own share is 0 (its feet never slide) allows none:
    // 1.5 × 0 is 0, and the walk must not skate on a single frame — the synthesis would be the
    // only cause.
    const src = sourceMeasures(material(name));
    for (const d of drives) expect(footSkate(d.rec.clip, { floorY: src.floor })).toBeLessThanOrEqual(1.5 * src.skate + 1e-12);
  });
}

/** A written file read back plays the same: Ψ and the root track agree to 1e-6. */
function expectSamePlay(played: Clip, back: Clip): void {
  const a = bodyState(played);
  const b = bodyState(back);
  let worst = 0;
  for (let k = 0; k < a.psi.length; k++) worst = Math.max(worst, Math.abs(a.psi[k]! - b.psi[k]!));
  expect(worst).toBeLessThan(1e-6);
  for (let k = 0; k < a.rootXZ.length; k++) expect(Math.abs(a.rootXZ[k]! - b.rootXZ[k]!)).toBeLessThan(1e-6);
}

describe('the synthesiser\'s walk with turns, the pure controller (no added turn)', () => {
  checkClip('walking-turns', 0);

  it('writes AMC that parses back (the project\'s own parser) to the played frames: Ψ to 1e-6', () => {
    const { asf, model } = material('walking-turns');
    const d = drive(model, [2, 2], { seed: 1, maxTurnDeg: 0 }, 4);
    const text = writeAmc(d.rec.clip, asf);
    const back = clipFromAmc(asf, parseAmc(text, asf, 'synthesized.amc'), 'back');
    expect(back.nFrames).toBe(d.rec.clip.nFrames);
    expectSamePlay(d.rec.clip, back);
  });

  it('writes BVH that parses back to the same Ψ and root track to 1e-6', () => {
    const { model } = material('walking-turns');
    const d = drive(model, [-2, 1], { seed: 2, maxTurnDeg: 0 }, 4);
    const back = parseBvh(writeBvh(d.rec.clip), 'synthesized.bvh').clip;
    expect(back.nFrames).toBe(d.rec.clip.nFrames);
    expect(bodyState(back).joints).toEqual(bodyState(d.rec.clip).joints);
    expectSamePlay(d.rec.clip, back);
  });
});

describe('the synthesiser\'s walk with turns, with the default turn limit', () => {
  checkClip('walking-turns', 15);
});

describeData('a BVH recording (16_15, Daz release) drives and writes BVH that reads back', () => {
  it('keeps its own hierarchy: Ψ and the root track of the written file equal the played frames to 1e-6', () => {
    const src = parseBvh(readData('cmu', 'bvh', '16_15.daz.bvh'), '16_15.daz.bvh').clip;
    const state = bodyState(src);
    const model = buildSynthesisModel(synthesisSource(src, state), graphOfClip(src, state));
    const d = drive(model, [1, 2], { seed: 1 }, 4);
    const back = parseBvh(writeBvh(d.rec.clip), 'synthesized.bvh').clip;
    expect(back.nFrames).toBe(d.rec.clip.nFrames);
    expect(back.joints.map((j) => j.name)).toEqual(src.joints.map((j) => j.name));
    expectSamePlay(d.rec.clip, back);
  });
});

describeData('real walking and karate with the default turn limit (15°)', () => {
  for (const trial of ['07_03', '16_15', '131_01']) checkClip(trial, 15);
  checkClip('135_09', 15);
});
