/**
 * Live gestures on the page (docs/gestures.md §14): a source (the webcam in real time, or a
 * video file frame by frame) → the frame pump → the gesture session in the vision worker →
 * each frame's reading, the text spelled, and a recording of the gesture states for the live
 * Z/Z* plot and the motion graph. It holds the session's state and reports through events; the
 * gesture view (src/views/gesturePanel.ts) draws them and forwards the user's input here.
 *
 *   const g = new LiveGestures({ video });
 *   g.on('reading', (r) => draw(r));
 *   await g.startWebcam();   …   g.stop();
 *
 * Page only (the webcam, the <video>, fetching the face cascade the site ships). Nothing leaves
 * the machine: frames go to the page's own worker and nowhere else.
 */
import type { WorkerLike } from '../lib/workerClient';
import { isAbortError } from '../lib/workerClient';
import { InFlight, LivePump, processSize, pumpFrames } from '../camera/pump';
import { notAVideo, openVideoFrames, undecodableVideo, type VideoFrames } from '../camera/videoFile';
import { FrameCallbacks, VideoGrabber } from '../camera/videoGrab';
import { EventHub } from '../lib/events';
import { describeCameraError, NO_CAMERA_ACCESS, openWebcam, stopStream, webcamAvailable } from '../camera/webcam';
import { GestureClient } from '../gestures/client';
import type { GestureFrameReply, GestureReadyReply, GestureTimings } from '../gestures/messages';
import { GestureRecording } from '../gestures/recording';
import type { SemaphoreEvent } from '../gestures/recogniser';

/** The face cascade's file in the site's root (the build copies it there, docs/gestures.md §2). */
export const FACE_CASCADE_FILE = 'haarcascade_frontalface_default.xml';

export type GestureLiveState = 'idle' | 'starting' | 'live' | 'video' | 'denied' | 'no-camera' | 'error';

export interface GestureLiveEvents {
  state: GestureLiveState;
  /** What to tell the user now (problems with the source or the worker; a frame's own message comes with 'reading'). */
  message: { text: string; error: boolean };
  /** The session runs in the worker (templates rendered). */
  ready: GestureReadyReply;
  /** A file's frame, about to go to the worker (draw it now: it is transferred after). */
  picture: { frame: VideoFrame; width: number; height: number };
  /** A frame was read (`index`: its place in the recording of states, −1 when it had none). */
  reading: { reply: GestureFrameReply; index: number };
  /** The symbols read so far and the text they spell (sent when they change). */
  text: { text: string; events: SemaphoreEvent[] };
  /** Frames dropped from the live source so far. */
  dropped: number;
  /** The recording of states was emptied. */
  reset: undefined;
  stopped: undefined;
  /** Every frame of the file was read. */
  fileDone: undefined;
}

export interface LiveGesturesDeps {
  /** Where the webcam plays (and where the seeking fallback plays a file). */
  video: HTMLVideoElement;
  createWorker?: () => WorkerLike;
  /** The face cascade's bytes (default: fetched from the site). */
  cascade?: () => Promise<ArrayBuffer>;
  clock?: () => number;
}

/** Smoothed per-frame measurements: frames a second over the last 2 s, and ms by stage. */
export class GestureStats {
  fps = 0;
  ms: GestureTimings = { convert: 0, face: 0, skin: 0, blobs: 0, particles: 0, recogniser: 0, total: 0 };
  /** Page ms per frame: grabbing it and handling its answer. */
  msPage = 0;
  frames = 0;
  private readonly answered: number[] = [];

  read(ms: GestureTimings, pageMs: number, now: number): void {
    this.frames++;
    const k = this.frames === 1 ? 1 : 0.1;
    for (const key of Object.keys(ms) as (keyof GestureTimings)[]) this.ms[key] += k * (ms[key] - this.ms[key]);
    this.msPage += k * (pageMs - this.msPage);
    const a = this.answered;
    a.push(now);
    while (a.length && now - a[0]! > 2000) a.shift();
    this.fps = a.length > 1 ? (a.length - 1) / ((a[a.length - 1]! - a[0]!) / 1000) : 0;
  }

  reset(): void {
    this.frames = 0;
    this.fps = 0;
    this.msPage = 0;
    this.answered.length = 0;
    for (const key of Object.keys(this.ms) as (keyof GestureTimings)[]) this.ms[key] = 0;
  }
}

export class LiveGestures {
  readonly recording = new GestureRecording();
  readonly stats = new GestureStats();
  private readonly video: HTMLVideoElement;
  private readonly grabber: VideoGrabber;
  private readonly createWorker: () => WorkerLike;
  private readonly cascade: () => Promise<ArrayBuffer>;
  private readonly clock: () => number;
  private readonly events = new EventHub<GestureLiveEvents>();
  private readonly inFlight = new InFlight();
  private readonly pump: LivePump;
  private client: GestureClient | null = null;
  private cascadeBytes: Promise<ArrayBuffer> | null = null;
  private current: GestureLiveState = 'idle';
  private run = new AbortController();
  private stream: MediaStream | null = null;
  private videoSource: VideoFrames | null = null;
  private readonly frameCallbacks: FrameCallbacks;
  private sessionReady = false;
  private sessionGate: Promise<boolean> = Promise.resolve(false);
  private t0 = 0;
  private name = '';
  private lastText = '';
  private lastEvents = 0;
  private last: GestureFrameReply | null = null;
  private destroyed = false;
  /** Counts clears: answers to frames sent before the last one are dropped. */
  private generation = 0;

  constructor(deps: LiveGesturesDeps) {
    this.video = deps.video;
    this.grabber = new VideoGrabber(deps.video);
    this.frameCallbacks = new FrameCallbacks(deps.video);
    this.createWorker = deps.createWorker ?? (() => new Worker(new URL('../../workers/vision.worker.ts', import.meta.url), { type: 'module' }));
    this.cascade = deps.cascade ?? fetchFaceCascade;
    this.clock = deps.clock ?? (() => performance.now());
    this.pump = new LivePump(this.inFlight, (n) => this.emit('dropped', n));
  }

  get state(): GestureLiveState { return this.current; }
  get dropped(): number { return this.pump.dropped; }
  get running(): boolean { return this.current === 'live' || this.current === 'video'; }
  /** Frames come in real time (the webcam), so some may be dropped; a file's never are. */
  get realTime(): boolean { return !this.name; }
  get fileName(): string { return this.name; }
  get lastReply(): GestureFrameReply | null { return this.last; }

  on<K extends keyof GestureLiveEvents>(event: K, fn: (e: GestureLiveEvents[K]) => void): () => void {
    return this.events.on(event, fn);
  }

  private emit<K extends keyof GestureLiveEvents>(event: K, e: GestureLiveEvents[K]): void {
    this.events.emit(event, e);
  }

  private say(text: string, error = false): void { this.emit('message', { text, error }); }

  private setState(s: GestureLiveState): void {
    this.current = s;
    this.emit('state', s);
  }

  /** The worker's session for w × h frames (the worker and the cascade on first use). */
  private async startSession(w: number, h: number): Promise<GestureReadyReply> {
    this.client ??= new GestureClient(this.createWorker);
    this.cascadeBytes ??= this.cascade();
    this.cascadeBytes.catch(() => { this.cascadeBytes = null; });
    const bytes = await this.cascadeBytes;
    return this.client.start(w, h, bytes);
  }

  private async sessionFor(w: number, h: number, run: AbortSignal): Promise<boolean> {
    this.say('Starting the gesture reader (opencv.js, the face detector and the semaphore templates)…');
    try {
      const ready = await this.startSession(w, h);
      if (run.aborted) return false;
      this.sessionReady = true;
      this.emit('ready', ready);
      return true;
    } catch (e) {
      if (run.aborted) return false;
      this.setState('error');
      this.say(`The gesture reader could not start: ${errorText(e)}`, true);
      return false;
    }
  }

  /** Forget the text and the recorded states (the session stays). */
  clear(): void {
    this.client?.reset();
    // Frames already with the worker were read before the reset: their text is the old one.
    this.generation++;
    this.lastText = '';
    this.lastEvents = 0;
    this.recording.reset();
    this.emit('text', { text: '', events: [] });
    this.emit('reset', undefined);
  }

  private beginSource(name: string): void {
    this.name = name;
    this.pump.resetCount();
    this.stats.reset();
    this.last = null;
    this.sessionReady = false;
    this.clear();
  }

  async startWebcam(): Promise<void> {
    if (this.current === 'live' || this.current === 'starting') return;
    this.stop();
    const run = this.run.signal;
    this.setState('starting');
    this.say('Asking for the camera…');
    if (!webcamAvailable()) {
      this.setState('no-camera');
      this.say(NO_CAMERA_ACCESS, true);
      return;
    }
    // The worker, opencv.js and the cascade load while the permission prompt is up.
    this.client ??= new GestureClient(this.createWorker);
    let stream: MediaStream;
    try {
      stream = await openWebcam();
    } catch (e) {
      if (run.aborted) return;
      const d = describeCameraError(e);
      this.setState(d.state);
      this.say(d.text, true);
      return;
    }
    if (this.destroyed || run.aborted) { stopStream(stream); return; }
    this.stream = stream;
    this.beginSource('');
    this.video.srcObject = stream;
    try { await this.video.play(); } catch { /* a muted stream may autoplay; metadata follows */ }
    while (!this.grabber.ready && !run.aborted) await this.grabber.nextFrame(run);
    if (run.aborted) return;
    const { w, h } = this.grabber.size();
    this.setState('live');
    this.sessionGate = this.sessionFor(w, h, run);
    if (!(await this.sessionGate)) return;
    this.t0 = this.clock();
    this.say('Reading gestures: face the camera with both forearms bare, and signal.');
    this.pump.idle();
    this.scheduleFrame();
  }

  /** Reads a video file, every frame in order (the hold times run on the file's own clock). */
  async openVideo(file: File): Promise<void> {
    this.stop();
    const notVideo = notAVideo(file);
    if (notVideo) {
      this.setState('error');
      this.say(notVideo, true);
      return;
    }
    const run = this.run.signal;
    this.setState('starting');
    this.beginSource(file.name);
    this.say(`Opening ${file.name}…`);
    let source: VideoFrames;
    try {
      source = await openVideoFrames(file, this.video);
    } catch (e) {
      if (run.aborted) return;
      this.setState('error');
      this.say(undecodableVideo(file.name, e), true);
      return;
    }
    if (run.aborted) { source.close(); return; }
    this.videoSource = source;
    let size: { w: number; h: number } | null = null;
    this.setState('video');
    try {
      const total = source.frameCount;
      const done = await pumpFrames(source.frames(), this.inFlight, run, ({ frame, index, time }) => {
        size ??= processSize(frame.displayWidth, frame.displayHeight);
        const { w, h } = size;
        this.emit('picture', { frame, width: w, height: h });
        this.send({ time: time * 1000, width: w, height: h, frame }, run, index === 0 ? w : 0, h);
        if (index % 15 === 14) this.say(`${file.name}: reading every frame… ${index + 1} of ${total}`);
        return true;
      });
      if (!done) return;
      this.say(`${file.name}: all ${this.stats.frames} frames read.`);
      this.setState('idle');
      this.emit('fileDone', undefined);
    } catch (e) {
      if (run.aborted) return;
      this.setState('error');
      this.say(`${file.name}: ${errorText(e)}`, true);
    }
  }

  stop(text?: string): void {
    this.run.abort();
    this.run = new AbortController();
    this.videoSource?.close();
    this.videoSource = null;
    if (this.stream) { stopStream(this.stream); this.stream = null; }
    this.frameCallbacks.cancel();
    this.inFlight.reset();
    this.pump.idle();
    this.video.pause();
    this.video.srcObject = null;
    if (this.current === 'live' || this.current === 'video' || this.current === 'starting') this.setState('idle');
    if (text) this.say(text);
    this.emit('stopped', undefined);
  }

  /** The user's Stop: says what was read and what stays. */
  stopReading(): void {
    const live = this.current === 'live';
    this.stop(`Stopped after ${this.stats.frames} frames${live ? ` (${this.dropped} dropped while the reader was behind)` : ''}. The text and the recorded states stay.`);
  }

  destroy(): void {
    this.destroyed = true;
    this.stop();
    this.client?.terminate();
    this.client = null;
  }

  private scheduleFrame(): void {
    if (!this.destroyed) this.frameCallbacks.request((now, meta) => this.onFrame(now, meta));
  }

  /** A camera frame: sent when the worker has room, else dropped and counted (src/camera/pump.ts). */
  private onFrame(now: number, meta?: VideoFrameCallbackMetadata): void {
    if (this.destroyed || this.current !== 'live' || !this.sessionReady) return;
    this.scheduleFrame();
    if (!this.pump.admit(meta?.presentedFrames)) return;
    const tg = this.clock();
    const seconds = meta && Number.isFinite(meta.mediaTime) ? meta.mediaTime : (now - this.t0) / 1000;
    const f = this.grabber.frame(seconds);
    if (!f) return;
    this.send({ time: seconds * 1000, width: f.width, height: f.height, frame: f.frame, data: f.data }, this.run.signal, 0, 0, this.clock() - tg);
  }

  /**
   * Hands a frame to the worker; its answer counts unless the source stopped first. A file's
   * first frame (`startW` > 0) starts the session at the file's size.
   */
  private send(frame: { time: number; width: number; height: number; frame?: VideoFrame; data?: ArrayBuffer }, run: AbortSignal, startW = 0, startH = 0, grabMs = 0): void {
    const release = this.inFlight.take();
    const generation = this.generation;
    // Every frame waits for the session (a file's starts with its first frame, at its size).
    if (startW) this.sessionGate = this.sessionFor(startW, startH, run);
    void this.sessionGate.then((ok) => {
      if (!ok || run.aborted) { frame.frame?.close(); release(); if (!ok && !run.aborted) this.stop(); return; }
      this.client!.read(frame)
        .then((r) => { if (!run.aborted && generation === this.generation) this.onReply(r, grabMs); }, (e: unknown) => {
          if (!run.aborted && !isAbortError(e)) this.say(errorText(e), true);
        })
        .finally(release);
    });
  }

  private onReply(r: GestureFrameReply, grabMs: number): void {
    if (this.destroyed) return;
    const t = this.clock();
    this.last = r;
    let index = -1;
    if (r.frame.psi && !this.recording.full) index = this.recording.append(r.frame.psi, r.time / 1000);
    this.emit('reading', { reply: r, index });
    if (r.text !== this.lastText || r.events.length !== this.lastEvents) {
      this.lastText = r.text;
      this.lastEvents = r.events.length;
      this.emit('text', { text: r.text, events: r.events });
    }
    const done = this.clock();
    this.stats.read(r.ms, grabMs + (done - t), done);
  }
}

function errorText(e: unknown): string {
  return (e instanceof Error ? e.message : String(e)).split('\n')[0]!;
}

/** The face cascade the site ships, from the page's own origin. */
async function fetchFaceCascade(): Promise<ArrayBuffer> {
  const r = await fetch(`${import.meta.env.BASE_URL}${FACE_CASCADE_FILE}`);
  if (!r.ok) throw new Error(`the face detector's cascade (${FACE_CASCADE_FILE}) could not be read: HTTP ${r.status}`);
  return r.arrayBuffer();
}
