/**
 * A synthesized motion recorded as a clip (docs/synthesis.md §6): the controller stepped for a
 * time, or until it reaches its target and finishes the path it is on, the frames gathered into
 * a Clip of the recording's own joints (so it can be drawn, measured, and written as AMC or BVH).
 */
import type { Clip } from '../mocap/types';
import type { PlayedPath, SynthesisController, SynthesisStatus } from './controller';
import type { SynthesisModel } from './model';

export interface SynthesisRecording {
  clip: Clip;
  played: PlayedPath[];
  /** Frames at which each path after the first starts (its first frame after the shared one). */
  transitions: number[];
  status: SynthesisStatus;
}

export interface RecordOptions {
  /** The longest it may run, seconds. */
  seconds: number;
  /** Stop once the target is reached (at the end of the path it is reached on). */
  stopWhenReached: boolean;
  /** Asked before every frame: true ends the recording there (a page's Stop keeps the walk so far). */
  stop?: () => boolean;
}

export function recordSynthesis(c: SynthesisController, options: Partial<RecordOptions> = {}): SynthesisRecording {
  const steps = recordingInChunks(c, options, Infinity);
  for (;;) {
    const r = steps.next();
    if (r.done) return r.value;
  }
}

/**
 * The same recording, `chunk` frames at a time: yields the frames recorded so far after every
 * chunk, so a page can let other work run between chunks; returns the recording at the end.
 */
export function* recordingInChunks(c: SynthesisController, options: Partial<RecordOptions> = {}, chunk = 240): Generator<number, SynthesisRecording> {
  const o: RecordOptions = { seconds: 30, stopWhenReached: true, ...options };
  const src = c.model.source.clip;
  const nj = src.joints.length;
  const maxFrames = Math.max(1, Math.floor(o.seconds * src.fps) + 1);
  let rotations = new Float64Array(Math.min(maxFrames, 4096) * nj * 4);
  let root = new Float64Array(Math.min(maxFrames, 4096) * 3);
  const transitions: number[] = [];
  let n = 0;
  let reached = false;
  while (n < maxFrames) {
    if (n > 0 && o.stop?.()) break;
    const fr = c.step();
    if (n * nj * 4 + nj * 4 > rotations.length) {
      const r = new Float64Array(rotations.length * 2); r.set(rotations); rotations = r;
      const t = new Float64Array(root.length * 2); t.set(root); root = t;
    }
    rotations.set(fr.rotations, n * nj * 4);
    for (let a = 0; a < 3; a++) root[n * 3 + a] = fr.root[a]! / src.metresPerUnit;
    if (fr.pathFrame === 1 && n > 1) transitions.push(n);
    n++;
    reached ||= c.status().reached;
    const path = c.model.paths[fr.path]!;
    if (o.stopWhenReached && reached && fr.pathFrame === path.frames.length - 1) break;
    if (n % chunk === 0) yield n;
  }
  const clip: Clip = {
    ...src,
    name: `${src.name} (synthesized)`,
    nFrames: n,
    rotations: rotations.slice(0, n * nj * 4),
    rootPosition: root.slice(0, n * 3),
    frameNumbers: Int32Array.from({ length: n }, (_, k) => k + 1),
  };
  return { clip, played: [...c.played()], transitions, status: c.status() };
}

/** One played path as the CLI's report and the page's export list it (docs/synthesis.md §7): file frames, 1-based, inclusive. */
export interface PathEntry {
  edge: string | null;
  fromState: string;
  toState: string;
  frames: [number, number];
  backward: boolean;
  mirrored: boolean;
}

/** The path sequence of a recording, states by name and frames as the recording's file frames. */
export function pathSequence(model: SynthesisModel, played: readonly PlayedPath[]): PathEntry[] {
  const clip = model.source.clip;
  const names = new Map(model.states.map((s) => [s.id, s.name]));
  const fileFrame = (i: number) => clip.frameNumbers[i]!;
  return played.map(({ path: p }) => ({
    edge: p.edge, fromState: names.get(p.from) ?? p.from, toState: names.get(p.to) ?? p.to,
    frames: [fileFrame(p.frames[0]!), fileFrame(p.frames[p.frames.length - 1]!)], backward: p.backward, mirrored: p.mirrored,
  }));
}

/** The path played at frame `frame` of a recording (the last one started by then) and the frame within it; null before the first. */
export function playedAt(played: readonly PlayedPath[], frame: number): { played: number; path: PlayedPath; pathFrame: number } | null {
  let lo = 0, hi = played.length - 1, k = -1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (played[mid]!.startFrame <= frame) { k = mid; lo = mid + 1; } else hi = mid - 1;
  }
  if (k < 0) return null;
  const path = played[k]!;
  return { played: k, path, pathFrame: Math.min(frame - path.startFrame, path.path.frames.length - 1) };
}
