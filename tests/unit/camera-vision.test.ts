/**
 * The vision worker's protocol end to end in Node: the page's VisionClient (on the project's
 * worker client) talking to the real VisionHost through a worker stand-in that transfers what
 * a browser transfers. Masks are checked against the drawn figure, not against the pipeline.
 */
import { describe, expect, it } from 'vitest';
import { backgroundImage } from '../../src/camera/figure';
import type { VisionSettings } from '../../src/camera/messages';
import { DEFAULT_MASK_PARAMS } from '../../src/camera/image';
import { VisionClient } from '../../src/camera/visionClient';
import { LoopbackVisionWorker, performanceFrame, performanceTruth, SMALL } from './camera-fixtures';

const { width: W, height: H } = SMALL;
const SETTINGS: VisionSettings = { params: { ...DEFAULT_MASK_PARAMS }, grid: 48, overlayWidth: 80, thumb: 16 };

function client(workers: LoopbackVisionWorker[] = []): VisionClient {
  const v = new VisionClient(() => { const w = new LoopbackVisionWorker(); workers.push(w); return w; }, 'ts');
  v.configure(SETTINGS);
  return v;
}

/** A background from frames of the empty scene (`passing`: and of the figure at those frames). */
async function withBackground(v: VisionClient, passing: number[] = []) {
  const bg = backgroundImage(W, H);
  const frames = [...[0, 1, 2, 3, 0].map((k, n) => performanceFrame(SMALL, k, 100 + n, bg)), ...passing.map((k) => performanceFrame(SMALL, k, k + 1, bg))];
  frames.forEach((data, n) => v.backgroundPart({ data, width: W, height: H }, n === 0));
  return v.finishBackground(W, H);
}

describe('vision worker protocol', () => {
  it('starts its engine, takes the background as a median and masks every frame where the figure is', async () => {
    const v = client();
    const ready = await v.start();
    expect(ready.engine).toBe('ts');
    const b = await withBackground(v);
    expect([b.width, b.height, b.frames]).toEqual([W, H, 5]);
    // Only the sensor noise drawn into the frames (±3 per channel) is left.
    expect(b.noise).toBeLessThanOrEqual(6);
    expect(b.floor).toBeGreaterThanOrEqual(DEFAULT_MASK_PARAMS.floor);
    for (const k of [0, 8, 20, 33, 45, 60]) {
      const data = performanceFrame(SMALL, k);
      const m = await v.mask({ time: k / 30, width: W, height: H, data });
      // The pixels were transferred to the worker, not copied.
      expect(data.byteLength).toBe(0);
      const t = performanceTruth(SMALL, k);
      expect(m.time).toBeCloseTo(k / 30, 12);
      expect(m.area, `frame ${k}`).toBe(t.area);
      if (t.area) {
        expect(Math.abs(m.cx - t.cx)).toBeLessThan(0.25);
        expect(Math.abs(m.cy - t.cy)).toBeLessThan(0.25);
      }
      // The centred grid and the thumbnail come back at the sizes asked for.
      const grid = new Uint8Array(m.grid);
      expect(grid.length).toBe(48 * 48);
      expect(grid.reduce((a, x) => a + x, 0)).toBe(m.count);
      expect(m.count > 0).toBe(t.area > 0);
      expect(new Uint8ClampedArray(m.thumb).length).toBe(16 * 16 * 4);
      expect(m.overlayWidth).toBe(80);
    }
    v.terminate();
  });

  it('answers each frame with its own mask when several are in flight', async () => {
    const v = client();
    await withBackground(v);
    const ks = [12, 30, 50];
    const replies = await Promise.all(ks.map((k) => v.mask({ time: k, width: W, height: H, data: performanceFrame(SMALL, k) })));
    replies.forEach((m, n) => {
      expect(m.time).toBe(ks[n]);
      expect(m.area).toBe(performanceTruth(SMALL, ks[n]!).area);
    });
    v.terminate();
  });

  it('leaves a person passing through the background frames out of the background (their median)', async () => {
    const v = client();
    const b = await withBackground(v, [10, 40]);
    expect(b.frames).toBe(7);
    // The figure's pixels in two of seven frames raise the noise estimate, not the background.
    expect(b.noise).toBeGreaterThan(6);
    v.configure({ ...SETTINGS, params: { ...SETTINGS.params, threshold: 30 } });
    for (const k of [10, 40]) expect((await v.mask({ time: 0, width: W, height: H, data: performanceFrame(SMALL, k) })).area).toBe(performanceTruth(SMALL, k).area);
    v.terminate();
  });

  it('uses the settings in force: a fixed threshold and no grow/shrink', async () => {
    const v = client();
    await withBackground(v);
    v.configure({ ...SETTINGS, params: { ...SETTINGS.params, threshold: 40, grow: 0 } });
    const m = await v.mask({ time: 0, width: W, height: H, data: performanceFrame(SMALL, 20) });
    expect(m.threshold).toBe(40);
    expect(m.area).toBe(performanceTruth(SMALL, 20, 0).area);
    v.terminate();
  });

  it('refuses frames before a background and a background without frames, with the reason', async () => {
    const v = client();
    await expect(v.mask({ time: 0, width: W, height: H, data: performanceFrame(SMALL, 20) })).rejects.toThrow(/capture the background first/);
    await expect(v.finishBackground(W, H)).rejects.toThrow(/no frames for the background/);
    // A frame of another size than the background is refused too.
    await withBackground(v);
    await expect(v.mask({ time: 0, width: 80, height: 60, data: new ArrayBuffer(80 * 60 * 4) })).rejects.toThrow(/no background for 80×60/);
    v.terminate();
  });

  it('a crashed worker fails what is pending and is started again, with its engine and settings, on the next request', async () => {
    const workers: LoopbackVisionWorker[] = [];
    const v = client(workers);
    await v.start();
    const pending = v.mask({ time: 0, width: W, height: H, data: performanceFrame(SMALL, 20) });
    workers[0]!.crash('out of memory');
    await expect(pending).rejects.toThrow(/vision worker failed: out of memory/);
    expect(v.started).toBe(false);
    const again = await v.start();
    expect(again.engine).toBe('ts');
    expect(workers).toHaveLength(2);
    expect(workers[1]!.received.map((m) => m.type)).toEqual(['init', 'settings']);
    await withBackground(v);
    expect((await v.mask({ time: 0, width: W, height: H, data: performanceFrame(SMALL, 20) })).area).toBe(performanceTruth(SMALL, 20).area);
    v.terminate();
  });
});
