/**
 * The motion synthesiser, read back through the project's real parser path
 * (parseAsf → parseAmc → clipFromAmc → bodyState → mirrorState → distanceTileReference), must
 * show the motif each motion claims (thesis §3.4, docs/conventions.md §4–5) and honour its parameters.
 */
import { describe, expect, it } from 'vitest';
import { SYNTH_MOTIONS, clipFromSynth, eulerXYZ, synthesize, type SynthParams, type SynthResult } from '../../src/mocap/synth';
import { parseAsf } from '../../src/mocap/asf';
import { parseAmc } from '../../src/mocap/amc';
import { bodyState, mirrorState } from '../../src/mocap/state';
import { jointPositions } from '../../src/mocap/kinematics';
import { CMU_BONES } from '../../src/mocap/names';
import { qaxis, qeuler, qmul, readQuat, writeQuat } from '../../src/mocap/quat';
import type { Clip } from '../../src/mocap/types';
import { distanceTileReference } from '../../src/similarity/reference';
import { symmetricThreshold } from '../../src/similarity/sensitivity';
import { DEG } from '../../src/lib/constants';

/** 1 − cos(θ_s/2) with θ_s = 12° (docs/conventions.md §4.3). */
const SYMMETRIC = symmetricThreshold(12);


interface Analysis {
  clip: Clip;
  N: number;
  psi: Float64Array;
  /** D(i, j) and D*(i, j). */
  D: (i: number, j: number) => number;
  Ds: (i: number, j: number) => number;
  heading: Float64Array;
  rootXZ: Float64Array;
}

function analyseClip(clip: Clip): Analysis {
  const state = bodyState(clip);
  const mirror = mirrorState(state.psi, state.twin);
  const N = state.nFrames;
  const D = new Float64Array(N * N);
  const Ds = new Float64Array(N * N);
  distanceTileReference(state.psi, mirror, state.weights, { i0: 0, i1: N, j0: 0, j1: N }, D, Ds);
  return {
    clip, N, psi: state.psi, heading: state.heading, rootXZ: state.rootXZ,
    D: (i, j) => D[i * N + j]!, Ds: (i, j) => Ds[i * N + j]!,
  };
}

const cache = new Map<string, { r: SynthResult; a: Analysis }>();
function run(name: string, params: SynthParams = {}): { r: SynthResult; a: Analysis } {
  const key = `${name} ${JSON.stringify(params)}`;
  let hit = cache.get(key);
  if (!hit) {
    const r = synthesize(name, params);
    hit = { r, a: analyseClip(clipFromSynth(r)) };
    cache.set(key, hit);
  }
  return hit;
}

function median(v: number[]): number {
  const s = [...v].sort((x, y) => x - y);
  return s[Math.floor(s.length / 2)]!;
}

/** Median over i of f(i, i + lag). */
function lagMedian(a: Analysis, f: (i: number, j: number) => number, lag: number): number {
  const v: number[] = [];
  for (let i = 0; i + lag < a.N; i++) v.push(f(i, i + lag));
  return median(v);
}

/** Median of f over "random" lags: well away from multiples of P/2, deterministic. */
function randomLagMedian(a: Analysis, f: (i: number, j: number) => number, P: number): number {
  const v: number[] = [];
  let u = 0.5;
  for (let s = 0; s < 4000; s++) {
    u = (u + 0.6180339887498949) % 1;
    const i = Math.floor(u * a.N);
    const lag = 1 + Math.floor(((s * 0.7548776662466927) % 1) * (a.N - 1));
    const j = i + lag;
    if (j >= a.N) continue;
    const r = (lag / (P / 2)) % 1;
    if (r < 0.25 || r > 0.75) continue;
    v.push(f(i, j));
  }
  return median(v);
}

/** Max of f(i, j) along the anti-diagonal i + j = 2c for 1 ≤ (j − i)/2 ≤ reach. */
function antiDiagonalMax(a: Analysis, f: (i: number, j: number) => number, c: number, reach: number): number {
  const s = Math.round(2 * c);
  let m = 0;
  for (let i = Math.floor(s / 2) - 1; i >= 0 && s - i < a.N && (s - i - i) / 2 <= reach; i--) m = Math.max(m, f(i, s - i));
  return m;
}

function diagonal(a: Analysis, f: (i: number, j: number) => number): number[] {
  return Array.from({ length: a.N }, (_, i) => f(i, i));
}

function medianAll(a: Analysis, f: (i: number, j: number) => number): number {
  const v: number[] = [];
  for (let i = 0; i < a.N; i += 2) for (let j = i + 1; j < a.N; j += 3) v.push(f(i, j));
  return median(v);
}

describe('synthetic skeleton (ASF text)', () => {
  const r = synthesize('still', { duration: 0.5, fps: 30 });
  const sk = parseAsf(r.asf, 'synth.asf');

  it('has the 30 CMU bones with CMU units, root order and hierarchy', () => {
    expect(sk.bones.map((b) => b.name).sort()).toEqual([...CMU_BONES].sort());
    expect(sk.lengthScale).toBe(0.45);
    expect(sk.angleUnit).toBe('deg');
    expect(sk.rootOrder).toEqual(['TX', 'TY', 'TZ', 'RX', 'RY', 'RZ']);
    const parent = (n: string) => sk.bones[sk.bones[sk.byName.get(n)!]!.parent]!.name;
    expect([parent('lhipjoint'), parent('lfemur'), parent('rtoes'), parent('lowerback'), parent('rclavicle'), parent('lthumb'), parent('head')])
      .toEqual(['root', 'lhipjoint', 'rfoot', 'root', 'thorax', 'lwrist', 'upperneck']);
    const dof = (n: string) => sk.bones[sk.byName.get(n)!]!.dof;
    expect([dof('lfemur'), dof('ltibia'), dof('lfoot'), dof('rclavicle'), dof('rwrist'), dof('lhipjoint')])
      .toEqual([[0, 1, 2], [0], [0, 2], [1, 2], [1], []]);
  });

  it('is left/right mirror-symmetric (x → −x, axis (a, −b, −c))', () => {
    for (const b of sk.bones) {
      if (!/^l(?!ower)/.test(b.name)) continue;
      const twin = sk.bones[sk.byName.get(`r${b.name.slice(1)}`)!]!;
      expect(twin.length).toBeCloseTo(b.length, 9);
      expect(twin.direction[0]).toBeCloseTo(-b.direction[0], 6);
      expect(twin.direction[1]).toBeCloseTo(b.direction[1], 6);
      expect(twin.axis[1]).toBeCloseTo(-b.axis[1], 9);
      expect(twin.axis[2]).toBeCloseTo(-b.axis[2], 9);
    }
  });

  it('writes CMU-style AMC text: OML header, LF, frames from 1, 6 significant digits', () => {
    expect(r.amc.startsWith('#!OML:ASF synth\n:FULLY-SPECIFIED\n:DEGREES\n1\nroot ')).toBe(true);
    expect(r.amc.includes('\r')).toBe(false);
    expect(r.asf.includes('\r')).toBe(false);
    const numbers = r.amc.split('\n').filter((l) => /^[a-z]/.test(l)).flatMap((l) => l.split(' ').slice(1));
    expect(numbers.length).toBe(15 * 62);
    for (const n of numbers.slice(0, 2000)) {
      expect(Number.isFinite(Number(n))).toBe(true);
      expect(n.replace(/^-/, '').replace(/e.*$/, '').replace('.', '').replace(/^0+/, '').length).toBeLessThanOrEqual(6);
    }
    expect(r.nFrames).toBe(15);
    expect(parseAmc(r.amc, sk).nFrames).toBe(15);
  });

  it('stands like an adult: head about 1.7 m up, feet on the floor', () => {
    const clip = clipFromSynth(r);
    const p = jointPositions(clip, 0);
    const y = (n: string) => p[clip.joints.findIndex((j) => j.name === n) * 3 + 1]!;
    const x = (n: string) => p[clip.joints.findIndex((j) => j.name === n) * 3]!;
    expect(y('head')).toBeGreaterThan(1.6);
    expect(y('head')).toBeLessThan(1.8);
    for (const n of ['lfoot', 'rfoot', 'ltoes', 'rtoes']) {
      expect(y(n)).toBeGreaterThan(0);
      expect(y(n)).toBeLessThan(0.04);
    }
    // Left is +x (docs/conventions.md §1.1: x is the subject's left-right axis, CMU's left is +x).
    expect(x('lhumerus')).toBeGreaterThan(0.1);
    expect(x('rhumerus')).toBeLessThan(-0.1);
    expect(y('lradius')).toBeLessThan(y('lhumerus'));
  });
});

describe('walking on the stick figure', () => {
  const { r, a } = run('walking', { fps: 60, duration: 4, noise: 0 });
  const pos = jointPositions(a.clip);
  const nj = a.clip.joints.length;
  const J = (n: string) => a.clip.joints.findIndex((j) => j.name === n);
  const at = (f: number, j: number, k: number) => pos[(f * nj + j) * 3 + k]!;

  it('keeps the feet on the floor and planted feet still', () => {
    for (const foot of ['lfoot', 'rfoot', 'ltoes', 'rtoes']) {
      const j = J(foot);
      let lowest = Infinity;
      for (let f = 0; f < a.N; f++) lowest = Math.min(lowest, at(f, j, 1));
      expect(lowest).toBeGreaterThan(-0.005);
      expect(lowest).toBeLessThan(0.03);
    }
    // A foot is flat on the floor when its ankle is at its lowest: then ankle and ball stay put
    // (only the rolls on the heel at contact and on the ball at push-off move them a little).
    for (const side of ['l', 'r']) {
      const ankle = J(`${side}tibia`);
      const ball = J(`${side}foot`);
      let lowest = Infinity;
      for (let f = 0; f < a.N; f++) lowest = Math.min(lowest, at(f, ankle, 1));
      const speeds: number[] = [];
      for (let f = 1; f < a.N; f++) {
        if (at(f, ankle, 1) > lowest + 0.003 || at(f - 1, ankle, 1) > lowest + 0.003) continue;
        for (const j of [ankle, ball]) speeds.push(Math.hypot(at(f, j, 0) - at(f - 1, j, 0), at(f, j, 2) - at(f - 1, j, 2)) * r.fps);
      }
      expect(speeds.length).toBeGreaterThan(a.N / 3);
      expect(median(speeds)).toBeLessThan(0.01);
      expect(Math.max(...speeds)).toBeLessThan(0.25);
    }
  });

  it('moves forward along +z with a constant heading and a human pelvis height', () => {
    const speed = (a.rootXZ[(a.N - 1) * 2 + 1]! - a.rootXZ[1]!) / ((a.N - 1) / r.fps);
    expect(speed).toBeGreaterThan(0.9);
    expect(speed).toBeLessThan(1.5);
    expect(Math.abs(a.rootXZ[(a.N - 1) * 2]! - a.rootXZ[0]!)).toBeLessThan(0.05);
    expect(r.meta.expected.speed_mps).toBeCloseTo(speed, 1);
    for (let f = 0; f < a.N; f++) expect(Math.abs(a.heading[f]!)).toBeLessThan(6 * DEG);
    for (let f = 0; f < a.N; f++) {
      expect(at(f, 0, 1)).toBeGreaterThan(0.9);
      expect(at(f, 0, 1)).toBeLessThan(1.06);
    }
  });

  it('bends the knees like a walk: nearly straight in stance, about 60° in swing', () => {
    const knee = (f: number) => 2 * Math.acos(Math.min(1, Math.abs(a.clip.rotations[(f * nj + J('ltibia')) * 4]!))) / DEG;
    const k = Array.from({ length: a.N }, (_, f) => knee(f));
    expect(Math.min(...k)).toBeLessThan(15);
    expect(Math.max(...k)).toBeGreaterThan(50);
    expect(Math.max(...k)).toBeLessThan(80);
  });
});

describe('ground truth of the motifs (thesis §3.4)', () => {
  it('walking (anti-phase): D* at half the period far below D* at random lags; D small at the period', () => {
    const { r, a } = run('walking', { fps: 60, duration: 4 });
    const P = r.meta.expected.periodFrames!;
    expect(r.meta.expected.antiPhase).toBe(true);
    const dsHalf = lagMedian(a, a.Ds, Math.round(P / 2));
    const dsRandom = randomLagMedian(a, a.Ds, P);
    expect(dsHalf).toBeLessThan(dsRandom / 50);
    expect(lagMedian(a, a.D, Math.round(P))).toBeLessThan(randomLagMedian(a, a.D, P) / 50);
    // Half a period on is the mirror image, not the same pose.
    expect(lagMedian(a, a.D, Math.round(P / 2))).toBeGreaterThan(20 * dsHalf);
    // Never symmetric (red identity axis).
    expect(Math.min(...diagonal(a, a.Ds))).toBeGreaterThan(SYMMETRIC);
  });

  it('walking in place is anti-phase too, and never retraces its path', () => {
    const { r, a } = run('walking-in-place', { fps: 60, duration: 3 });
    const P = r.meta.expected.periodFrames!;
    expect(lagMedian(a, a.Ds, Math.round(P / 2))).toBeLessThan(randomLagMedian(a, a.Ds, P) / 50);
    expect(Math.abs(r.meta.expected.speed_mps)).toBeLessThan(0.02);
    const reach = Math.round(P / 4);
    for (let c = reach; c < a.N - reach; c += 2) expect(antiDiagonalMax(a, a.D, c, reach)).toBeGreaterThan(2e-3);
  });

  it('jumping jacks (symmetric palindrome): every D*_ii under the symmetric threshold; turning points reversed', () => {
    const { r, a } = run('jumping-jacks', { fps: 60, duration: 3 });
    const e = r.meta.expected;
    expect(e.symmetric).toBe(true);
    for (const d of diagonal(a, a.Ds)) expect(d).toBeLessThan(SYMMETRIC / 20);
    const P = e.periodFrames!;
    const md = medianAll(a, a.D);
    expect(lagMedian(a, a.D, Math.round(P))).toBeLessThan(md / 50);
    const inner = e.palindromeFrames.filter((c) => c >= P / 4 && c <= a.N - 1 - P / 4);
    expect(inner.length).toBeGreaterThanOrEqual(4);
    for (const c of inner) {
      expect(antiDiagonalMax(a, a.D, c, P / 4)).toBeLessThan(md / 50);
      // A quarter period away from a turning point there is no reversal.
      expect(antiDiagonalMax(a, a.D, c + P / 4, P / 4)).toBeGreaterThan(md);
    }
  });

  it('limping (asymmetric cycle): most D*_ii above the symmetric threshold, no mirror repetition', () => {
    const { r, a } = run('limping', { fps: 60, duration: 3 });
    const P = r.meta.expected.periodFrames!;
    expect(r.meta.expected.antiPhase).toBe(false);
    const above = diagonal(a, a.Ds).filter((d) => d > SYMMETRIC).length;
    expect(above / a.N).toBeGreaterThan(0.9);
    expect(lagMedian(a, a.D, Math.round(P))).toBeLessThan(randomLagMedian(a, a.D, P) / 50);
    // Unlike walking, half a period on is not the mirror image.
    expect(lagMedian(a, a.Ds, Math.round(P / 2))).toBeGreaterThan(randomLagMedian(a, a.Ds, P) / 3);
    const walking = run('walking', { fps: 60, duration: 4 }).a;
    expect(median(diagonal(a, a.Ds))).toBeGreaterThan(median(diagonal(walking, walking.Ds)));
  });

  it('jogging in place (anti-palindrome): D* small along the anti-diagonal at each change of legs', () => {
    const { r, a } = run('jogging-in-place', { fps: 60, duration: 3 });
    const e = r.meta.expected;
    const P = e.periodFrames!;
    const mds = medianAll(a, a.Ds);
    const centres = e.antiPalindromeFrames.filter((c) => c >= P / 4 && c <= a.N - 1 - P / 4);
    expect(centres.length).toBeGreaterThanOrEqual(6);
    for (const c of centres) {
      expect(antiDiagonalMax(a, a.Ds, c, P / 4)).toBeLessThan(mds / 50);
      expect(antiDiagonalMax(a, a.Ds, c + P / 8, P / 4)).toBeGreaterThan(mds / 3);
      // The pose it passes through is symmetric (white patch on the axis) …
      expect(a.Ds(Math.floor(c), Math.floor(c))).toBeLessThan(SYMMETRIC);
    }
    // … while at each knee lift it is not, and the lift itself is a palindrome (red crosshatch).
    for (const c of e.palindromeFrames.filter((x) => x >= P / 4 && x <= a.N - 1 - P / 4)) {
      expect(a.Ds(Math.round(c), Math.round(c))).toBeGreaterThan(SYMMETRIC);
      expect(antiDiagonalMax(a, a.D, c, P / 4)).toBeLessThan(medianAll(a, a.D) / 50);
    }
    expect(lagMedian(a, a.Ds, Math.round(P / 2))).toBeLessThan(mds / 50);
  });

  it('arm wave (asymmetric palindrome): D small along the anti-diagonal at turning points; poses asymmetric', () => {
    const { r, a } = run('arm-wave', { fps: 60, duration: 3.6 });
    const e = r.meta.expected;
    const W = e.periodFrames!;
    const md = medianAll(a, a.D);
    expect(e.palindromeFrames.length).toBeGreaterThanOrEqual(2);
    for (const c of e.palindromeFrames) {
      expect(antiDiagonalMax(a, a.D, c, W / 2)).toBeLessThan(md / 20);
      expect(antiDiagonalMax(a, a.D, c + W / 4, W / 4)).toBeGreaterThan(md / 3);
    }
    // The whole clip is mirrored in time about its middle.
    expect(antiDiagonalMax(a, a.D, (a.N - 1) / 2, a.N / 2)).toBeLessThan(md / 20);
    const asym = diagonal(a, a.Ds).filter((d) => d > SYMMETRIC).length;
    expect(asym / a.N).toBeGreaterThan(0.75);
    expect(e.symmetric).toBe(false);
  });

  it('butterfly (symmetric cycle): D*_ii symmetric, D small at the period, no reversals', () => {
    const { r, a } = run('butterfly', { fps: 30, duration: 4 });
    const P = r.meta.expected.periodFrames!;
    for (const d of diagonal(a, a.Ds)) expect(d).toBeLessThan(SYMMETRIC / 20);
    const md = medianAll(a, a.D);
    expect(lagMedian(a, a.D, Math.round(P))).toBeLessThan(md / 50);
    const reach = Math.round(P / 4);
    for (let c = reach; c < a.N - reach; c++) expect(antiDiagonalMax(a, a.D, c, reach)).toBeGreaterThan(md / 5);
  });

  it('side kicks: right kicks mirror the left ones; the turn is an anti-palindrome; heading turns 180°', () => {
    const { r, a } = run('side-kicks', { fps: 30 });
    const e = r.meta.expected;
    expect(e.mirrorPairs.length).toBeGreaterThanOrEqual(2);
    for (const [i, j] of e.mirrorPairs) {
      expect(a.Ds(i, j)).toBeLessThan(SYMMETRIC / 20);
      expect(a.D(i, j)).toBeGreaterThan(SYMMETRIC);
    }
    // Kicks on one side repeat (red stripes) at the kick period.
    const left = e.segments.find((s) => s.label === 'kicks-left')!;
    const P = Math.round(e.periodFrames!);
    for (let i = left.from; i + P < left.to; i += 3) expect(a.D(i, i + P)).toBeLessThan(1e-3);
    // The jump turn reads the same mirrored and backwards about its middle.
    const [c] = e.antiPalindromeFrames;
    expect(antiDiagonalMax(a, a.Ds, c!, e.turnReachFrames)).toBeLessThan(SYMMETRIC / 20);
    expect(antiDiagonalMax(a, a.D, c!, e.turnReachFrames)).toBeGreaterThan(SYMMETRIC);
    const turn = a.heading[a.N - 1]! - a.heading[0]!;
    expect(Math.abs(Math.abs(turn) - Math.PI)).toBeLessThan(10 * DEG);
    expect(e.headingChange_deg).toBeCloseTo(180, 6);
  });

  it('still: the speed D(i, i−1)·fps stays tiny (bright square on the axis)', () => {
    const { r, a } = run('still', { fps: 60, duration: 3 });
    const speed = Array.from({ length: a.N - 1 }, (_, i) => a.D(i + 1, i) * r.fps);
    const walking = run('walking', { fps: 60, duration: 4 });
    const walkSpeed = median(Array.from({ length: walking.a.N - 1 }, (_, i) => walking.a.D(i + 1, i) * 60));
    expect(Math.max(...speed)).toBeLessThan(walkSpeed / 20);
    expect(Math.max(...speed)).toBeLessThan(2e-4);
    for (const d of diagonal(a, a.Ds)) expect(d).toBeLessThan(SYMMETRIC / 20);
  });
});

describe('parameters', () => {
  it('is deterministic for a seed; the seed changes only the noise', () => {
    const a = synthesize('limping', { fps: 30, duration: 1.5, seed: 7 });
    const b = synthesize('limping', { fps: 30, duration: 1.5, seed: 7 });
    const c = synthesize('limping', { fps: 30, duration: 1.5, seed: 8 });
    expect(b.amc).toBe(a.amc);
    expect(b.asf).toBe(a.asf);
    expect(c.amc).not.toBe(a.amc);
    expect(c.asf).toBe(a.asf);
    expect(c.meta.expected).toEqual(a.meta.expected);
    const q0 = synthesize('limping', { fps: 30, duration: 1.5, seed: 7, noise: 0 });
    const q1 = synthesize('limping', { fps: 30, duration: 1.5, seed: 8, noise: 0 });
    expect(q1.amc).toBe(q0.amc);
  });

  it('duration and fps set the number of frames; fps resamples the same motion', () => {
    const r30 = synthesize('walking', { fps: 30, duration: 2, seed: 3 });
    const r60 = synthesize('walking', { fps: 60, duration: 2, seed: 3 });
    expect(r30.nFrames).toBe(60);
    expect(r60.nFrames).toBe(120);
    expect(synthesize('still', { fps: 25, duration: 1.3 }).nFrames).toBe(Math.round(1.3 * 25));
    const s30 = bodyState(clipFromSynth(r30));
    const s60 = bodyState(clipFromSynth(r60));
    expect(s30.fps).toBe(30);
    const S = s30.joints.length * 4;
    for (let k = 0; k < 60; k += 7) {
      const d = stateD(s30.psi.subarray(k * S, k * S + S), s60.psi.subarray(2 * k * S, 2 * k * S + S), s30.weights);
      expect(d).toBeLessThan(1e-9);
    }
  });

  it('period sets the repetition: the lag profile of D has its minimum at the new period', () => {
    for (const period of [0.8, 1.3]) {
      const { r, a } = run('walking', { fps: 30, duration: 3.2, period });
      expect(r.meta.period_s).toBe(period);
      expect(r.meta.expected.periodFrames).toBeCloseTo(period * 30, 9);
      let best = 0;
      let bestLag = 0;
      for (let lag = 8; lag < 45; lag++) {
        const m = lagMedian(a, a.D, lag);
        if (bestLag === 0 || m < best) { best = m; bestLag = lag; }
      }
      expect(Math.abs(bestLag - period * 30)).toBeLessThanOrEqual(1);
    }
  });

  it('amplitude scales the movement; amplitude 0 without noise is one pose held', () => {
    const full = run('butterfly', { fps: 30, duration: 2 }).a;
    const half = run('butterfly', { fps: 30, duration: 2, amplitude: 0.5 }).a;
    expect(medianAll(half, half.D)).toBeLessThan(medianAll(full, full.D) / 2);
    const none = analyseClip(clipFromSynth(synthesize('walking', { fps: 30, duration: 1, amplitude: 0, noise: 0 })));
    for (let i = 0; i < none.N; i += 5) for (let j = 0; j < none.N; j += 3) expect(none.D(i, j)).toBeLessThan(1e-12);
  });

  it('noise sets the level of D between repeated poses', () => {
    const P = 33; // 1.1 s at 30 fps
    const q = (noise: number) => { const { a } = run('walking', { fps: 30, duration: 3, noise }); return lagMedian(a, a.D, P); };
    expect(q(0)).toBeLessThan(1e-12);
    expect(q(0.3)).toBeGreaterThan(1e-7);
    expect(q(1)).toBeGreaterThan(5 * q(0.3));
  });

  it('rejects bad requests with a clear message', () => {
    expect(() => synthesize('moonwalk')).toThrow(/unknown motion "moonwalk".*walking/);
    expect(() => synthesize('walking', { duration: -1 })).toThrow(/duration/);
    expect(() => synthesize('walking', { fps: 0 })).toThrow(/fps/);
    expect(() => synthesize('walking', { amplitude: 3 })).toThrow(/amplitude/);
    expect(() => synthesize('walking', { period: Number.NaN })).toThrow(/period/);
    expect(() => synthesize('side-kicks', { duration: 3 })).toThrow(/side-kicks.*too short/);
    expect(() => synthesize('arm-wave', { duration: 1 })).toThrow(/arm-wave/);
  });

  it('lists every motion with its motif and a reading for the gallery', () => {
    expect(SYNTH_MOTIONS.map((m) => m.name).sort()).toEqual(
      ['arm-wave', 'butterfly', 'jogging-in-place', 'jumping-jacks', 'limping', 'side-kicks', 'still', 'walking', 'walking-in-place', 'walking-turns']);
    for (const m of SYNTH_MOTIONS) {
      expect(m.reading.length).toBeGreaterThan(40);
      expect(m.motif.length).toBeGreaterThan(5);
      const r = synthesize(m.name, { fps: 10, duration: m.defaultDuration });
      expect(r.meta.motif).toBe(m.motif);
      expect(r.meta.period_s).toBe(m.defaultPeriod);
    }
  });
});

function stateD(a: ArrayLike<number>, b: ArrayLike<number>, w: ArrayLike<number>): number {
  let d = 0;
  for (let k = 0; k < w.length; k++) {
    const o = k * 4;
    d += w[k]! * (1 - Math.abs(a[o]! * b[o]! + a[o + 1]! * b[o + 1]! + a[o + 2]! * b[o + 2]! + a[o + 3]! * b[o + 3]!));
  }
  return d;
}

/** Mirror of an AMC text on the (mirror-symmetric) synthetic skeleton: swap l/r, negate TX, ry, rz. */
function mirrorAmc(amc: string, asf: string): string {
  const sk = parseAsf(asf);
  return amc.split('\n').map((line) => {
    const parts = line.split(' ');
    const name = parts[0]!;
    if (name === 'root') {
      const v = parts.slice(1).map(Number);
      return ['root', -v[0]!, v[1]!, v[2]!, v[3]!, -v[4]!, -v[5]!].join(' ');
    }
    const b = sk.byName.get(name);
    if (b === undefined) return line;
    const twin = /^[lr](?!ower)/.test(name) ? (name[0] === 'l' ? 'r' : 'l') + name.slice(1) : name;
    const dof = sk.bones[b]!.dof;
    return [twin, ...parts.slice(1).map((x, k) => (dof[k] === 0 ? x : String(-Number(x))))].join(' ');
  }).join('\n');
}

/** Turns the whole clip by `yaw` about the vertical and moves it on the floor, through the AMC root channels. */
function moveAmc(amc: string, yaw: number, dx: number, dz: number): string {
  const c = Math.cos(yaw);
  const s = Math.sin(yaw);
  return amc.split('\n').map((line) => {
    if (!line.startsWith('root ')) return line;
    const v = line.split(' ').slice(1).map(Number);
    const q = qmul(qaxis(1, yaw), qeuler([0, 1, 2], [v[3]! * DEG, v[4]! * DEG, v[5]! * DEG]));
    const e = eulerXYZ(q);
    const x = c * v[0]! + s * v[2]! + dx;
    const z = -s * v[0]! + c * v[2]! + dz;
    return ['root', x, v[1]!, z, e[0] / DEG, e[1] / DEG, e[2] / DEG].map((t) => (typeof t === 'number' ? t.toPrecision(8) : t)).join(' ');
  }).join('\n');
}

describe('identities of D and D* on synthetic motion (docs/conventions.md §4.1)', () => {
  const base = synthesize('limping', { fps: 30, duration: 2, seed: 11 });
  const a = analyseClip(clipFromSynth(base));

  it('D_aa = 0, D_ab = D_ba, D*_ab = D*_ba', () => {
    for (let i = 0; i < a.N; i++) {
      expect(Math.abs(a.D(i, i))).toBeLessThan(1e-12);
      for (let j = 0; j < a.N; j += 5) {
        expect(a.D(i, j)).toBeCloseTo(a.D(j, i), 12);
        expect(a.Ds(i, j)).toBeCloseTo(a.Ds(j, i), 12);
      }
    }
  });

  it('D*_aa = 0 exactly for symmetric poses and only for them', () => {
    const sym = analyseClip(clipFromSynth(synthesize('jumping-jacks', { fps: 30, duration: 1, noise: 0 })));
    for (const d of diagonal(sym, sym.Ds)) expect(d).toBeLessThan(1e-12);
    const walk = analyseClip(clipFromSynth(synthesize('walking', { fps: 30, duration: 1, noise: 0 })));
    for (const d of diagonal(walk, walk.Ds)) expect(d).toBeGreaterThan(1e-3);
  });

  it('mirroring the whole clip (through the AMC text) gives WΨ and leaves Z and Z* unchanged', () => {
    const m = analyseClip(clipFromSynth({ ...base, amc: mirrorAmc(base.amc, base.asf) }));
    const state = bodyState(a.clip);
    const W = mirrorState(state.psi, state.twin);
    const S = state.joints.length * 4;
    for (let f = 0; f < a.N; f += 4) {
      expect(stateD(m.psi.subarray(f * S, f * S + S), W.subarray(f * S, f * S + S), state.weights)).toBeLessThan(1e-12);
    }
    for (let i = 0; i < a.N; i += 2) {
      for (let j = 0; j < a.N; j += 3) {
        expect(m.D(i, j)).toBeCloseTo(a.D(i, j), 10);
        expect(m.Ds(i, j)).toBeCloseTo(a.Ds(i, j), 10);
      }
    }
  });

  it('turning the clip about the vertical and moving it on the floor changes nothing', () => {
    const moved = analyseClip(clipFromSynth({ ...base, amc: moveAmc(base.amc, 2.1, 40, -75) }));
    expect(Math.abs(moved.rootXZ[0]! - a.rootXZ[0]!)).toBeGreaterThan(0.5);
    for (let i = 0; i < a.N; i += 2) {
      for (let j = 0; j < a.N; j += 3) {
        expect(moved.D(i, j)).toBeCloseTo(a.D(i, j), 8);
        expect(moved.Ds(i, j)).toBeCloseTo(a.Ds(i, j), 8);
      }
    }
    // Also directly on the clip's rotations (no text rounding): Ψ is unchanged.
    const clip = a.clip;
    const nj = clip.joints.length;
    const rot = Float64Array.from(clip.rotations);
    const pos = Float64Array.from(clip.rootPosition);
    for (let f = 0; f < clip.nFrames; f++) {
      writeQuat(rot, f * nj * 4, qmul(qaxis(1, -0.7), readQuat(rot, f * nj * 4)));
      pos[f * 3] = pos[f * 3]! + 12;
    }
    const turned = bodyState({ ...clip, rotations: rot, rootPosition: pos });
    const original = bodyState(clip);
    for (let k = 0; k < original.psi.length; k++) expect(Math.abs(turned.psi[k]! - original.psi[k]!)).toBeLessThan(1e-12);
  });
});

describe('walking with turns (the synthesiser steers its walk on the floor)', () => {
  const straight = clipFromSynth(synthesize('walking', { duration: 10, noise: 0 }));
  const turning = clipFromSynth(synthesize('walking-turns', { duration: 10, noise: 0 }));
  const a = bodyState(straight);
  const b = bodyState(turning);

  it('has the straight walk\'s body state: only the heading and the place on the floor change', () => {
    let worst = 0;
    for (let k = 0; k < a.psi.length; k++) worst = Math.max(worst, Math.abs(Math.abs(a.psi[k]!) - Math.abs(b.psi[k]!)));
    // The AMC text keeps 6 decimals of a degree: the rebuilt Ψ agrees to that rounding.
    expect(worst).toBeLessThan(1e-4);
  });

  it('turns 45° a step in its curves, left then right: the heading swings by half a turn each way', () => {
    const h = b.heading;
    const fps = turning.fps;
    // Programme (walkingTurns.ts): 2 cycles straight, 2 cycles left (4 steps of 45°), 1 straight, 2 right.
    const at = (t: number) => h[Math.round(t * fps)]! / DEG;
    expect(Math.abs(at(2.2) - at(0))).toBeLessThan(3);
    expect(at(4.4) - at(2.2)).toBeGreaterThan(170);
    expect(at(4.4) - at(2.2)).toBeLessThan(190);
    expect(at(7.7) - at(5.5)).toBeLessThan(-170);
    // The straight walk only sways (pelvis yaw).
    expect((Math.max(...a.heading) - Math.min(...a.heading)) / DEG).toBeLessThan(15);
  });

  it('pivots on the stance foot: a foot on the floor moves no faster than in the straight walk', () => {
    const speedOnFloor = (clip: Clip) => {
      const p = jointPositions(clip);
      const nj = clip.joints.length;
      const toes = ['ltoes', 'rtoes'].map((n) => clip.joints.findIndex((j) => j.name === n));
      const speeds: number[] = [];
      for (let f = 1; f < clip.nFrames; f++) {
        for (const j of toes) {
          const o = (f * nj + j) * 3;
          if (p[o + 1]! > 0.03) continue;
          speeds.push(Math.hypot(p[o]! - p[o - nj * 3]!, p[o + 2]! - p[o - nj * 3 + 2]!) * clip.fps);
        }
      }
      speeds.sort((x, y) => x - y);
      return speeds[Math.floor(0.95 * (speeds.length - 1))]!;
    };
    expect(speedOnFloor(turning)).toBeLessThan(Math.max(0.25, 1.5 * speedOnFloor(straight)));
  });
});
