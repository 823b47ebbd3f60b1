/**
 * The gesture protocol (docs/gestures.md §14): what the page's GestureClient
 * (src/gestures/client.ts) sends to the vision worker's GestureHost (src/gestures/host.ts) and
 * what comes back, through the project's worker client (src/lib/workerClient.ts). A request
 * that expects an answer carries an `id`; its answer (or its 'gesture-error') the same `id`.
 * Frames travel as transferred VideoFrames or RGBA ArrayBuffers; answers are plain data.
 */
import type { OverlayShape } from './overlay';
import type { GestureFrame } from './pipeline';
import type { RecogniserUpdate, SemaphoreEvent } from './recogniser';

/** One frame to read: RGBA bytes (rows down), or a VideoFrame the worker converts itself. */
export interface GestureFrameInput {
  /** Milliseconds (the frame's media time, or since the camera started): the recogniser's hold time runs on it. */
  time: number;
  width: number;
  height: number;
  data?: ArrayBuffer;
  frame?: VideoFrame;
}

export type GestureRequest =
  /**
   * Starts a session for frames of this size with the face cascade's bytes (the page fetches
   * the file the build ships, docs/gestures.md §2). Answered by 'gesture-ready' once opencv.js
   * runs and the templates are rendered.
   */
  | { type: 'gesture-init'; id: number; width: number; height: number; cascade: ArrayBuffer }
  /** One frame. Answered by 'gesture-frame'. */
  | ({ type: 'gesture-frame'; id: number } & GestureFrameInput)
  /** Forget the tracked face and the text spelled. */
  | { type: 'gesture-reset' };

export interface GestureReadyReply {
  type: 'gesture-ready';
  id: number;
  width: number;
  height: number;
  /** Templates rendered (the alphabet, numerals, cancel and the rest position). */
  templates: number;
  /** Milliseconds from the request to the session's start (opencv.js, the cascade, the templates). */
  ms: number;
}

/** Milliseconds in the worker for one frame, by stage. */
export interface GestureTimings {
  /** VideoFrame → RGBA (0 for RGBA frames). */
  convert: number;
  face: number;
  skin: number;
  blobs: number;
  /** Moments to the particle features and Ψ. */
  particles: number;
  recogniser: number;
  total: number;
}

export interface GestureFrameReply {
  type: 'gesture-frame';
  id: number;
  time: number;
  frame: GestureFrame;
  reading: RecogniserUpdate;
  /** What the overlays draw (pixels, rows down). */
  overlay: OverlayShape[];
  /** Every symbol read so far (mirrored ones flagged), and the text they spell. */
  events: SemaphoreEvent[];
  text: string;
  ms: GestureTimings;
}

export type GestureReply =
  | GestureReadyReply
  | GestureFrameReply
  | { type: 'gesture-error'; id?: number; message: string };

/** The vision worker takes both protocols: gesture messages are the ones named 'gesture-…'. */
export function isGestureRequest(m: { type: string }): m is GestureRequest {
  return m.type.startsWith('gesture-');
}
