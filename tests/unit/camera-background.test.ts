/**
 * Taking the background (src/camera/background.ts): the countdown on a fake clock, and the
 * frames sent to the real vision host, whose median must be the empty scene.
 */
import { afterEach, describe, expect, it, vi } from 'vitest';
import { BACKGROUND_FRAMES, countdown, sendBackground, type BackgroundFrame, type BackgroundSink } from '../../src/camera/background';
import { backgroundImage } from '../../src/camera/figure';
import { VisionClient } from '../../src/camera/visionClient';
import { LoopbackVisionWorker, performanceFrame, performanceTruth, SMALL } from './camera-fixtures';

const { width: W, height: H } = SMALL;

describe('countdown', () => {
  afterEach(() => { vi.useRealTimers(); });

  it('shows each second left, then the time is up', async () => {
    vi.useFakeTimers();
    const ticks: [number, number][] = [];
    const t0 = Date.now();
    let up: boolean | null = null;
    void countdown(3, (left) => ticks.push([left, Date.now() - t0]), new AbortController().signal).then((r) => { up = r; });
    await vi.advanceTimersByTimeAsync(2999);
    expect(up).toBeNull();
    await vi.advanceTimersByTimeAsync(1);
    expect(up).toBe(true);
    expect(ticks).toEqual([[3, 0], [2, 1000], [1, 2000]]);
  });

  it('0 s takes the background at once; more than 10 s counts 10', async () => {
    vi.useFakeTimers();
    const none: number[] = [];
    await expect(countdown(0, (l) => none.push(l), new AbortController().signal)).resolves.toBe(true);
    expect(none).toEqual([]);
    const ticks: number[] = [];
    const done = countdown(25, (l) => ticks.push(l), new AbortController().signal);
    await vi.advanceTimersByTimeAsync(10_000);
    await expect(done).resolves.toBe(true);
    expect(ticks).toEqual([10, 9, 8, 7, 6, 5, 4, 3, 2, 1]);
  });

  it('stopping the source ends it without taking the background', async () => {
    vi.useFakeTimers();
    const ticks: number[] = [];
    const ctl = new AbortController();
    const done = countdown(5, (l) => ticks.push(l), ctl.signal);
    await vi.advanceTimersByTimeAsync(1500);
    ctl.abort();
    await expect(done).resolves.toBe(false);
    await vi.advanceTimersByTimeAsync(5000);
    expect(ticks).toEqual([5, 4]);
  });
});

async function* emptyScene(n: number, onTaken?: (k: number) => void): AsyncGenerator<BackgroundFrame> {
  const bg = backgroundImage(W, H);
  for (let k = 0; k < n; k++) {
    onTaken?.(k);
    yield { data: performanceFrame(SMALL, 0, 50 + k, bg), width: W, height: H };
  }
}

describe('background frames', () => {
  function vision(): VisionClient {
    return new VisionClient(() => new LoopbackVisionWorker(), 'ts');
  }

  it('sends the frames as they are taken, the first one starting the background, and the median masks the figure exactly', async () => {
    const v = vision();
    const firsts: boolean[] = [];
    const sink: BackgroundSink = {
      backgroundPart: (p, first) => { firsts.push(first); v.backgroundPart(p, first); },
      finishBackground: (w, h) => v.finishBackground(w, h),
    };
    const sent = await sendBackground(emptyScene(BACKGROUND_FRAMES), sink, new AbortController().signal);
    expect(sent!.frames).toBe(BACKGROUND_FRAMES);
    expect(firsts).toEqual([true, ...Array<boolean>(BACKGROUND_FRAMES - 1).fill(false)]);
    const b = await sent!.median;
    expect(b.frames).toBe(BACKGROUND_FRAMES);
    expect(b.noise).toBeLessThanOrEqual(6);
    for (const k of [0, 15, 50]) {
      const m = await v.mask({ time: 0, width: W, height: H, data: performanceFrame(SMALL, k) });
      expect(m.area, `frame ${k}`).toBe(performanceTruth(SMALL, k).area);
    }
    v.terminate();
  });

  it('a second background replaces the first', async () => {
    const v = vision();
    await (await sendBackground(emptyScene(4), v, new AbortController().signal))!.median;
    const again = await (await sendBackground(emptyScene(6), v, new AbortController().signal))!.median;
    expect(again.frames).toBe(6);
    v.terminate();
  });

  it('stopped while the frames are taken: nothing is asked of the worker and the frame in hand is closed', async () => {
    const ctl = new AbortController();
    const parts: boolean[] = [];
    let finished = false;
    let closed = 0;
    const sink: BackgroundSink = {
      backgroundPart: (_p, first) => parts.push(first),
      finishBackground: () => { finished = true; return new Promise(() => undefined); },
    };
    async function* frames(): AsyncGenerator<BackgroundFrame> {
      for (let k = 0; k < 10; k++) {
        if (k === 3) ctl.abort();
        // A stand-in for a VideoFrame: only close() is used on one not sent.
        yield { data: { close: () => { closed++; } } as unknown as VideoFrame, width: W, height: H };
      }
    }
    await expect(sendBackground(frames(), sink, ctl.signal)).resolves.toBeNull();
    expect(parts).toHaveLength(3);
    expect(finished).toBe(false);
    expect(closed).toBe(1);
  });

  it('no frame at all is an error, not a background', async () => {
    const sink: BackgroundSink = { backgroundPart: () => undefined, finishBackground: () => new Promise(() => undefined) };
    await expect(sendBackground(emptyScene(0), sink, new AbortController().signal)).rejects.toThrow(/no frame could be decoded/);
  });
});
