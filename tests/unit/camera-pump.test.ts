/**
 * The frame pump (src/camera/pump.ts) on a fake clock with a fake worker of known latency: the
 * camera's frames are real time (dropped and counted when the worker is full, and when the
 * browser presented frames it never called back for), a file's frames are all sent, in order,
 * each once the worker has room, and the file is never read ahead.
 */
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { InFlight, LivePump, MAX_FRAMES_IN_FLIGHT, processSize, pumpFrames, type PumpedFrame } from '../../src/camera/pump';

/** A worker that answers each frame `latency` ms after it was sent, and keeps the books. */
class FakeWorker {
  sent: number[] = [];
  answered = 0;
  maxInFlight = 0;
  private busy = 0;
  constructor(private readonly inFlight: InFlight, private readonly latency: (n: number) => number) {}
  send(frame: number): void {
    const release = this.inFlight.take();
    this.sent.push(frame);
    this.busy++;
    this.maxInFlight = Math.max(this.maxInFlight, this.inFlight.count);
    setTimeout(() => { this.busy--; this.answered++; release(); }, this.latency(this.sent.length - 1));
  }
  get pending(): number { return this.busy; }
}

/**
 * The camera at 30 fps for `seconds`: the browser calls back for each presented frame, except
 * the frames in `unseen` (presented, no callback). Returns presented frames and the pump.
 */
function runLive(latencyMs: number, seconds: number, unseen = new Set<number>()) {
  const inFlight = new InFlight();
  const reported: number[] = [];
  const pump = new LivePump(inFlight, (n) => reported.push(n));
  const worker = new FakeWorker(inFlight, () => latencyMs);
  const frames = Math.round(seconds * 30);
  for (let f = 0; f < frames; f++) {
    setTimeout(() => {
      if (unseen.has(f)) return;
      if (pump.admit(f)) worker.send(f);
    }, (f * 1000) / 30);
  }
  vi.advanceTimersByTime(seconds * 1000 + 10 * latencyMs);
  return { pump, worker, frames, reported };
}

describe('live frames (real time)', () => {
  beforeEach(() => { vi.useFakeTimers(); });
  afterEach(() => { vi.useRealTimers(); });

  it('a worker faster than the camera takes every frame: nothing dropped', () => {
    const { pump, worker, frames } = runLive(20, 3);
    expect(worker.sent).toHaveLength(frames);
    expect(pump.dropped).toBe(0);
  });

  it('a slow worker: frames it has no room for are dropped and counted, never more than two with it', () => {
    const { pump, worker, frames, reported } = runLive(90, 4);
    expect(worker.maxInFlight).toBe(MAX_FRAMES_IN_FLIGHT);
    // Every presented frame is either sent or counted as dropped.
    expect(worker.sent.length + pump.dropped).toBe(frames);
    // A place is free again 90 ms after its frame, at the third frame after it: two frames of
    // every three are sent, 80 of 120.
    expect(Math.abs(worker.sent.length - 80)).toBeLessThanOrEqual(2);
    expect(reported[reported.length - 1]).toBe(pump.dropped);
    // The frames sent are in order and spread over the whole time.
    expect(worker.sent).toEqual([...worker.sent].sort((a, b) => a - b));
    expect(worker.sent[worker.sent.length - 1]).toBeGreaterThan(frames - 10);
    expect(worker.answered).toBe(worker.sent.length);
  });

  it('frames the browser presented between two callbacks count as dropped', () => {
    const unseen = new Set([10, 11, 12, 40, 70, 71]);
    const { pump, worker, frames } = runLive(20, 3, unseen);
    expect(pump.dropped).toBe(unseen.size);
    expect(worker.sent.length + pump.dropped).toBe(frames);
  });

  it('while no frame is recorded (no background yet) the gap is not a drop; counts restart with a source', () => {
    const inFlight = new InFlight();
    const pump = new LivePump(inFlight);
    expect(pump.admit(0)).toBe(true);
    // Frames 1 … 29 arrive while the background is being taken: not recorded, not dropped.
    pump.idle();
    expect(pump.admit(30)).toBe(true);
    expect(pump.dropped).toBe(0);
    expect(pump.admit(33)).toBe(true);
    expect(pump.dropped).toBe(2);
    pump.resetCount();
    expect(pump.dropped).toBe(0);
    // Without presentedFrames (no video-frame callbacks), only a full worker drops.
    inFlight.take(); inFlight.take();
    expect(pump.admit()).toBe(false);
    expect(pump.dropped).toBe(1);
  });
});

describe('in flight', () => {
  it('counts frames out and back; a reset forgets them and their late answers', async () => {
    const f = new InFlight(2);
    const a = f.take(), b = f.take();
    expect(f.full).toBe(true);
    a(); a();
    expect(f.count).toBe(1);
    f.reset();
    expect(f.count).toBe(0);
    b();
    expect(f.count).toBe(0);
    const c = f.take();
    f.take();
    let through = false;
    const waiting = f.below(2, new AbortController().signal).then(() => { through = true; });
    await Promise.resolve();
    expect(through).toBe(false);
    c();
    await waiting;
    expect(through).toBe(true);
  });

  it('a wait ends when its signal aborts', async () => {
    const f = new InFlight(1);
    f.take();
    const ctl = new AbortController();
    const waiting = f.below(1, ctl.signal);
    ctl.abort();
    await expect(waiting).resolves.toBeUndefined();
    expect(f.count).toBe(1);
  });
});

/** A file of n frames read lazily, keeping count of what was read and closed. */
function file(n: number) {
  const log = { read: 0, closed: [] as number[], finished: false };
  async function* frames(): AsyncGenerator<PumpedFrame<{ close(): void; k: number }>> {
    try {
      for (let k = 0; k < n; k++) {
        log.read++;
        yield { frame: { k, close: () => log.closed.push(k) }, index: k, time: k / 30 };
      }
    } finally {
      log.finished = true;
    }
  }
  return { frames, log };
}

describe('file frames (frame by frame)', () => {
  beforeEach(() => { vi.useFakeTimers(); });
  afterEach(() => { vi.useRealTimers(); });

  it('every frame is sent once, in order, each when the worker has room; the file is never read ahead', async () => {
    const { frames, log } = file(60);
    const inFlight = new InFlight();
    // A busy machine: latencies from 5 to 300 ms, far slower than real time at times.
    const worker = new FakeWorker(inFlight, (n) => [5, 300, 40, 120, 17][n % 5]!);
    let aheadMax = 0;
    const done = pumpFrames(frames(), inFlight, new AbortController().signal, ({ frame }) => {
      aheadMax = Math.max(aheadMax, log.read - worker.sent.length);
      worker.send(frame.k);
      return true;
    });
    await vi.runAllTimersAsync();
    await expect(done).resolves.toBe(true);
    expect(worker.sent).toEqual(Array.from({ length: 60 }, (_, k) => k));
    expect(worker.maxInFlight).toBe(MAX_FRAMES_IN_FLIGHT);
    // The frame in hand is the only one read and not yet sent.
    expect(aheadMax).toBe(1);
    // It resolved only once every frame was answered.
    expect(worker.pending).toBe(0);
    expect(log.finished).toBe(true);
  });

  it('resolves only after the last answer', async () => {
    const { frames } = file(3);
    const inFlight = new InFlight();
    const worker = new FakeWorker(inFlight, () => 1000);
    let settled = false;
    const done = pumpFrames(frames(), inFlight, new AbortController().signal, ({ frame }) => { worker.send(frame.k); return true; })
      .then((r) => { settled = true; return r; });
    await vi.advanceTimersByTimeAsync(1500);
    expect(settled).toBe(false);
    await vi.advanceTimersByTimeAsync(1000);
    expect(settled).toBe(true);
    await expect(done).resolves.toBe(true);
  });

  it('stopping closes the frame in hand and stops the reading', async () => {
    const { frames, log } = file(50);
    const inFlight = new InFlight();
    const worker = new FakeWorker(inFlight, () => 100);
    const ctl = new AbortController();
    const done = pumpFrames(frames(), inFlight, ctl.signal, ({ frame }) => { worker.send(frame.k); return true; });
    await vi.advanceTimersByTimeAsync(450);
    ctl.abort();
    await vi.runAllTimersAsync();
    await expect(done).resolves.toBe(false);
    const sent = worker.sent.length;
    expect(sent).toBeGreaterThan(4);
    expect(sent).toBeLessThan(50);
    // The frame read but not sent was closed; nothing more was read.
    expect(log.closed).toEqual([sent]);
    expect(log.read).toBe(sent + 1);
    expect(log.finished).toBe(true);
  });

  it('a sender that stops (the recording is full) ends the pump', async () => {
    const { frames, log } = file(20);
    const inFlight = new InFlight();
    const worker = new FakeWorker(inFlight, () => 10);
    const done = pumpFrames(frames(), inFlight, new AbortController().signal, ({ frame }) => {
      if (frame.k === 7) { frame.close(); return false; }
      worker.send(frame.k);
      return true;
    });
    await vi.runAllTimersAsync();
    await expect(done).resolves.toBe(false);
    expect(worker.sent).toHaveLength(7);
    expect(log.closed).toEqual([7]);
    expect(log.finished).toBe(true);
  });
});

describe('processing size', () => {
  it('at most 640 wide, even sides, the aspect kept', () => {
    expect(processSize(1280, 720)).toEqual({ w: 640, h: 360 });
    expect(processSize(640, 480)).toEqual({ w: 640, h: 480 });
    expect(processSize(1920, 1080)).toEqual({ w: 640, h: 360 });
    expect(processSize(321, 241)).toEqual({ w: 322, h: 242 });
    expect(processSize(1, 1)).toEqual({ w: 2, h: 2 });
  });
});
