import { describe, expect, it } from 'vitest';
import { figureMask, performancePose, type Performance } from '../../src/camera/figure';
import { centredGrid, gridSpecFor } from '../../src/camera/grid';
import { bodyImageGraph, maskThresholds } from '../../src/camera/graph';
import { loadMasksKernelNode } from '../../src/node/masksKernelNode';

const W = 320;
const H = 240;
const spec = gridSpecFor(W, H, 96);

function matrices(symmetricFrames: number, oneArmFrames: number) {
  const perf: Performance = { width: W, height: H, fps: 30, emptyFrames: 0, symmetricFrames, oneArmFrames };
  const n = symmetricFrames + oneArmFrames;
  const k = loadMasksKernelNode();
  k.configure(96);
  for (let f = 0; f < n; f++) k.setFrameGrid(f, centredGrid(figureMask(performancePose(perf, f)!, W, H), W, H, spec).grid);
  const z = new Float32Array(n * n), zs = new Float32Array(n * n);
  k.tile({ i0: 0, i1: n, j0: 0, j1: n }, z, zs);
  return { z, zs, n };
}

describe('motion graph of body images (through src/graph)', () => {
  it('both arms raised and lowered together: a symmetric palindrome of period 2 s between two symmetric states', () => {
    const { z, zs, n } = matrices(180, 0);
    const r = bodyImageGraph(z, zs, n, 30);
    expect(r.classification.labels[0]).toBe('symmetric-palindrome');
    expect(r.classification.period_s!).toBeCloseTo(2, 1);
    expect(r.classification.symmetricFraction).toBe(1);
    expect(r.graph.nodes.length).toBe(2);
    expect(r.graph.nodes.every((x) => x.symmetric)).toBe(true);
  });

  it('one arm waving: an asymmetric palindrome of period 1.5 s, no symmetric pose', () => {
    const { z, zs, n } = matrices(0, 180);
    const r = bodyImageGraph(z, zs, n, 30);
    expect(r.classification.labels[0]).toBe('asymmetric-palindrome');
    expect(r.classification.period_s!).toBeCloseTo(1.5, 1);
    expect(r.classification.symmetricFraction).toBe(0);
    expect(r.graph.nodes.some((x) => x.symmetric)).toBe(false);
  });

  it('both parts in one take: symmetric states first, asymmetric ones after', () => {
    const { z, zs, n } = matrices(120, 120);
    const r = bodyImageGraph(z, zs, n, 30);
    expect(r.classification.symmetricFraction).toBeCloseTo(0.5, 1);
    for (const node of r.graph.nodes) {
      const early = node.frames.every((f) => f <= 120);
      expect(node.symmetric).toBe(early);
    }
  });

  it('rejects levels outside (0, 1) and matrices of the wrong size', () => {
    expect(() => maskThresholds({ proximity: 1.2, symmetric: 0.9, stillness: 0.9, cluster: 0.9 })).toThrow(/proximity/);
    expect(() => bodyImageGraph(new Float32Array(3), new Float32Array(4), 2, 30)).toThrow(/n × n/);
  });
});
