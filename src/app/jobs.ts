/**
 * The page's side of the parse worker, through the one worker client (docs/architecture.md §3):
 * progress to a callback, replies as promises. A failed file rejects with an InputError (file,
 * line, problem); so does a worker that cannot start or crashes, named after the worker.
 */
import { InputError } from '../mocap/errors';
import type { ParseReply, ParseRequest } from '../mocap/messages';
import type { ParsedClip } from '../mocap/parsedClip';
import { WorkerClient, isAbortError, type Unnumbered, type WorkerLike } from '../lib/workerClient';

type ClipReply = Extract<ParseReply, { type: 'clip' }>;
type SkeletonReply = Extract<ParseReply, { type: 'skeleton' }>;

function parseWorker(): WorkerLike {
  return new Worker(new URL('../../workers/parse.worker.ts', import.meta.url), { type: 'module', name: 'parse' });
}

export class ParseJobs {
  private readonly client: WorkerClient<ParseRequest, ParseReply>;

  constructor(private readonly onProgress: (file: string, fraction: number) => void, createWorker: () => WorkerLike = parseWorker) {
    this.client = new WorkerClient<ParseRequest, ParseReply>(createWorker, {
      name: 'parse worker',
      progress: (r) => r.type === 'progress',
      failure: (r) => (r.type === 'error' ? new InputError(r.file, r.line, r.problem) : null),
    });
  }

  private async send<A extends ParseReply>(req: Unnumbered<ParseRequest>): Promise<A> {
    try {
      return await this.client.request<A>(req, { onProgress: (r) => { if (r.type === 'progress') this.onProgress(r.file, r.fraction); } });
    } catch (err) {
      if (err instanceof InputError || isAbortError(err)) throw err;
      // The worker itself failed (it could not start, or crashed): every pending file says so.
      throw new InputError('parse worker', 0, err instanceof Error ? err.message : String(err));
    }
  }

  async clip(req: Unnumbered<Extract<ParseRequest, { type: 'amc' | 'bvh' | 'synth' }>>): Promise<ParsedClip> {
    return (await this.send<ClipReply>(req)).clip;
  }

  async skeleton(file: File): Promise<{ file: string; bones: number }> {
    const r = await this.send<SkeletonReply>({ type: 'asf', file });
    return { file: r.file, bones: r.bones };
  }

  dispose(): void {
    this.client.terminate();
  }
}
