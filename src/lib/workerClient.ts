/**
 * One typed client for a worker: every page-side (or Node-side) talker to a worker uses it, so
 * request ids, the pending map, progress, failures, cancelling and transfer lists are written
 * once (docs/architecture.md §3).
 *
 *   const parse = new WorkerClient<ParseRequest, ParseReply>(() => new Worker(url, { type: 'module' }), {
 *     name: 'parse worker',
 *     progress: (r) => r.type === 'progress',
 *     failure: (r) => (r.type === 'error' ? new InputError(r.file, r.line, r.problem) : null),
 *     cancel: (id) => ({ type: 'cancel', id }),
 *   });
 *   const clip = await parse.request({ type: 'bvh', file }, { onProgress: (r) => bar(r.fraction), signal });
 *
 * A protocol is a pair of message unions. Requests that expect an answer carry `id` (the client
 * sets it); every reply to them carries the same `id`. A reply is either progress (passed to the
 * request's `onProgress`), a failure (rejects) or the answer (resolves). Replies with no pending
 * request (streams, notices) go to `onMessage` listeners. A worker that fails to start or
 * crashes rejects everything pending with one error and is started again on the next request.
 *
 * Pure: no DOM beyond the Worker-like object it is handed, so Node's worker_threads (adapted)
 * and tests' fake workers fit too.
 */

/**
 * What the client reads of a worker's events: a message's `data`, an error's `message` (the
 * browser's MessageEvent and ErrorEvent fit, and so do plain objects from adapters and tests).
 */
export interface WorkerEventLike {
  readonly data?: unknown;
  readonly message?: string;
  readonly error?: unknown;
  preventDefault?(): void;
}

/** What the client needs of a worker: the browser's Worker and an adapted worker_threads Worker fit. */
export interface WorkerLike {
  postMessage(message: unknown, transfer: Transferable[]): void;
  addEventListener(type: 'message' | 'error' | 'messageerror', listener: (e: WorkerEventLike) => void): void;
  terminate(): void;
}

/**
 * The worker side of a protocol, independent of the worker API: a browser worker's `self` and
 * Node's `parentPort` (adapted) both fit, and so does a test's in-thread pair.
 */
export interface HostPort<In, Out> {
  post(message: Out, transfer?: Transferable[]): void;
  listen(handler: (message: In) => void): void;
}

/** A request message before the client gives it its id. */
export type Unnumbered<T> = T extends unknown ? Omit<T, 'id'> : never;

export interface WorkerClientOptions<Rep> {
  /** For messages: "the parse worker failed: …". */
  name: string;
  /** A reply that reports progress on a request rather than answering it. */
  progress?: (reply: Rep) => boolean;
  /** The error a failure reply stands for, or null when the reply is not one. */
  failure?: (reply: Rep) => Error | null;
  /** The message that tells the worker to stop request `id` (when its signal aborts). */
  cancel?: (id: number) => unknown;
  /**
   * Called once when the worker fails to start or crashes, after everything pending has been
   * rejected. A client whose worker holds state it cannot rebuild (a loaded kernel) stops
   * using it here; otherwise the next message starts a fresh worker.
   */
  onCrash?: (error: Error) => void;
}

/** A request on its way: its id (for a stream or a cancel message of the caller's own) and its answer. */
export interface SentRequest<A> {
  id: number;
  reply: Promise<A>;
}

export interface RequestOptions<Rep> {
  transfer?: Transferable[];
  signal?: AbortSignal;
  onProgress?: (reply: Rep) => void;
}

/** The error an aborted request rejects with: a DOMException named AbortError where there is one. */
export function abortError(message = 'aborted'): Error {
  if (typeof DOMException === 'function') return new DOMException(message, 'AbortError');
  const e = new Error(message);
  e.name = 'AbortError';
  return e;
}

export function isAbortError(e: unknown): boolean {
  return typeof e === 'object' && e !== null && (e as { name?: unknown }).name === 'AbortError';
}

interface Pending<Rep> {
  resolve: (r: Rep) => void;
  reject: (e: unknown) => void;
  onProgress?: (r: Rep) => void;
  signal?: AbortSignal;
  onAbort?: () => void;
}

export class WorkerClient<Req, Rep extends { id?: number }> {
  private worker: WorkerLike | null = null;
  private readonly pending = new Map<number, Pending<Rep>>();
  private readonly listeners = new Set<(reply: Rep) => void>();
  private nextId = 1;

  constructor(private readonly create: () => WorkerLike, private readonly opts: WorkerClientOptions<Rep>) {}

  /** Requests waiting for their answer. */
  get pendingCount(): number {
    return this.pending.size;
  }

  /** Whether the worker has been started (and not terminated or crashed since). */
  get started(): boolean {
    return this.worker !== null;
  }

  /** Sends `message` with a fresh id; resolves with its answer, rejects with its failure. */
  request<A extends Rep = Rep>(message: Unnumbered<Req>, options: RequestOptions<Rep> = {}): Promise<A> {
    return this.send<A>(message, options).reply;
  }

  /**
   * As `request`, and also says which id the message got: for callers that tell the worker
   * about the request later themselves (a cancel that must wait for the worker's answer, as the
   * similarity pool's, which starts nothing new until every part has stopped).
   */
  send<A extends Rep = Rep>(message: Unnumbered<Req>, options: RequestOptions<Rep> = {}): SentRequest<A> {
    const { signal, transfer = [], onProgress } = options;
    const id = this.nextId++;
    if (signal?.aborted) return { id, reply: Promise.reject(abortError()) };
    const reply = new Promise<A>((resolve, reject) => {
      const p: Pending<Rep> = { resolve: resolve as (r: Rep) => void, reject, onProgress, signal };
      if (signal) {
        p.onAbort = () => {
          if (!this.pending.delete(id)) return;
          const stop = this.opts.cancel?.(id);
          if (stop !== undefined && this.worker) this.worker.postMessage(stop, []);
          reject(abortError());
        };
        signal.addEventListener('abort', p.onAbort, { once: true });
      }
      this.pending.set(id, p);
      try {
        this.ensure().postMessage({ ...message, id }, transfer);
      } catch (e) {
        this.settle(id);
        reject(e);
      }
    });
    return { id, reply };
  }

  /** Sends a message that expects no answer (a stream's parts, a notice). */
  post(message: Req, transfer: Transferable[] = []): void {
    this.ensure().postMessage(message, transfer);
  }

  /** Calls `listener` with every reply that answers no pending request; returns the unsubscribe. */
  onMessage(listener: (reply: Rep) => void): () => void {
    this.listeners.add(listener);
    return () => { this.listeners.delete(listener); };
  }

  /** Stops the worker; whatever is pending rejects with an AbortError. */
  terminate(reason = `${this.opts.name} stopped`): void {
    const w = this.worker;
    this.worker = null;
    w?.terminate();
    this.failAll(abortError(reason));
  }

  private ensure(): WorkerLike {
    if (this.worker) return this.worker;
    const w = this.create();
    w.addEventListener('message', (ev) => { if (this.worker === w) this.receive(ev.data as Rep); });
    const crash = (ev: WorkerEventLike) => {
      ev.preventDefault?.();
      if (this.worker !== w) return;
      this.worker = null;
      w.terminate();
      const err = new Error(`the ${this.opts.name} failed: ${ev.message || 'it could not start'}`);
      this.failAll(err);
      this.opts.onCrash?.(err);
    };
    w.addEventListener('error', crash);
    w.addEventListener('messageerror', () => crash({ message: 'a message could not be read' }));
    this.worker = w;
    return w;
  }

  private receive(reply: Rep): void {
    const id = reply.id;
    const p = id === undefined ? undefined : this.pending.get(id);
    if (!p) {
      for (const l of [...this.listeners]) l(reply);
      return;
    }
    if (this.opts.progress?.(reply)) { p.onProgress?.(reply); return; }
    this.settle(id!);
    const err = this.opts.failure?.(reply) ?? null;
    if (err) p.reject(err); else p.resolve(reply);
  }

  private settle(id: number): void {
    const p = this.pending.get(id);
    if (!p) return;
    this.pending.delete(id);
    if (p.onAbort) p.signal?.removeEventListener('abort', p.onAbort);
  }

  private failAll(err: Error): void {
    const all = [...this.pending.keys()];
    for (const id of all) {
      const p = this.pending.get(id)!;
      this.settle(id);
      p.reject(err);
    }
  }
}
