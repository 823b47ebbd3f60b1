/**
 * The page's side of live gestures in the vision worker (docs/gestures.md §14), on the
 * project's worker client (src/lib/workerClient.ts): a session started for one frame size with
 * the face cascade's bytes, then one request per frame answered by its reading. DOM-free: the
 * worker is whatever `create` returns (the browser's Worker, or a GestureHost in the same
 * thread in tests).
 *
 *   const g = new GestureClient(() => new Worker(url, { type: 'module' }));
 *   await g.start(640, 480, cascade);
 *   const r = await g.read({ time, width: 640, height: 480, frame });
 */
import { WorkerClient, type WorkerLike } from '../lib/workerClient';
import type { GestureFrameInput, GestureFrameReply, GestureReadyReply, GestureReply, GestureRequest } from './messages';

export class GestureClient {
  private readonly client: WorkerClient<GestureRequest, GestureReply>;
  private ready: { width: number; height: number; reply: Promise<GestureReadyReply> } | null = null;

  constructor(create: () => WorkerLike) {
    this.client = new WorkerClient<GestureRequest, GestureReply>(create, {
      name: 'vision worker',
      failure: (r) => (r.type === 'gesture-error' ? new Error(r.message) : null),
    });
  }

  /**
   * A session for w × h frames (once per size; again after a crash). The cascade is copied, so
   * the caller keeps its bytes for a later start.
   */
  start(width: number, height: number, cascade: ArrayBuffer): Promise<GestureReadyReply> {
    const r = this.ready;
    if (r && r.width === width && r.height === height && this.client.started) return r.reply;
    const reply = this.client.request<GestureReadyReply>({ type: 'gesture-init', width, height, cascade: cascade.slice(0) });
    this.ready = { width, height, reply };
    // A failed start is not kept: the next start tries again.
    reply.catch(() => { if (this.ready?.reply === reply) this.ready = null; });
    return reply;
  }

  /** One frame's reading; its pixels (VideoFrame or buffer) are transferred. */
  read(frame: GestureFrameInput): Promise<GestureFrameReply> {
    const transfer: Transferable[] = frame.frame ? [frame.frame] : frame.data ? [frame.data] : [];
    return this.client.request<GestureFrameReply>({ type: 'gesture-frame', ...frame }, { transfer });
  }

  /** Forget the tracked face and the text spelled (the session and its templates stay). */
  reset(): void {
    if (this.client.started) this.client.post({ type: 'gesture-reset' });
  }

  terminate(): void {
    this.ready = null;
    this.client.terminate();
  }
}
