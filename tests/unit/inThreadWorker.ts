/**
 * A worker in this thread for the page's worker clients: the host (a serveX function) gets a
 * port, messages cross as the browser would carry them (structured clone, one macrotask later,
 * transferred buffers detached on the sending side).
 */
import type { HostPort, WorkerLike, WorkerEventLike } from '../../src/lib/workerClient';

export class InThreadWorker<In, Out> implements WorkerLike {
  terminated = false;
  /** Messages the page sent, in order (after cloning). */
  readonly received: In[] = [];
  private readonly handlers: Record<'message' | 'error' | 'messageerror', ((e: WorkerEventLike) => void)[]> = { message: [], error: [], messageerror: [] };
  private host: ((m: In) => void) | null = null;

  constructor(serve: (port: HostPort<In, Out>) => void) {
    serve({
      post: (m, transfer) => {
        const data = structuredClone(m, { transfer: transfer ?? [] });
        setTimeout(() => { if (!this.terminated) this.emit('message', { data }); }, 0);
      },
      listen: (h) => { this.host = h; },
    });
  }

  postMessage(message: unknown, transfer: Transferable[]): void {
    const data = structuredClone(message, { transfer }) as In;
    setTimeout(() => {
      if (this.terminated) return;
      this.received.push(data);
      this.host?.(data);
    }, 0);
  }

  addEventListener(type: 'message' | 'error' | 'messageerror', listener: (e: WorkerEventLike) => void): void {
    this.handlers[type].push(listener);
  }

  /** As a worker whose script throws: an 'error' event. */
  crash(message: string): void {
    this.emit('error', { message, preventDefault() {} });
  }

  terminate(): void {
    this.terminated = true;
  }

  private emit(type: 'message' | 'error', e: WorkerEventLike): void {
    for (const h of this.handlers[type]) h(e);
  }
}
