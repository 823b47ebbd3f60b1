/**
 * The vision worker's protocol (docs/camera.md §5): the page's VisionClient
 * (src/camera/visionClient.ts) and the worker's VisionHost (src/camera/visionHost.ts) speak it
 * through the project's worker client (src/lib/workerClient.ts). A request that expects an
 * answer carries an `id` and its answer (or its 'error') the same `id`. Frames travel as
 * transferred VideoFrames or RGBA ArrayBuffers; masks, overlays and thumbnails come back as
 * transferred ArrayBuffers.
 */
import type { MaskParams } from './image';

export type VisionEngine = 'opencv' | 'ts';

export interface VisionSettings {
  params: MaskParams;
  /** Grid side G of the centred masks. */
  grid: number;
  /** Width of the overlay picture sent back (≤ frame width). */
  overlayWidth: number;
  /** Side of the body-image thumbnail sent back. */
  thumb: number;
}

/** One frame to mask: RGBA bytes, or a VideoFrame the worker converts itself (off the page's thread). */
export interface FrameToMask {
  /** Seconds (the frame's media time, or since the camera started). */
  time: number;
  /** The size to process at. */
  width: number;
  height: number;
  data?: ArrayBuffer;
  frame?: VideoFrame;
}

export type VisionRequest =
  /** Answered by 'ready' once the engine runs (opencv.js loads in the background). */
  | { type: 'init'; id: number; engine: VisionEngine }
  | { type: 'settings'; settings: VisionSettings }
  /**
   * Frames of the background I0, sent as they are taken (a camera stalls when the page holds
   * on to many VideoFrames, and the worker is blocked while opencv.js loads): RGBA bytes, or
   * VideoFrames. `first` starts a new background; with `last` the worker takes the per-pixel
   * median of all frames since `first` and answers (only the last part carries an id).
   */
  | { type: 'background'; id?: number; width: number; height: number; frames: (ArrayBuffer | VideoFrame)[]; first: boolean; last: boolean }
  /** Answered by 'mask'. */
  | ({ type: 'frame'; id: number } & FrameToMask);

export interface ReadyReply {
  type: 'ready';
  id: number;
  engine: VisionEngine;
  loadMs: number;
  /** Why opencv.js was not used, when it was asked for. */
  fallbackReason?: string;
}

export interface BackgroundReply {
  type: 'background';
  id: number;
  width: number;
  height: number;
  /** Frames the median was taken over. */
  frames: number;
  /** 99.5th percentile of |I − I0| over the background frames, and the automatic threshold floor from it. */
  noise: number;
  floor: number;
}

export interface MaskReply {
  type: 'mask';
  id: number;
  time: number;
  width: number;
  height: number;
  threshold: number;
  /** Mask pixels at full resolution, and their centroid (pixel centres at x + ½). */
  area: number;
  cx: number;
  cy: number;
  /** G × G bytes, 0/1: the centred, downsampled mask ρ. */
  grid: ArrayBuffer;
  gridSize: number;
  count: number;
  /** RGBA tint of the mask at overlayWidth × overlayHeight. */
  overlay: ArrayBuffer;
  overlayWidth: number;
  overlayHeight: number;
  /** thumb × thumb RGBA body image. */
  thumb: ArrayBuffer;
  thumbSize: number;
  /** Milliseconds spent: frame → RGBA, mask (difference … components), grid (centring, downsampling, thumbnail), total in the worker. */
  ms: { convert: number; mask: number; grid: number; total: number };
}

export type VisionReply =
  | ReadyReply
  | BackgroundReply
  | MaskReply
  /** A failed request (with its id), or a problem with a message that expects no answer. */
  | { type: 'error'; id?: number; message: string };
