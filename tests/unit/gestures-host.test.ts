/**
 * Live gestures through the vision worker's messages, in this thread (docs/gestures.md §14):
 * the page's GestureClient talks to a GestureHost across an in-thread worker (structured
 * clone, transfers), started with the face cascade's bytes, fed rendered HELLO footage frame by
 * frame, answering each frame with its reading, overlay and the text; bad requests are answered
 * with errors that say what was wrong.
 */
import { describe, expect, it } from 'vitest';
import { clutter, SCENE_SKIN_TONES, secondModel } from '../../bench/gestureScenes';
import { GestureClient } from '../../src/gestures/client';
import { GestureHost } from '../../src/gestures/host';
import type { GestureFrameReply, GestureReply, GestureRequest } from '../../src/gestures/messages';
import { Raster } from '../../src/gestures/paint';
import { SpelledWord } from '../../src/gestures/spelling';
import { renderBody } from '../../src/gestures/vitruvian';
import { mulberry32 } from '../../src/mocap/synth/noise';
import { loadOpencvNode, readFaceCascade } from '../../src/node/gesturesNode';
import { InThreadWorker } from './inThreadWorker';

const W = 640;
const H = 480;

function connect(): GestureClient {
  return new GestureClient(() => new InThreadWorker<GestureRequest, GestureReply>((port) => {
    const host = new GestureHost((r, t) => port.post(r, t), loadOpencvNode);
    port.listen((m) => host.receive(m));
  }));
}

const cascade = () => {
  const bytes = readFaceCascade();
  return bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
};

describe('the gesture host behind the worker client', () => {
  it('refuses a frame before it is started, a frame of the wrong size, a bad size and a bad cascade', { timeout: 300_000 }, async () => {
    const g = connect();
    await expect(g.read({ time: 0, width: W, height: H, data: new ArrayBuffer(W * H * 4) })).rejects.toThrow(/before gesture-init/);
    // First in this process: opencv's file system keeps the first cascade written.
    await expect(g.start(W, H, new TextEncoder().encode('<xml/>').buffer as ArrayBuffer)).rejects.toThrow(/cascade/);
    const ready = await g.start(W, H, cascade());
    expect(ready).toMatchObject({ type: 'gesture-ready', width: W, height: H, templates: 29 });
    await expect(g.read({ time: 0, width: 320, height: 240, data: new ArrayBuffer(320 * 240 * 4) })).rejects.toThrow(/session is for 640×480/);
    await expect(g.read({ time: 0, width: W, height: H, data: new ArrayBuffer(10) })).rejects.toThrow(/needs 1228800/);
    await expect(g.read({ time: 0, width: W, height: H })).rejects.toThrow(/without pixels/);
    await expect(g.start(0, H, cascade())).rejects.toThrow(/bad frame size/);
    g.terminate();
  });

  it('spells HELLO from footage sent as frames, with overlays for the face, the blobs, α⃗ and η⃗', { timeout: 600_000 }, async () => {
    const g = connect();
    await g.start(W, H, cascade());
    const random = mulberry32(5);
    const background = new Raster(W, H);
    clutter(background, random);
    const model = secondModel(random, SCENE_SKIN_TONES[1]!);
    const word = new SpelledWord('HELLO');
    let last: GestureFrameReply | null = null;
    const kinds = new Set<string>();
    const statuses = new Set<string>();
    for (let t = 0; t <= word.durationMs; t += 100) {
      const r = new Raster(W, H);
      r.rgba.set(background.rgba);
      renderBody(r, model, { x: W / 2 + 20, y: 250, head: 52, ...word.at(t) });
      r.addNoise(6, random);
      const buffer = r.rgba.buffer as ArrayBuffer;
      last = await g.read({ time: t, width: W, height: H, data: buffer });
      // The frame's pixels moved to the worker rather than being copied.
      expect(buffer.byteLength).toBe(0);
      statuses.add(last.frame.status);
      if (last.frame.status === 'ok') {
        for (const s of last.overlay) kinds.add(s.kind);
        expect(last.frame.psi).toHaveLength(15);
      }
      // The stage timings are consecutive parts of the frame's time in the worker: each a
      // duration, together no more than the total.
      const { total, ...stages } = last.ms;
      expect(Object.keys(stages).sort()).toEqual(['blobs', 'convert', 'face', 'particles', 'recogniser', 'skin']);
      for (const [k, v] of Object.entries(stages)) expect(Number.isFinite(v) && v >= 0, `${k}: ${v}`).toBe(true);
      expect(Object.values(stages).reduce((a, v) => a + v, 0)).toBeLessThanOrEqual(total + 1e-6);
    }
    expect(last!.text).toBe('HELLO');
    expect(last!.events.map((e) => e.symbol)).toEqual(['H', 'E', 'L', 'L', 'O']);
    expect([...kinds].sort()).toEqual(['alpha', 'ellipse', 'eta', 'face']);
    expect(statuses.has('ok')).toBe(true);

    // A reset forgets the text; the session (and its templates) stays.
    g.reset();
    const blank = new Raster(W, H);
    blank.rgba.set(background.rgba);
    const after = await g.read({ time: 0, width: W, height: H, data: blank.rgba.buffer as ArrayBuffer });
    expect(after.text).toBe('');
    expect(after.frame.status).toBe('no-face');
    expect(after.frame.message).toMatch(/no face/);
    g.terminate();
  });
});
