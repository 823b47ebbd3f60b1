/**
 * The page's side of the vision worker (docs/camera.md §5), on the project's worker client
 * (src/lib/workerClient.ts): one request per frame answered by its mask, the background sent in
 * parts and answered once, settings pushed as they change. DOM-free: the worker is whatever
 * `create` returns (the browser's Worker, or a VisionHost in the same thread in tests).
 *
 *   const vision = new VisionClient(() => new Worker(url, { type: 'module' }), 'opencv');
 *   await vision.start();
 *   const mask = await vision.mask({ time, width, height, frame }, [frame]);
 */
import { WorkerClient, type WorkerLike } from '../lib/workerClient';
import type { BackgroundReply, FrameToMask, MaskReply, ReadyReply, VisionEngine, VisionReply, VisionRequest, VisionSettings } from './messages';

export class VisionClient {
  private readonly client: WorkerClient<VisionRequest, VisionReply>;
  private ready: Promise<ReadyReply> | null = null;
  private settings: VisionSettings | null = null;

  constructor(create: () => WorkerLike, private readonly engine: VisionEngine = 'opencv') {
    this.client = new WorkerClient<VisionRequest, VisionReply>(create, {
      name: 'vision worker',
      failure: (r) => (r.type === 'error' ? new Error(r.message) : null),
    });
  }

  /** Whether the worker runs (started and not crashed or terminated since). */
  get started(): boolean {
    return this.client.started;
  }

  /**
   * Starts the worker (once; again after a crash) and resolves when its engine runs: opencv.js
   * when asked for and it loads, else the TypeScript pipeline (`fallbackReason` says why).
   */
  start(): Promise<ReadyReply> {
    if (this.ready && this.client.started) return this.ready;
    this.ready = this.client.request<ReadyReply>({ type: 'init', engine: this.engine });
    if (this.settings) this.client.post({ type: 'settings', settings: this.settings });
    return this.ready;
  }

  /** The mask settings for the frames sent from now on (kept for a restarted worker too). */
  configure(settings: VisionSettings): void {
    this.settings = settings;
    if (this.client.started) this.client.post({ type: 'settings', settings });
  }

  /** One frame of the background; `first` starts a new one. The frame is transferred. */
  backgroundPart(part: { data: ArrayBuffer | VideoFrame; width: number; height: number }, first: boolean): void {
    this.ensure();
    this.client.post({ type: 'background', width: part.width, height: part.height, frames: [part.data], first, last: false }, [part.data]);
  }

  /** Ends the background: the worker takes the median of the parts since `first`. */
  finishBackground(width: number, height: number): Promise<BackgroundReply> {
    this.ensure();
    return this.client.request<BackgroundReply>({ type: 'background', width, height, frames: [], first: false, last: true });
  }

  /** The mask of one frame; its pixels (VideoFrame or buffer) are transferred. */
  mask(frame: FrameToMask): Promise<MaskReply> {
    this.ensure();
    const transfer: Transferable[] = frame.frame ? [frame.frame] : frame.data ? [frame.data] : [];
    return this.client.request<MaskReply>({ type: 'frame', ...frame }, { transfer });
  }

  /** Problems the worker reports outside any request (a background part it could not read). */
  onProblem(listener: (message: string) => void): () => void {
    return this.client.onMessage((r) => { if (r.type === 'error') listener(r.message); });
  }

  terminate(): void {
    this.ready = null;
    this.client.terminate();
  }

  /** A message to a worker that is not running starts (or restarts) it with its engine first. */
  private ensure(): void {
    if (!this.client.started) void this.start().catch(() => undefined);
  }
}
