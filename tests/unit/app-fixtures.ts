/**
 * Helpers of the page-state tests: a real CMU trial read as the parse worker reads it, and a
 * graph job whose worker (src/graph/host.ts) runs in this thread and whose tiles come from the
 * Node kernel.
 */
import { readFileSync } from 'node:fs';
import type { PageClip } from '../../src/app/clipData';
import { GraphJob, type GraphJobUpdate } from '../../src/app/graphJob';
import { DEFAULT_THRESHOLDS } from '../../src/graph/index';
import { serveGraph } from '../../src/graph/host';
import type { GraphReply, GraphRequest } from '../../src/graph/messages';
import { abortError } from '../../src/lib/workerClient';
import { parseAmc } from '../../src/mocap/amc';
import { parseAsf } from '../../src/mocap/asf';
import { clipFromAmc } from '../../src/mocap/clip';
import { loadSimilarityKernelNodeSync } from '../../src/node/kernelNode';
import { prepareClip } from '../../src/similarity/prepare';
import { tileShape, type TileRequest } from '../../src/similarity/tile';
import { dataPath } from '../dataDir';
import { InThreadWorker } from './inThreadWorker';

/** CMU trial `trial` (subject `subject`'s skeleton) as the page holds it, with id `trial`. */
export function loadPageClip(trial: string, subject: string): PageClip {
  const asf = dataPath('cmu', 'asf', `${subject}.asf`);
  const amc = dataPath('cmu', 'amc', `${trial}.amc`);
  const sk = parseAsf(readFileSync(asf, 'utf8'), asf);
  const clip = clipFromAmc(sk, parseAmc(readFileSync(amc, 'utf8'), sk, amc), trial);
  return { ...prepareClip(clip, 'amc', `${trial}.amc`, [`${subject}.asf`, `${trial}.amc`]), id: trial };
}

export type GraphWorker = InThreadWorker<GraphRequest, GraphReply>;

/** A graph job on an in-thread worker; `tileCount` counts the D/D* tiles it asked for. */
export function inThreadGraphJob(onUpdate: (u: GraphJobUpdate) => void) {
  const kernel = loadSimilarityKernelNodeSync();
  const workers: GraphWorker[] = [];
  let tiles = 0;
  const job = new GraphJob(onUpdate, DEFAULT_THRESHOLDS, {
    createWorker: () => { const w: GraphWorker = new InThreadWorker(serveGraph); workers.push(w); return w; },
    tiles: async (clip: PageClip, req: TileRequest, signal: AbortSignal) => {
      tiles++;
      if (signal.aborted) throw abortError();
      kernel.setState({ psi: clip.state.psi, twin: clip.state.twin, weights: clip.state.weights });
      const { rows, cols } = tileShape(req);
      const D = new Float32Array(rows * cols);
      const Dstar = new Float32Array(rows * cols);
      kernel.tile(req, D, Dstar);
      // As the pool would: the answer comes later.
      await new Promise((r) => setTimeout(r, 0));
      return { D, Dstar };
    },
  });
  return { job, workers, tileCount: () => tiles };
}

/** Resolves once `ready()` holds, checking every few milliseconds. */
export function until(ready: () => boolean): Promise<void> {
  return new Promise((resolve) => {
    const poll = () => (ready() ? resolve() : setTimeout(poll, 2));
    poll();
  });
}
