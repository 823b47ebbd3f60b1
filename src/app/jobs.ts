/**
 * The page's side of the parse worker: one request at a time, progress to a callback, replies
 * as promises. A failed file rejects with an InputError (file, line, problem).
 */
import { InputError } from '../mocap/errors';
import type { ParseReply, ParseRequest, ParsedClip } from './clipData';

type Pending = { resolve: (v: ParsedClip | { file: string; bones: number }) => void; reject: (e: Error) => void };
type Without<T> = T extends unknown ? Omit<T, 'id'> : never;

export class ParseJobs {
  private readonly worker: Worker;
  private readonly pending = new Map<number, Pending>();
  private nextId = 1;

  constructor(private readonly onProgress: (file: string, fraction: number) => void) {
    this.worker = new Worker(new URL('../../workers/parse.worker.ts', import.meta.url), { type: 'module', name: 'parse' });
    this.worker.onmessage = (ev: MessageEvent<ParseReply>) => this.receive(ev.data);
    this.worker.onerror = (ev) => {
      // A worker that cannot even start (e.g. a failed import) fails every pending job.
      const err = new InputError('parse worker', 0, ev.message || 'the parser could not start');
      for (const p of this.pending.values()) p.reject(err);
      this.pending.clear();
    };
  }

  private receive(m: ParseReply): void {
    const p = this.pending.get(m.id);
    if (!p) return;
    if (m.type === 'progress') { this.onProgress(m.file, m.fraction); return; }
    this.pending.delete(m.id);
    if (m.type === 'clip') p.resolve(m.clip);
    else if (m.type === 'skeleton') p.resolve({ file: m.file, bones: m.bones });
    else p.reject(new InputError(m.file, m.line, m.problem));
  }

  private send<T>(req: Without<ParseRequest>): Promise<T> {
    const id = this.nextId++;
    return new Promise<T>((resolve, reject) => {
      this.pending.set(id, { resolve: resolve as Pending['resolve'], reject });
      this.worker.postMessage({ ...req, id });
    });
  }

  clip(req: Without<Extract<ParseRequest, { type: 'amc' | 'bvh' | 'synth' }>>): Promise<ParsedClip> {
    return this.send<ParsedClip>(req);
  }

  skeleton(file: File): Promise<{ file: string; bones: number }> {
    return this.send({ type: 'asf', file });
  }

  dispose(): void {
    this.worker.terminate();
  }
}
