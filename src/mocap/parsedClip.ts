/**
 * A clip read for the page: the parsed rotations, Ψ and the tracks the analysis and the figure
 * need, the joint positions and the speed track. Plain data (typed arrays), so it crosses from
 * the parse worker to the page by transfer (see src/mocap/messages.ts); the page adds an id
 * (src/app/clipData.ts).
 */
import type { Clip } from './types';
import type { BodyState } from './state';

/**
 * Ψ and the per-frame channels (docs/conventions.md §2): the body state of the
 * clip as src/mocap/state.ts computes it, less what the clip itself says (name, fps, frames),
 * with Ψ in float32 for the kernels.
 */
export type ClipState = Omit<BodyState, 'name' | 'fps' | 'nFrames' | 'psi'> & {
  /** nFrames × joints × 4, float32 for the kernels. */
  psi: Float32Array;
};

export interface SynthInfo {
  name: string;
  title: string;
  motif: string;
  reading: string;
  /** The generated files, for "Download as ASF/AMC". */
  asf: string;
  amc: string;
}

export interface ParsedClip {
  /** What the status line calls it: the AMC/BVH file name, or the synthetic motion's name. */
  name: string;
  /** The files it was read from. */
  files: string[];
  origin: 'amc' | 'bvh' | 'synth';
  fps: number;
  nFrames: number;
  /** Joint rotations and root track as parsed. */
  clip: Clip;
  state: ClipState;
  /** Joint positions for the stick figure: nFrames × clip.joints × 3, metres, y up. */
  positions: Float32Array;
  /** |dΨ/dt| = D(Ψ_i, Ψ_(i−1)) · fps per frame (see src/similarity/prepare.ts); frame 0 repeats frame 1. */
  speed: Float32Array;
  /** Remarks for the status line (trimmed rest pose, missing joints, pairing). */
  notes: string[];
  synth?: SynthInfo;
  /** The ASF the AMC was read with (its file name and text; a few kB), so what is made of the clip can be written as AMC on it. */
  asf?: { name: string; text: string };
}

/** The buffers of a parsed clip, for postMessage's transfer list. */
export function clipTransfers(c: ParsedClip): ArrayBuffer[] {
  const arrays = [
    c.clip.rotations, c.clip.rootPosition, c.clip.frameNumbers,
    c.state.weights, c.state.twin, c.state.psi, c.state.heading, c.state.rootXZ, c.state.rootY,
    c.positions, c.speed,
  ];
  const seen = new Set<ArrayBuffer>();
  for (const a of arrays) if (a.buffer instanceof ArrayBuffer) seen.add(a.buffer);
  return [...seen];
}
