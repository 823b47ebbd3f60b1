/**
 * Synthesis throughput (docs/synthesis.md §6): how much faster than real time the controller
 * chooses paths and the player makes blended frames, on the synthesiser's walk with turns driven
 * toward a target that keeps moving. Ratios to real time (the clip's own frame rate), measured in
 * one process; the machine is shared, so only the ratios mean something. The last line is the
 * blended frames' ratio to real time.
 *
 *   npx tsx bench/synthesis.ts
 */
import { clipFromSynth, synthesize } from '../src/mocap/synth';
import { bodyState } from '../src/mocap/state';
import { buildSynthesisModel, createSynthesisController, MarkovWalk, seededRandom, synthesisSource } from '../src/synthesis';
import { graphOfClip } from '../src/cli/synthesisGraph';

const log = (s = '') => process.stdout.write(s + '\n');

const clip = clipFromSynth(synthesize('walking-turns'));
const state = bodyState(clip);
const t0 = performance.now();
const model = buildSynthesisModel(synthesisSource(clip, state), graphOfClip(clip, state));
const buildMs = performance.now() - t0;

/** Runs fn(k) for k = 0, 1, … until minMs have passed; the count per second. */
function rate(fn: (k: number) => void, minMs = 1500): number {
  for (let k = 0; k < 50; k++) fn(k);
  let n = 0;
  const start = performance.now();
  let t = start;
  do { fn(n++); if ((n & 63) === 0) t = performance.now(); } while (t - start < minMs);
  return n / ((performance.now() - start) / 1000);
}

// 1. Controller steps: a path chosen from its row of P (with the steering turns), no frames.
const walk = new MarkovWalk(model, seededRandom(1), { maxTurnDeg: 15 });
walk.reset({ x: 0, z: 0, heading: 0 });
const meanPath_s = model.paths.reduce((s, p) => s + p.duration_s, 0) / model.paths.length;
const stepsPerS = rate((k) => {
  walk.target = [walk.pose.x + 3 * Math.sin(k / 9), walk.pose.z + 3 * Math.cos(k / 13)];
  walk.next();
});

// 2. Blended frames: the whole controller, frame by frame (placement, slerp blends, foot lock).
const c = createSynthesisController(model, { seed: 1 });
let frame = c.step();
const framesPerS = rate((k) => {
  if (k % 600 === 0) c.setTarget(frame.root[0]! + 3 * Math.sin(k), frame.root[2]! + 3 * Math.cos(k));
  frame = c.step();
}, 2000);

log(`synthesis on ${clip.name}: ${model.paths.length} paths (mean ${meanPath_s.toFixed(2)} s), model built in ${buildMs.toFixed(0)} ms (graph included)`);
log(`  controller steps  ${(stepsPerS / 1e3).toFixed(1)} k/s = ${(stepsPerS * meanPath_s).toFixed(0)}× real time (one step per path played)`);
log(`  blended frames    ${(framesPerS / 1e3).toFixed(1)} k/s at ${clip.fps} fps`);
log(`synthesis controller steps vs real time: ${(stepsPerS * meanPath_s).toFixed(0)}`);
log(`synthesis blended frames vs real time: ${(framesPerS / clip.fps).toFixed(1)}`);
