/**
 * What the vision worker does for live gestures (docs/gestures.md §14): one GestureSession for
 * the camera's frame size, fed frame by frame, answering each frame with its reading, its
 * overlay shapes and the text spelled. workers/vision.worker.ts binds it to its messages beside
 * the body-image host; DOM-free apart from VideoFrame conversion, and opencv.js comes from
 * `loadCv`, so Node tests run it in the same thread with RGBA frames.
 */
import { opencvReady } from '../camera/cvMask';
import { FramePixels } from '../camera/framePixels';
import { loadFaceCascade } from './faces';
import type { GestureReply, GestureRequest } from './messages';
import type { GesturesCv } from './opencvGestures';
import { gestureOverlay } from './overlay';
import { GestureSession } from './session';
import { shippedSemaphoreTemplates } from './templates';

type Post = (reply: GestureReply, transfer?: Transferable[]) => void;
type Init = Extract<GestureRequest, { type: 'gesture-init' }>;
type FrameRequest = Extract<GestureRequest, { type: 'gesture-frame' }>;

export class GestureHost {
  private session: GestureSession | null = null;
  /** The session being started: frames wait for it, in order. */
  private starting: Promise<void> | null = null;
  private chain: Promise<void> = Promise.resolve();
  private readonly pixels = new FramePixels();

  constructor(private readonly post: Post, private readonly loadCv: () => Promise<{ cv: GesturesCv }>) {}

  receive(m: GestureRequest): void {
    switch (m.type) {
      case 'gesture-init': {
        const started = this.start(m);
        this.starting = started.catch(() => undefined);
        started.catch((e: unknown) => this.post({ type: 'gesture-error', id: m.id, message: `gestures: ${errorText(e)}` }));
        break;
      }
      case 'gesture-frame': {
        if (!this.starting) {
          m.frame?.close();
          this.post({ type: 'gesture-error', id: m.id, message: 'gestures: a frame before gesture-init' });
          break;
        }
        const starting = this.starting;
        // One frame after another: each waits for the session and for the frame before it.
        this.chain = this.chain.then(() => starting).then(() => this.frame(m));
        break;
      }
      case 'gesture-reset':
        this.session?.reset();
        break;
      default:
        this.post({ type: 'gesture-error', message: `gestures: unknown message ${(m as { type: string }).type}` });
    }
  }

  private async start(m: Init): Promise<void> {
    const t0 = performance.now();
    if (!(Number.isInteger(m.width) && Number.isInteger(m.height) && m.width > 0 && m.height > 0)) {
      throw new Error(`bad frame size ${m.width}×${m.height}`);
    }
    // Wrapped: the module has a then() of its own that never settles (docs/camera.md §8).
    const { cv } = await this.loadCv();
    this.session?.delete();
    this.session = null;
    // The default pipeline's templates were rendered ahead of time (docs/gestures.md §13).
    const session = new GestureSession(cv, loadFaceCascade(cv, new Uint8Array(m.cascade)), m.width, m.height, {}, {}, shippedSemaphoreTemplates());
    this.session = session;
    this.post({ type: 'gesture-ready', id: m.id, width: m.width, height: m.height, templates: session.templates.length, ms: performance.now() - t0 });
  }

  private async frame(m: FrameRequest): Promise<void> {
    const s = this.session;
    try {
      if (!s) throw new Error('the session did not start');
      const { width, height } = s.pipeline;
      if (m.width !== width || m.height !== height) {
        throw new Error(`frame is ${m.width}×${m.height}, the session is for ${width}×${height}`);
      }
      const t0 = performance.now();
      let rgba: Uint8ClampedArray;
      if (m.frame) rgba = await this.pixels.read(m.frame, width, height);
      else if (m.data) {
        if (m.data.byteLength !== width * height * 4) throw new Error(`frame has ${m.data.byteLength} bytes, ${width}×${height} RGBA needs ${width * height * 4}`);
        rgba = new Uint8ClampedArray(m.data);
      } else throw new Error('a frame message without pixels');
      const t1 = performance.now();
      const step = s.step(rgba, m.time);
      const t2 = performance.now();
      const { face, skin, blobs, state } = step.frame.timings;
      this.post({
        type: 'gesture-frame',
        id: m.id,
        time: m.time,
        frame: step.frame,
        reading: step.reading,
        overlay: gestureOverlay(step.frame),
        events: [...s.events],
        text: step.text,
        ms: { convert: t1 - t0, face, skin, blobs, particles: state, recogniser: Math.max(0, t2 - t1 - face - skin - blobs - state), total: performance.now() - t0 },
      });
    } catch (e) {
      this.post({ type: 'gesture-error', id: m.id, message: `gestures: ${errorText(e)}` });
    } finally {
      m.frame?.close();
    }
  }
}

function errorText(e: unknown): string {
  return (e instanceof Error ? e.message : String(e)).split('\n')[0]!;
}

/**
 * opencv.js for the worker, imported on first use (the body-image host's way: through a
 * module with no `then` export, docs/camera.md §8). The full build has every member the
 * gesture slice declares.
 */
export function loadWorkerCv(): Promise<{ cv: GesturesCv }> {
  return import('../camera/opencvModule').then((m) => opencvReady(m.opencvModule())).then(({ cv }) => ({ cv: cv as unknown as GesturesCv }));
}
