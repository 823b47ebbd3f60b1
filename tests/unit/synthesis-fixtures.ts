/**
 * Shared helpers of the synthesis tests: a clip (the synthesiser's or a real CMU trial, read
 * through the project's parsers), its motion graph as the analysis builds it, and the synthesis
 * model on it; drives toward targets and what they measure, from the written clip itself.
 */
import { join } from 'node:path';
import { parseAsf, type AsfSkeleton } from '../../src/mocap/asf';
import { parseAmc } from '../../src/mocap/amc';
import { clipFromAmc } from '../../src/mocap/clip';
import { bodyState } from '../../src/mocap/state';
import { synthesize } from '../../src/mocap/synth';
import type { Clip } from '../../src/mocap/types';
import { graphOfClip } from '../../src/cli/synthesisGraph';
import { asfFor } from '../../bench/graphData';
import {
  buildSynthesisModel, createSynthesisController, floorHeight, footSkate, maxTransitionJumpDeg, recordSynthesis,
  sourceMaxJumpDeg, synthesisSource, type ControllerOptions, type SynthesisModel, type SynthesisRecording,
} from '../../src/synthesis';
import { DATA_DIR, readData } from '../dataDir';

export interface Material { clip: Clip; asf: AsfSkeleton; model: SynthesisModel }

const cache = new Map<string, Material>();

/** A gallery motion (by name) or a real trial (by CMU stem), with its graph and model; cached per run. */
export function material(name: string): Material {
  const hit = cache.get(name);
  if (hit) return hit;
  let asfText: string;
  let amcText: string;
  try {
    const s = synthesize(name);
    asfText = s.asf;
    amcText = s.amc;
  } catch {
    asfText = readData('cmu', 'asf', asfFor(name));
    amcText = readData('cmu', 'amc', `${name}.amc`);
  }
  const asf = parseAsf(asfText, join(DATA_DIR, `${name}.asf`));
  const clip = clipFromAmc(asf, parseAmc(amcText, asf, `${name}.amc`), name);
  const state = bodyState(clip);
  const model = buildSynthesisModel(synthesisSource(clip, state), graphOfClip(clip, state));
  const m = { clip, asf, model };
  cache.set(name, m);
  return m;
}

/** The target of run k of n: 3 m from the start, directions spread round the circle. */
export function targetOf(k: number, n: number, distance = 3): [number, number] {
  const a = (2 * Math.PI * k) / n + 0.3;
  return [distance * Math.sin(a), distance * Math.cos(a)];
}

export interface Drive {
  rec: SynthesisRecording;
  /** Closest the root came to the target in the written clip (metres), and when (seconds). */
  closest_m: number;
  reachedAt_s: number | null;
}

/** Drives from the origin (facing +z) toward `target` for 30 s, and reads the result off the written clip's root track. */
export function drive(model: SynthesisModel, target: [number, number], options: Partial<ControllerOptions>, seconds = 30): Drive {
  const c = createSynthesisController(model, options);
  c.reset([0, 0], 0, options.seed ?? 1);
  c.setTarget(target[0], target[1]);
  const rec = recordSynthesis(c, { seconds });
  const clip = rec.clip;
  const s = clip.metresPerUnit;
  let closest = Infinity;
  let reachedAt: number | null = null;
  for (let f = 0; f < clip.nFrames; f++) {
    const d = Math.hypot(clip.rootPosition[3 * f]! * s - target[0], clip.rootPosition[3 * f + 2]! * s - target[1]);
    closest = Math.min(closest, d);
    if (reachedAt === null && d <= 0.5) reachedAt = f / clip.fps;
  }
  return { rec, closest_m: closest, reachedAt_s: reachedAt };
}

/** The largest per-frame joint-angle jump (degrees) over the frames around each transition of a drive. */
export function transitionJump(rec: SynthesisRecording): number {
  return maxTransitionJumpDeg(rec.clip, rec.transitions);
}

/**
 * The source's own measures: the largest jump within its kept paths, and foot skating over the
 * whole clip as recorded, on its floor.
 */
export function sourceMeasures(m: Material): { jump: number; skate: number; floor: number } {
  const floor = floorHeight(m.clip);
  return { jump: sourceMaxJumpDeg(m.model), skate: footSkate(m.clip, { floorY: floor }), floor };
}
