/**
 * Messages between the camera panel and workers/vision.worker.ts. Frames travel as
 * transferred ArrayBuffers; the worker hands each frame's buffer back with its result so the
 * page can reuse it.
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

export type VisionRequest =
  | { type: 'init'; engine: VisionEngine }
  | { type: 'settings'; settings: VisionSettings }
  /**
   * Frames of the background I0, sent as they are taken (a camera stalls when the page holds
   * on to many VideoFrames, and the worker is blocked while opencv.js loads): RGBA bytes, or
   * VideoFrames. `first` starts a new background; with `last` the worker takes the per-pixel
   * median of all frames since `first`.
   */
  | { type: 'background'; width: number; height: number; frames: (ArrayBuffer | VideoFrame)[]; first: boolean; last: boolean }
  /**
   * One frame to mask: RGBA bytes, or a VideoFrame the worker converts itself (keeps the
   * colour conversion off the page's thread). width × height is the size to process at.
   */
  | { type: 'frame'; seq: number; time: number; width: number; height: number; data?: ArrayBuffer; frame?: VideoFrame };

export interface MaskReply {
  type: 'mask';
  seq: number;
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
  | { type: 'ready'; engine: VisionEngine; loadMs: number; fallbackReason?: string }
  | { type: 'background'; width: number; height: number; frames: number; noise: number; floor: number }
  | MaskReply
  | { type: 'error'; seq?: number; message: string };
