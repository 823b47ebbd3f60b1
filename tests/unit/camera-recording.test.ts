/**
 * A recording read out whole (src/camera/recording.ts, graph.ts): the .npy exports, the
 * triangle view's tiles and the motion graph's input, against the plain definition of Z/Z*
 * (src/camera/overlap.ts) and the performer's known motion; plus what the pipeline says about
 * the camera (webcam.ts) and about itself (stats.ts).
 */
import { describe, expect, it } from 'vitest';
import { figureMask, performancePose, type Performance } from '../../src/camera/figure';
import { maskThresholds, recordingGraphInput } from '../../src/camera/graph';
import { centredGrid, gridSpecFor } from '../../src/camera/grid';
import { loadMasksKernelNode } from '../../src/node/masksKernelNode';
import { maskOverlapTileReference } from '../../src/camera/overlap';
import { recordingNpy, recordingSource, recordingStem } from '../../src/camera/recording';
import { MaskSession } from '../../src/camera/session';
import { PipelineStats } from '../../src/camera/stats';
import { describeCameraError } from '../../src/camera/webcam';
import { analyzeMotion } from '../../src/graph';
import { isAbortError } from '../../src/lib/workerClient';
import { decodeNpy } from '../../src/similarity/npy';

const W = 320;
const H = 240;
const spec = gridSpecFor(W, H, 96);

function recorded(p: Performance): { session: MaskSession; grids: Uint8Array; n: number } {
  const n = p.emptyFrames + p.symmetricFrames + p.oneArmFrames;
  const session = new MaskSession(loadMasksKernelNode(), { grid: 96, window: 30 });
  const grids = new Uint8Array(n * 96 * 96);
  for (let k = 0; k < n; k++) {
    const pose = performancePose(p, k);
    const g = centredGrid(pose ? figureMask(pose, W, H) : new Uint8Array(W * H), W, H, spec).grid;
    grids.set(g, k * 96 * 96);
    session.append(g, { time: k / p.fps, area: 0, cx: 0, cy: 0, threshold: 16 });
  }
  return { session, grids, n };
}

describe('exports', () => {
  const { session, grids, n } = recorded({ width: W, height: H, fps: 30, emptyFrames: 3, symmetricFrames: 30, oneArmFrames: 30 });
  const refZ = new Float32Array(n * n), refZs = new Float32Array(n * n);
  maskOverlapTileReference(grids, 96, { i0: 0, i1: n, j0: 0, j1: n }, refZ, refZs);

  it('Z and Z* of the whole recording as two .npy files, named after the video', () => {
    const files = recordingNpy(session, recordingStem('my take (2).webm'));
    expect(files.map((f) => f.name)).toEqual(['my_take_2__Z.npy', 'my_take_2__Zstar.npy']);
    const z = decodeNpy(files[0]!.bytes), zs = decodeNpy(files[1]!.bytes);
    expect(z.shape).toEqual([n, n]);
    expect(Array.from(z.data)).toEqual(Array.from(refZ));
    expect(Array.from(zs.data)).toEqual(Array.from(refZs));
    expect(recordingStem('')).toBe('camera');
  });

  it('a recording longer than the export holds is sampled every k-th frame, and says so', () => {
    const files = recordingNpy(session, 'camera', 20);
    const step = Math.ceil(n / 20);
    const rows = Math.ceil(n / step);
    expect(files.map((f) => f.name)).toEqual([`camera_Z_step${step}.npy`, `camera_Zstar_step${step}.npy`]);
    const z = decodeNpy(files[0]!.bytes);
    expect(z.shape).toEqual([rows, rows]);
    for (let a = 0; a < rows; a++) for (let b = 0; b < rows; b++) expect(z.data[a * rows + b]).toBe(refZ[a * step * n + b * step]);
  });

  it('the triangle view reads the frames recorded when it was shown, tile by tile', async () => {
    const r = recorded({ width: W, height: H, fps: 30, emptyFrames: 0, symmetricFrames: 20, oneArmFrames: 0 });
    const src = recordingSource(r.session, 'camera');
    expect([src.n, src.kind, src.label]).toEqual([20, 'similarity', 'camera']);
    expect(src.fps).toBeCloseTo(30, 9);
    const t = await src.tile({ i0: 2, i1: 12, j0: 5, j1: 20, step: 2 }, new AbortController().signal);
    expect([t.rows, t.cols]).toEqual([5, 8]);
    const ref = new Float32Array(5 * 8), refS = new Float32Array(5 * 8);
    maskOverlapTileReference(r.grids, 96, { i0: 2, i1: 12, j0: 5, j1: 20, step: 2 }, ref, refS);
    expect(Array.from(t.a)).toEqual(Array.from(ref));
    expect(Array.from(t.b)).toEqual(Array.from(refS));
    const ctl = new AbortController();
    ctl.abort();
    await expect(src.tile({ i0: 0, i1: 1, j0: 0, j1: 1 }, ctl.signal)).rejects.toSatisfy(isAbortError);
  });
});

describe('the motion graph of a recording', () => {
  const perf: Performance = { width: W, height: H, fps: 30, emptyFrames: 0, symmetricFrames: 180, oneArmFrames: 0 };
  const { session, n } = recorded(perf);

  it('reads both arms raised and lowered together as a symmetric palindrome of period 2 s', () => {
    const input = recordingGraphInput(session);
    expect([input.n, input.frameOffset, input.frameStep]).toEqual([n, 1, 1]);
    // D = 1 − Z: the identity axis is at distance 0.
    expect(input.D[5 * n + 5]).toBe(0);
    const a = analyzeMotion(input, maskThresholds());
    expect(a.classification.labels[0]).toBe('symmetric-palindrome');
    expect(a.classification.period_s!).toBeCloseTo(2, 1);
    expect(a.graph.nodes.every((x) => x.symmetric)).toBe(true);
  });

  it('a longer recording is read on every k-th frame: the same motion, frames still the recording\'s (1-based)', () => {
    const input = recordingGraphInput(session, 60);
    expect([input.n, input.frameStep]).toEqual([60, 3]);
    expect(input.fps).toBeCloseTo(10, 6);
    const a = analyzeMotion(input, maskThresholds());
    expect(a.classification.labels[0]).toBe('symmetric-palindrome');
    expect(a.classification.period_s!).toBeCloseTo(2, 1);
    const frames = a.graph.nodes.flatMap((x) => x.frames);
    expect(frames.length).toBeGreaterThan(0);
    for (const f of frames) expect((f - 1) % 3).toBe(0);
  });
});

describe('what the panel says', () => {
  it('why the camera did not start, by the browser\'s error', () => {
    const named = (name: string) => Object.assign(new Error('x'), { name });
    expect(describeCameraError(named('NotAllowedError')).state).toBe('denied');
    expect(describeCameraError(named('NotAllowedError')).text).toMatch(/permission was denied.*video file/);
    expect(describeCameraError(named('NotFoundError')).state).toBe('no-camera');
    expect(describeCameraError(named('OverconstrainedError')).state).toBe('no-camera');
    expect(describeCameraError(named('NotReadableError')).text).toMatch(/in use by another program/);
    const other = describeCameraError(named('TypeError'));
    expect(other.state).toBe('error');
    expect(other.text).toMatch(/\(TypeError\)/);
    expect(describeCameraError(null).state).toBe('error');
  });

  it('frames per second over the last two seconds, smoothed milliseconds per frame', () => {
    const s = new PipelineStats();
    const ms = { convert: 1, mask: 2, grid: 1, total: 4 };
    for (let k = 0; k <= 90; k++) s.masked(ms, 1, (k * 1000) / 30);
    expect(s.fps).toBeCloseTo(30, 6);
    expect(s.msWorker).toBe(4);
    // A pause: only the answers of the last two seconds count.
    s.masked({ ...ms, total: 14 }, 1, 10_000);
    s.masked({ ...ms, total: 14 }, 1, 10_500);
    expect(s.fps).toBeCloseTo(2, 6);
    // Smoothing: each new time weighs a tenth.
    expect(s.msWorker).toBeCloseTo(0.9 * (0.9 * 4 + 1.4) + 1.4, 9);
    s.grabbed(3);
    expect(s.msGrab).toBe(3);
  });
});
