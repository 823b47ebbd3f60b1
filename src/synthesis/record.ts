/**
 * A synthesized motion recorded as a clip (docs/synthesis.md §6): the controller stepped for a
 * time, or until it reaches its target and finishes the path it is on, the frames gathered into
 * a Clip of the recording's own joints (so it can be drawn, measured, and written as AMC or BVH).
 */
import type { Clip } from '../mocap/types';
import type { PlayedPath, SynthesisController, SynthesisStatus } from './controller';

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
}

export function recordSynthesis(c: SynthesisController, options: Partial<RecordOptions> = {}): SynthesisRecording {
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
