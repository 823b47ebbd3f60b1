/**
 * Motion-graph bench: analyzeMotion (classification + motifs + graph) on 5000-frame clips at
 * 120 fps, from full D and D* already in memory. Timed: everything analyzeMotion does — reading
 * the plot at 60 fps (subsampling D and D*), stillness, symmetric poses, turning points,
 * ridges, motifs, classification, key states, clustering, paths, mirrors, names, layout.
 * Not timed: parsing, Ψ and computing D/D* (the kernels' bench measures those).
 *
 * Clips: synthetic walking and side kicks (always), the first 5000 frames of CMU 135_02 (a
 * karate kata, the most varied real trial) when the data folder is there. The last line is
 * the slowest of them. Median of 3 runs after one warm-up run.
 */
import { existsSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { analyzeMotion } from '../src/graph/index';
import { analysisInput } from '../src/graph/input';
import { selectFrames } from '../src/mocap/state';
import { fullMatrices, loadSynth, loadTrialState } from './graphData';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const DATA = process.env.PP_DATA_DIR ? resolve(process.env.PP_DATA_DIR) : join(ROOT, '..', 'shared', 'data');
const N = 5000;
const log = (s = '') => process.stdout.write(s + '\n');

interface Case { name: string; D: Float32Array; Dstar: Float32Array; n: number; fps: number }

function cases(): Case[] {
  const out: Case[] = [];
  for (const name of ['walking', 'side-kicks']) {
    const m = loadSynth(name, { duration: N / 120 + 0.01 });
    const state = selectFrames(m.state, 0, Math.min(N, m.n));
    const { D, Dstar } = fullMatrices(state);
    out.push({ name: `synthetic ${name}`, D, Dstar, n: state.nFrames, fps: state.fps });
  }
  if (existsSync(join(DATA, 'cmu', 'amc', '135_02.amc'))) {
    const state = selectFrames(loadTrialState(DATA, '135_02'), 0, N);
    const { D, Dstar } = fullMatrices(state);
    out.push({ name: 'CMU 135_02 (kata)', D, Dstar, n: state.nFrames, fps: state.fps });
  } else {
    log(`(no CMU data at ${DATA}: real-clip case skipped)`);
  }
  return out;
}

let worst = 0;
for (const c of cases()) {
  const input = analysisInput(c, { frameOffset: 1, frameStep: 1 });
  analyzeMotion(input);
  const times: number[] = [];
  let summary = '';
  for (let r = 0; r < 3; r++) {
    const t0 = performance.now();
    const a = analyzeMotion(input);
    times.push(performance.now() - t0);
    summary = `${a.classification.labels.join('+') || '(none)'}, ${a.graph.nodes.length} states, ${a.graph.edges.length} paths, ${a.motifs.length} motifs`;
  }
  times.sort((x, y) => x - y);
  const ms = times[1]!;
  worst = Math.max(worst, ms);
  log(`  ${c.name.padEnd(22)} ${c.n} frames @ ${c.fps} fps: ${ms.toFixed(0)} ms  (${summary})`);
}
log(`graph: classification + graph for ${N} frames: ${worst.toFixed(0)} ms`);
