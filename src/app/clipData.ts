/**
 * A loaded clip as the page holds it, and the messages of the parse worker. Plain data (typed
 * arrays) so it crosses the worker boundary by transfer.
 */
import type { Clip, Side } from '../mocap/types';

/** Ψ and the per-frame channels the analysis and the figure need (MATH.md §2-4). */
export interface ClipState {
  /** State joints (canonical names), in Ψ order. */
  joints: string[];
  /** Normalised weights, per state joint. */
  weights: Float64Array;
  /** Mirror twin of each state joint. */
  twin: Int32Array;
  side: Side[];
  /** nFrames × joints × 4, float32 for the kernels. */
  psi: Float32Array;
  /** Root heading about +y (radians, unwrapped), per frame. */
  heading: Float64Array;
  /** Horizontal root position (x, z), metres, per frame. */
  rootXZ: Float64Array;
  rootY: Float64Array;
  /** Model joints the clip lacks. */
  missing: string[];
}

export interface SynthInfo {
  name: string;
  title: string;
  motif: string;
  reading: string;
  /** The generated files, for "Download as ASF/AMC". */
  asf: string;
  amc: string;
}

export interface LoadedClip {
  /** Unique within the page. */
  id: string;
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
  /** |dΨ/dt| = D(Ψ_i, Ψ_(i−1)) · fps per frame (MATH.md §4); frame 0 repeats frame 1. */
  speed: Float32Array;
  /** Remarks for the status line (trimmed rest pose, missing joints, pairing). */
  notes: string[];
  synth?: SynthInfo;
}

/** A clip as the worker sends it (the page adds the id). */
export type ParsedClip = Omit<LoadedClip, 'id'>;

export type ParseRequest =
  | { type: 'amc'; id: number; asf: File; amc: File }
  | { type: 'bvh'; id: number; file: File }
  | { type: 'asf'; id: number; file: File }
  | { type: 'synth'; id: number; name: string };

export type ParseReply =
  | { type: 'progress'; id: number; fraction: number; file: string }
  | { type: 'clip'; id: number; clip: ParsedClip }
  | { type: 'skeleton'; id: number; file: string; bones: number }
  | { type: 'error'; id: number; file: string; line: number; problem: string };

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
