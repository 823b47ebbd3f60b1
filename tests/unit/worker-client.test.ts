import { describe, expect, it } from 'vitest';
import { WorkerClient, isAbortError, type WorkerLike, type WorkerEventLike } from '../../src/lib/workerClient';

type Req = { type: 'square'; id: number; x: number } | { type: 'fail'; id: number } | { type: 'slow'; id: number } | { type: 'note'; text: string } | { type: 'cancel'; id: number };
type Rep = { type: 'answer'; id: number; y: number } | { type: 'progress'; id: number; f: number } | { type: 'error'; id: number; problem: string } | { type: 'notice'; id?: undefined; text: string };

/** A worker in this thread: answers as a real one would, one macrotask later. */
class FakeWorker implements WorkerLike {
  readonly sent: { message: unknown; transfer: Transferable[] }[] = [];
  terminated = false;
  private readonly handlers: Record<string, ((e: WorkerEventLike) => void)[]> = { message: [], error: [], messageerror: [] };
  addEventListener(type: 'message' | 'error' | 'messageerror', listener: (e: WorkerEventLike) => void): void { this.handlers[type]!.push(listener); }
  emit(type: 'message' | 'error', e: WorkerEventLike): void { for (const h of this.handlers[type]!) h(e); }
  terminate(): void { this.terminated = true; }
  postMessage(message: unknown, transfer: Transferable[]): void {
    this.sent.push({ message, transfer });
    const m = message as Req;
    setTimeout(() => {
      if (this.terminated) return;
      if (m.type === 'square') {
        this.emit('message', { data: { type: 'progress', id: m.id, f: 0.5 } });
        this.emit('message', { data: { type: 'answer', id: m.id, y: m.x * m.x } });
      } else if (m.type === 'fail') this.emit('message', { data: { type: 'error', id: m.id, problem: 'bad input' } });
      else if (m.type === 'note') this.emit('message', { data: { type: 'notice', text: m.text } });
    }, 0);
  }
}

function client(workers: FakeWorker[] = []) {
  return new WorkerClient<Req, Rep>(() => { const w = new FakeWorker(); workers.push(w); return w; }, {
    name: 'test worker',
    progress: (r) => r.type === 'progress',
    failure: (r) => (r.type === 'error' ? new Error(r.problem) : null),
    cancel: (id) => ({ type: 'cancel', id }),
  });
}

describe('WorkerClient', () => {
  it('numbers requests, passes progress on, resolves each with its own answer', async () => {
    const workers: FakeWorker[] = [];
    const c = client(workers);
    const progress: number[] = [];
    const [a, b] = await Promise.all([
      c.request<Extract<Rep, { type: 'answer' }>>({ type: 'square', x: 3 }, { onProgress: (r) => progress.push((r as { f: number }).f) }),
      c.request<Extract<Rep, { type: 'answer' }>>({ type: 'square', x: 5 }),
    ]);
    expect(a.y).toBe(9);
    expect(b.y).toBe(25);
    expect(progress).toEqual([0.5]);
    expect(workers).toHaveLength(1);
    const ids = workers[0]!.sent.map((s) => (s.message as { id: number }).id);
    expect(new Set(ids).size).toBe(2);
    expect(c.pendingCount).toBe(0);
  });

  it('rejects with the error a failure reply stands for', async () => {
    await expect(client().request({ type: 'fail' })).rejects.toThrow('bad input');
  });

  it('hands the transfer list to the worker', async () => {
    const workers: FakeWorker[] = [];
    const c = client(workers);
    const buf = new ArrayBuffer(8);
    await c.request({ type: 'square', x: 1 }, { transfer: [buf] });
    expect(workers[0]!.sent[0]!.transfer).toEqual([buf]);
  });

  it('an aborted request rejects with an AbortError and tells the worker to stop', async () => {
    const workers: FakeWorker[] = [];
    const c = client(workers);
    const ctl = new AbortController();
    const p = c.request({ type: 'slow' }, { signal: ctl.signal });
    ctl.abort();
    const err = await p.catch((e: unknown) => e);
    expect(isAbortError(err)).toBe(true);
    const sent = workers[0]!.sent.map((s) => s.message as Req);
    expect(sent[1]).toEqual({ type: 'cancel', id: (sent[0] as { id: number }).id });
    expect(c.pendingCount).toBe(0);
    // An already aborted signal never reaches the worker.
    const again = new AbortController();
    again.abort();
    expect(isAbortError(await c.request({ type: 'square', x: 2 }, { signal: again.signal }).catch((e: unknown) => e))).toBe(true);
    expect(workers[0]!.sent).toHaveLength(2);
  });

  it('a crash fails everything pending with one named error, and the next request starts a new worker', async () => {
    const workers: FakeWorker[] = [];
    const c = client(workers);
    const p1 = c.request({ type: 'slow' });
    const p2 = c.request({ type: 'slow' });
    workers[0]!.emit('error', { message: 'import failed', preventDefault() {} });
    await expect(p1).rejects.toThrow('the test worker failed: import failed');
    await expect(p2).rejects.toThrow('the test worker failed: import failed');
    expect(workers[0]!.terminated).toBe(true);
    const r = await c.request<Extract<Rep, { type: 'answer' }>>({ type: 'square', x: 4 });
    expect(r.y).toBe(16);
    expect(workers).toHaveLength(2);
  });

  it('replies that answer no request go to the listeners; terminate rejects what is pending', async () => {
    const c = client();
    const notices: string[] = [];
    const off = c.onMessage((r) => { if (r.type === 'notice') notices.push(r.text); });
    c.post({ type: 'note', text: 'hello' });
    await new Promise((r) => setTimeout(r, 5));
    expect(notices).toEqual(['hello']);
    off();
    const p = c.request({ type: 'slow' });
    c.terminate();
    expect(isAbortError(await p.catch((e: unknown) => e))).toBe(true);
    expect(c.started).toBe(false);
  });

  it('send says which id a request got, so the caller can name it in its own messages', async () => {
    const workers: FakeWorker[] = [];
    const c = client(workers);
    const a = c.send<Extract<Rep, { type: 'answer' }>>({ type: 'square', x: 6 });
    const b = c.send({ type: 'slow' });
    expect(b.id).not.toBe(a.id);
    expect((await a.reply).y).toBe(36);
    expect((workers[0]!.sent[0]!.message as { id: number }).id).toBe(a.id);
    // The caller's own cancel names it; the request stays pending until the worker answers.
    c.post({ type: 'cancel', id: b.id });
    expect(workers[0]!.sent.at(-1)!.message).toEqual({ type: 'cancel', id: b.id });
    expect(c.pendingCount).toBe(1);
    c.terminate();
    expect(isAbortError(await b.reply.catch((e: unknown) => e))).toBe(true);
  });

  it('onCrash hears of a crash once, after what was pending has been rejected', async () => {
    const workers: FakeWorker[] = [];
    const heard: string[] = [];
    const rejected: string[] = [];
    const c = new WorkerClient<Req, Rep>(() => { const w = new FakeWorker(); workers.push(w); return w; }, {
      name: 'kernel worker',
      onCrash: (e) => heard.push(`${e.message} (${rejected.length} rejected)`),
    });
    const p = c.request({ type: 'slow' }).catch((e: Error) => { rejected.push(e.message); });
    workers[0]!.emit('error', { message: 'wasm trap' });
    await p;
    expect(rejected).toEqual(['the kernel worker failed: wasm trap']);
    // Rejections settle as microtasks: onCrash ran first, with the request already out of the map.
    expect(heard).toEqual(['the kernel worker failed: wasm trap (0 rejected)']);
    expect(c.pendingCount).toBe(0);
    expect(c.started).toBe(false);
  });
});
