/**
 * `npm run analyze -- --corpus DIR --out results.jsonl [--jobs N] [--shard I/N] [--resume]`
 * (docs/corpus.md): every trial under DIR, `--jobs` at a time in worker threads, one output
 * line per trial written the moment it is done. A bad file is one error line; the run goes on.
 */
import { statSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { extname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { Worker } from 'node:worker_threads';
import { prepareModuleWorker, startModuleWorker } from '../node/moduleWorker';
import type { AnalyzeArgs } from './args';
import { findTrials, shardOf, type CorpusTrial } from './corpusFiles';
import { finishedFiles, OutputFile, type TrialRecord } from './corpusOutput';
import { CORPUS_WORKER_ROLE, type TrialAnswer, type TrialJob } from './corpusWorker';
import { createProgress, type ProgressSink } from './progress';
import type { TrialOptions } from './trial';

/** corpusWorker.ts under tsx or vitest, corpusWorker.js once compiled. */
const WORKER_URL = new URL(`./corpusWorker${extname(fileURLToPath(import.meta.url))}`, import.meta.url).href;

export interface CorpusSummary {
  /** Trials in the folder (all shards). */
  found: number;
  /** This shard's. */
  inShard: number;
  /** Already in the output (--resume). */
  skipped: number;
  analysed: number;
  errors: number;
}

/** This run's trials: the shard's share, minus those already in the output when resuming. */
export function plannedTrials(args: Pick<AnalyzeArgs, 'corpus' | 'shard' | 'resume' | 'out'>): { all: CorpusTrial[]; shard: CorpusTrial[]; todo: CorpusTrial[] } {
  const root = resolve(args.corpus!);
  const all = findTrials(root);
  const shard = args.shard ? all.filter((t) => shardOf(t.file, args.shard!.count) === args.shard!.index) : all;
  const done = args.resume ? finishedFiles(args.out!) : new Set<string>();
  return { all, shard, todo: shard.filter((t) => !done.has(t.file)) };
}

export async function runCorpus(args: AnalyzeArgs, sink: ProgressSink | null): Promise<CorpusSummary> {
  const { all, shard, todo } = plannedTrials(args);
  const options: TrialOptions = { step: args.step, thetaHalf: args.thetaHalf, thetaSymmetric: args.thetaSymmetric };
  const out = new OutputFile(args.out!, args.resume);
  const progress = sink ? createProgress(todo.length, sink) : null;
  const summary: CorpusSummary = { found: all.length, inShard: shard.length, skipped: shard.length - todo.length, analysed: 0, errors: 0 };
  const write = (r: TrialRecord) => {
    out.write(r);
    summary.analysed++;
    if (r.error !== undefined) summary.errors++;
    progress?.tick(r.trial, r.timings?.total_ms ?? 0, r.error);
  };
  // Trials that cannot start (an AMC without a skeleton) need no worker.
  const runnable = todo.filter((t) => {
    if (t.problem) write({ trial: t.trial, file: t.file, error: t.problem });
    return !t.problem;
  });
  // Largest files first: the last trial to finish is then a short one.
  const size = (t: CorpusTrial) => { try { return statSync(t.amc ?? t.bvh!).size; } catch { return 0; } };
  const queue = runnable.map((t) => ({ t, bytes: size(t) })).sort((a, b) => b.bytes - a.bytes).map((x) => x.t);
  const jobs = Math.max(1, Math.min(args.jobs ?? availableParallelism(), queue.length));
  let nextId = 1;
  try {
    if (queue.length > 0) await prepareModuleWorker(WORKER_URL);
    await Promise.all(Array.from({ length: queue.length > 0 ? jobs : 0 }, () => drain(queue, options, () => nextId++, write)));
  } finally {
    progress?.finish();
    out.close();
  }
  return summary;
}

/**
 * One worker thread taking trials off the shared queue until it is empty. A worker that dies
 * (out of memory, a crash in native code) costs its trial an error line and is replaced.
 */
async function drain(queue: CorpusTrial[], options: TrialOptions, id: () => number, write: (r: TrialRecord) => void): Promise<void> {
  let worker: Worker | null = null;
  let pending: { job: TrialJob; resolve: () => void } | null = null;
  const start = () => {
    const w = startModuleWorker(WORKER_URL, { role: CORPUS_WORKER_ROLE }, { bundle: true });
    w.on('message', (a: TrialAnswer) => {
      if (!pending || a.id !== pending.job.id) return;
      const p = pending;
      pending = null;
      write(a.record);
      p.resolve();
    });
    const died = (why: string) => {
      if (worker === w) worker = null;
      if (!pending) return;
      const p = pending;
      pending = null;
      write({ trial: p.job.trial.trial, file: p.job.trial.file, error: `analysis worker stopped: ${why}` });
      p.resolve();
    };
    w.on('error', (e) => died(e instanceof Error ? e.message : String(e)));
    w.on('exit', (code) => died(`exit code ${code}`));
    return w;
  };
  try {
    for (let t = queue.shift(); t; t = queue.shift()) {
      worker ??= start();
      const job: TrialJob = { id: id(), trial: t, options };
      await new Promise<void>((resolve) => {
        pending = { job, resolve };
        worker!.postMessage(job);
      });
    }
  } finally {
    const w = worker as Worker | null;
    if (w) {
      w.removeAllListeners('exit');
      await w.terminate();
    }
  }
}
