/**
 * The frame pump (docs/camera.md §5): how frames reach the vision worker. Pure (no DOM): the
 * page hands it frames and a way to send them.
 *
 * - Live (the webcam): real time. A frame the worker has no room for is dropped and counted,
 *   as are frames the browser presented between two callbacks (`LivePump`).
 * - Files: frame by frame. The next frame is read only when the worker has room, so none is
 *   ever dropped and the decoder never runs ahead (`pumpFrames`).
 */

/** Frames handed to the worker but not answered yet, at most. */
export const MAX_FRAMES_IN_FLIGHT = 2;
/** Longest side a frame is processed at: keeps 30 fps whatever the camera or file gives. */
export const MAX_PROCESS_WIDTH = 640;

/** The size a w × h frame is processed at: at most MAX_PROCESS_WIDTH wide, even sides. */
export function processSize(width: number, height: number): { w: number; h: number } {
  const s = Math.min(1, MAX_PROCESS_WIDTH / Math.max(width, 1));
  // Even sizes keep 4:2:0 sources and the grid arithmetic simple.
  return { w: Math.max(2, Math.round((width * s) / 2) * 2), h: Math.max(2, Math.round((height * s) / 2) * 2) };
}

/**
 * The frames with the worker. `take()` counts one and returns its release (call it once the
 * frame is answered, whatever the answer); `reset()` forgets them all when a source stops, and
 * releases from before a reset no longer count.
 */
export class InFlight {
  private n = 0;
  private generation = 0;
  private waiting: Array<() => void> = [];

  constructor(readonly limit = MAX_FRAMES_IN_FLIGHT) {}

  get count(): number { return this.n; }
  /** No room for another frame. */
  get full(): boolean { return this.n >= this.limit; }

  take(): () => void {
    const g = this.generation;
    let released = false;
    this.n++;
    return () => {
      if (released || g !== this.generation) return;
      released = true;
      this.n--;
      this.wake();
    };
  }

  /** Resolves once fewer than `limit` frames are with the worker, or `signal` aborts. */
  async below(limit: number, signal: AbortSignal): Promise<void> {
    while (this.n >= limit && !signal.aborted) {
      await new Promise<void>((resolve) => {
        const done = () => { signal.removeEventListener('abort', done); resolve(); };
        this.waiting.push(done);
        signal.addEventListener('abort', done, { once: true });
      });
    }
  }

  reset(): void {
    this.generation++;
    this.n = 0;
    this.wake();
  }

  private wake(): void {
    const w = this.waiting;
    this.waiting = [];
    for (const f of w) f();
  }
}

/**
 * Live frames: each presented camera frame is admitted or dropped. Dropped are the frames that
 * found the worker full, and those the browser presented but never called back for (read from
 * VideoFrameCallbackMetadata.presentedFrames).
 */
export class LivePump {
  private lost = 0;
  private lastPresented = -1;

  constructor(private readonly inFlight: InFlight, private readonly onDropped: (total: number) => void = () => undefined) {}

  /** Frames dropped since the last `resetCount`. */
  get dropped(): number { return this.lost; }

  resetCount(): void {
    this.lost = 0;
    this.onDropped(0);
  }

  /** Frames are not being recorded (no background yet, or it is being taken): gaps until the next one are not drops. */
  idle(): void {
    this.lastPresented = -1;
  }

  /** A frame was presented (`presentedFrames` as the browser counts them, when it does): send it? */
  admit(presentedFrames?: number): boolean {
    if (presentedFrames !== undefined) {
      if (this.lastPresented >= 0 && presentedFrames > this.lastPresented + 1) this.drop(presentedFrames - this.lastPresented - 1);
      this.lastPresented = presentedFrames;
    }
    if (this.inFlight.full) { this.drop(1); return false; }
    return true;
  }

  private drop(n: number): void {
    this.lost += n;
    this.onDropped(this.lost);
  }
}

export interface PumpedFrame<F extends { close(): void }> {
  frame: F;
  index: number;
  time: number;
}

/**
 * A file's frames, each sent once the worker has room (fewer than `inFlight.limit` with it),
 * then waits until all are answered. `send` owns the frame (transfers or closes it); it returns
 * false to stop. Resolves true when every frame was sent and answered, false when stopped or
 * aborted (the frame in hand is closed, and leaving the loop stops the reading).
 */
export async function pumpFrames<F extends { close(): void }>(
  frames: AsyncIterable<PumpedFrame<F>>, inFlight: InFlight, signal: AbortSignal, send: (f: PumpedFrame<F>) => boolean,
): Promise<boolean> {
  for await (const f of frames) {
    await inFlight.below(inFlight.limit, signal);
    if (signal.aborted) { f.frame.close(); return false; }
    if (!send(f)) return false;
  }
  await inFlight.below(1, signal);
  return !signal.aborted;
}
