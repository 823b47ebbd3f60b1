/**
 * A corpus worker thread: analyses whole trials one at a time with a kernel of its own, whose
 * memory is kept from trial to trial (docs/corpus.md §3). Started by corpus.ts with
 * startModuleWorker; answers each trial with its record or its error.
 */
import { isMainThread, parentPort, workerData } from 'node:worker_threads';
import { InputError } from '../mocap/errors';
import type { TrialRecord } from './corpusOutput';
import type { CorpusTrial } from './corpusFiles';
import { createKernelEngine, type DistanceEngine } from './engine';
import { loadAsfAmc, loadBvh } from './loadInput';
import { analyzeTrial, type TrialOptions } from './trial';

export const CORPUS_WORKER_ROLE = 'corpus-worker';

export interface TrialJob {
  id: number;
  trial: CorpusTrial;
  options: TrialOptions;
}

export type TrialAnswer = { id: number; record: TrialRecord };

function message(e: unknown): string {
  if (e instanceof InputError) return e.message;
  const m = e instanceof Error ? e.message : String(e);
  return m.split('\n')[0]!;
}

/** One trial to its record (or its error record); never throws. */
export async function analyzeCorpusTrial(t: CorpusTrial, options: TrialOptions, engine: DistanceEngine): Promise<TrialRecord> {
  const t0 = performance.now();
  const head = { trial: t.trial, file: t.file };
  if (t.problem) return { ...head, error: t.problem };
  try {
    const timings: Record<string, number> = {};
    const loaded = t.bvh ? loadBvh(t.bvh, { from: options.from, to: options.to }) : await loadAsfAmc(t.asf!, t.amc!);
    timings.parse_ms = performance.now() - t0;
    const a = await analyzeTrial(loaded, options, engine, timings);
    timings.total_ms = performance.now() - t0;
    const r = a.report as { framesUsed: number; fps: number; symmetricFraction: number; classification: TrialRecord['classification']; motifs: TrialRecord['motifs']; graph: { nodes: unknown[]; edges: unknown[] } };
    const round = (x: number) => Math.round(x * 10) / 10;
    return {
      ...head,
      frames: r.framesUsed,
      fps: r.fps,
      classification: r.classification,
      motifs: r.motifs,
      symmetricFraction: r.symmetricFraction,
      graph: { nodes: r.graph.nodes.length, edges: r.graph.edges.length },
      timings: Object.fromEntries(Object.entries(timings).map(([k, v]) => [k, round(v)])),
    };
  } catch (e) {
    return { ...head, error: message(e) };
  }
}

if (!isMainThread && (workerData as { role?: string } | null)?.role === CORPUS_WORKER_ROLE && parentPort) {
  const port = parentPort;
  const engine = createKernelEngine();
  let queue: Promise<void> = Promise.resolve();
  port.on('message', (job: TrialJob) => {
    queue = queue.then(async () => {
      const record = await analyzeCorpusTrial(job.trial, job.options, engine);
      port.postMessage({ id: job.id, record } satisfies TrialAnswer);
    });
  });
}
