/**
 * Semaphore accuracy on synthetic renders (docs/gestures.md §9): every symbol × 5 scales ×
 * 5 positions × 3 noise levels × 2 skin tones, drawn from a second body model on a cluttered
 * background (bench/gestureScenes.ts), read by the nearest template of the Vitruvian model.
 * Prints the failures by kind, the confusion pairs, the time per scene, and last:
 * `semaphore accuracy: X %`.
 *
 *   npm run gestures-bench [-- --skin gaussian|backprojection] [--every N]
 *
 * `--every N` takes every N-th scene of the grid (a quick look); the full grid is the measure.
 */
import { loadFaceCascade } from '../src/gestures/faces';
import { GesturePipeline } from '../src/gestures/pipeline';
import { readSemaphore } from '../src/gestures/recogniser';
import { SEMAPHORE_SIGNS } from '../src/gestures/semaphore';
import type { SkinMethod } from '../src/gestures/skin';
import { buildSemaphoreTemplates } from '../src/gestures/templates';
import { loadOpencvNode, readFaceCascade } from '../src/node/gesturesNode';
import { renderScene, sceneGrid } from './gestureScenes';

const WIDTH = 640;
const HEIGHT = 480;

function option(name: string, fallback: string): string {
  const k = process.argv.indexOf(name);
  return k >= 0 && process.argv[k + 1] ? process.argv[k + 1]! : fallback;
}

const method = option('--skin', 'gaussian') as SkinMethod;
if (method !== 'gaussian' && method !== 'backprojection') {
  process.stderr.write(`gestures-bench: --skin expects gaussian or backprojection, got "${method}"\n`);
  process.exit(2);
}
const every = Math.max(1, Math.floor(Number(option('--every', '1'))) || 1);

const { cv } = await loadOpencvNode();
const pipeline = new GesturePipeline(cv, loadFaceCascade(cv, readFaceCascade()), WIDTH, HEIGHT, { detectEveryFrame: true, skin: { method } });
const templates = buildSemaphoreTemplates(pipeline);
const grid = sceneGrid(SEMAPHORE_SIGNS).filter((_, i) => i % every === 0);

let correct = 0;
const failures: Record<string, number> = {};
const confusion = new Map<string, number>();
const t0 = performance.now();
for (let i = 0; i < grid.length; i++) {
  const spec = grid[i]!;
  const frame = pipeline.process(renderScene(spec, WIDTH, HEIGHT).raster.rgba);
  let got: string;
  if (!frame.psi) {
    got = `(${frame.status})`;
    failures[frame.status] = (failures[frame.status] ?? 0) + 1;
  } else {
    const r = readSemaphore(frame.psi, templates);
    got = r.mirrored ? `${r.symbol} mirrored` : r.symbol;
    if (r.symbol === spec.symbol && !r.mirrored) correct++;
    else failures['wrong symbol'] = (failures['wrong symbol'] ?? 0) + 1;
  }
  if (got !== spec.symbol) {
    const key = `${spec.symbol} → ${got}`;
    confusion.set(key, (confusion.get(key) ?? 0) + 1);
  }
  if ((i + 1) % 500 === 0) process.stderr.write(`gestures-bench: ${i + 1}/${grid.length} scenes\n`);
}
const perScene = (performance.now() - t0) / grid.length;
pipeline.delete();

console.log(`skin model: ${method}; ${grid.length} scenes (${SEMAPHORE_SIGNS.length} symbols${every > 1 ? `, every ${every}th scene` : ''}), ${templates.length} templates`);
console.log(`time per scene (render + pipeline): ${perScene.toFixed(1)} ms`);
console.log(`failures: ${Object.entries(failures).map(([k, v]) => `${k} ${v}`).join(', ') || 'none'}`);
const pairs = [...confusion.entries()].sort((a, b) => b[1] - a[1]);
console.log(`confusion pairs (true → read: count): ${pairs.length ? pairs.map(([k, v]) => `${k}: ${v}`).join('; ') : 'none'}`);
console.log(`semaphore accuracy: ${((100 * correct) / grid.length).toFixed(1)} %`);
