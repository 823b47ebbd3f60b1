/**
 * The vision worker in this thread, for the camera's Node tests: the real VisionHost behind a
 * WorkerLike that delivers messages a macrotask later and transfers what the page transfers
 * (structuredClone with the transfer list, so a sent buffer is detached as in a browser).
 */
import type { WorkerLike, WorkerEventLike } from '../../src/lib/workerClient';
import type { VisionReply, VisionRequest } from '../../src/camera/messages';
import { VisionHost } from '../../src/camera/visionHost';
import { backgroundImage, figureFrame, figureMask, performancePose, type Performance } from '../../src/camera/figure';
import { centroid, maskMoments } from '../../src/camera/grid';
import { growShrink, keepLargestComponent } from '../../src/camera/image';

export class LoopbackVisionWorker implements WorkerLike {
  /** Every request the page sent, in order (after cloning). */
  readonly received: VisionRequest[] = [];
  terminated = false;
  private readonly handlers: Record<string, ((e: WorkerEventLike) => void)[]> = { message: [], error: [], messageerror: [] };
  private readonly host = new VisionHost((reply: VisionReply, transfer: Transferable[] = []) => {
    const data = structuredClone(reply, { transfer: transfer as Transferable[] });
    setTimeout(() => { if (!this.terminated) this.emit('message', { data }); }, 0);
  });

  addEventListener(type: 'message' | 'error' | 'messageerror', listener: (e: WorkerEventLike) => void): void {
    this.handlers[type]!.push(listener);
  }

  postMessage(message: unknown, transfer: Transferable[]): void {
    const m = structuredClone(message, { transfer }) as VisionRequest;
    setTimeout(() => {
      if (this.terminated) return;
      this.received.push(m);
      this.host.receive(m);
    }, 0);
  }

  /** What a crashing worker does. */
  crash(message: string): void {
    this.emit('error', { message });
  }

  terminate(): void {
    this.terminated = true;
  }

  private emit(type: string, e: WorkerEventLike): void {
    for (const h of this.handlers[type]!) h(e);
  }
}

/** A performance of the synthetic figure at 160 × 120: empty, both arms, then one arm. */
export const SMALL: Performance = { width: 160, height: 120, fps: 30, emptyFrames: 4, symmetricFrames: 30, oneArmFrames: 30 };

/** Frame k of a performance as RGBA bytes over the textured background, with sensor noise (seeded by `seed`). */
export function performanceFrame(p: Performance, k: number, seed = k + 1, background = backgroundImage(p.width, p.height)): ArrayBuffer {
  return figureFrame(performancePose(p, k), p.width, p.height, background, 3, seed).slice().buffer;
}

/**
 * What the mask of frame k must be: the drawn figure, closed by the same `grow` steps and kept
 * whole (the figure is one part), measured independently of the pipeline.
 */
export function performanceTruth(p: Performance, k: number, grow = 2): { area: number; cx: number; cy: number } {
  const pose = performancePose(p, k);
  if (!pose) return { area: 0, cx: NaN, cy: NaN };
  const m = figureMask(pose, p.width, p.height);
  growShrink(m, p.width, p.height, grow);
  keepLargestComponent(m, p.width, p.height);
  const c = centroid(maskMoments(m, p.width, p.height));
  return { area: maskMoments(m, p.width, p.height).area, cx: c.x, cy: c.y };
}
