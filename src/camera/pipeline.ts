/**
 * The camera pipeline (docs/camera.md §5): a source (the webcam, or a video file read frame by
 * frame) → the frame pump → body masks in the vision worker → the recording (src/camera/
 * session.ts), one Z/Z* row per frame. It holds the session state — what runs, the
 * background, what was dropped, the measurements — and reports through events; the camera view
 * (src/views/cameraPanel.ts) draws them and forwards the user's input here.
 *
 *   const cam = new CameraPipeline({ video });
 *   cam.on('frame', ({ mask, index }) => draw(mask, index));
 *   await cam.startWebcam();  cam.captureBackground(3);  …  cam.stopRecording();
 *
 * Page only: it plays the webcam in the given <video>, starts the vision worker and loads the
 * mask kernel on first use. Nothing leaves the machine.
 */
import masksWasmUrl from '../../workers/wasm/build/masks.wasm?url';
import { isAbortError, type WorkerLike } from '../lib/workerClient';
import { BACKGROUND_FRAMES, countdown, sendBackground, type BackgroundFrame } from './background';
import { DEFAULT_MASK_PARAMS, type MaskParams } from './image';
import { loadMasksKernel, type MasksKernel } from './masksKernel';
import type { BackgroundReply, FrameToMask, MaskReply, VisionEngine, VisionSettings } from './messages';
import { InFlight, LivePump, processSize, pumpFrames } from './pump';
import { recordingStem } from './recording';
import { MaskSession } from './session';
import { PipelineStats } from './stats';
import { notAVideo, openVideoFrames, undecodableVideo, type VideoFrames } from './videoFile';
import { FrameCallbacks, VideoGrabber } from './videoGrab';
import { EventHub } from '../lib/events';
import { spreadIndices } from './videoTrack';
import { VisionClient } from './visionClient';
import { describeCameraError, NO_CAMERA_ACCESS, openWebcam, stopStream, webcamAvailable } from './webcam';

/** Grid side G of the centred masks, and the side of the body-image thumbnails. */
export const GRID = 96;
export const THUMB = 48;
/** Width of the mask overlay the worker sends back. */
const OVERLAY_WIDTH = 320;

export type CameraState = 'idle' | 'starting' | 'live' | 'video' | 'denied' | 'no-camera' | 'error';

/** The mask settings a user can change (the floor comes from the background). */
export type MaskControls = Omit<MaskParams, 'floor'>;

export interface CameraEvents {
  state: CameraState;
  /** What to tell the user now. */
  message: { text: string; error: boolean };
  /** The engine the worker masks with. */
  engine: VisionEngine;
  /** The recording exists (the mask kernel is loaded). */
  session: MaskSession;
  /** A new source starts (the recording will start afresh with its background). */
  source: { kind: 'webcam' } | { kind: 'file'; name: string };
  /** Seconds left before the background is taken; 0 when none. */
  countdown: number;
  /** Taking the background live; `ms` when its frames were all taken. */
  capture: { active: boolean; ms?: number };
  /** The background in use (`count` backgrounds so far), or null: none yet for this source. */
  background: (BackgroundReply & { count: number }) | null;
  /** Frames dropped from the live source so far. */
  dropped: number;
  /** A file was opened: how it is read and how many frames it has. */
  video: { method: 'decoder' | 'seek'; frames: number };
  /** A file's frame, about to go to the worker (draw it now: it is transferred after). */
  picture: { frame: VideoFrame; width: number; height: number };
  /** A frame joined the recording as frame `index`; Z*_ii is its own mirror overlap. */
  frame: { mask: MaskReply; index: number; zStarII: number };
  /** The measurements after a frame (see `stats`). */
  measured: { mask: MaskReply; index: number; zStarII: number };
  /** The recording was emptied (a new background). */
  reset: undefined;
  /** The source stopped; the recording stays. */
  stopped: undefined;
  /** Every frame of the file was analysed. */
  fileDone: undefined;
}

export interface CameraPipelineDeps {
  /** Where the webcam plays (and where the seeking fallback plays a file). */
  video: HTMLVideoElement;
  /** 'ts' runs the plain-TypeScript mask pipeline instead of opencv.js (same masks). */
  engine?: VisionEngine;
  createWorker?: () => WorkerLike;
  loadKernel?: () => Promise<MasksKernel>;
  /** Milliseconds (performance.now). */
  clock?: () => number;
}

export class CameraPipeline {
  readonly stats = new PipelineStats();
  private readonly video: HTMLVideoElement;
  private readonly grabber: VideoGrabber;
  private readonly engineWanted: VisionEngine;
  private readonly createWorker: () => WorkerLike;
  private readonly loadKernel: () => Promise<MasksKernel>;
  private readonly clock: () => number;
  private readonly events = new EventHub<CameraEvents>();
  private readonly inFlight = new InFlight();
  private readonly pump: LivePump;

  private current: CameraState = 'idle';
  private vision: VisionClient | null = null;
  private visionReady: Promise<VisionEngine> | null = null;
  private engineInUse: VisionEngine | null = null;
  private recording: MaskSession | null = null;
  private recordingReady: Promise<MaskSession> | null = null;
  private stream: MediaStream | null = null;
  private videoSource: VideoFrames | null = null;
  private name = '';
  /** The running source: aborted when it stops. */
  private run = new AbortController();
  /** The background being taken live: aborted when the source stops. */
  private capturing: AbortController | null = null;
  private hasBackground = false;
  private backgrounds = 0;
  /** Lowest automatic threshold, from the background's noise. */
  private floor = DEFAULT_MASK_PARAMS.floor;
  private controls: MaskControls = { threshold: DEFAULT_MASK_PARAMS.threshold, grow: DEFAULT_MASK_PARAMS.grow, keepLargest: DEFAULT_MASK_PARAMS.keepLargest };
  private windowFrames = 150;
  /** When the webcam started (ms), and the capture time of the recording's first frame (s). */
  private t0 = 0;
  private t0Session = 0;
  private readonly frameCallbacks: FrameCallbacks;
  private last: MaskReply | null = null;
  private destroyed = false;

  constructor(deps: CameraPipelineDeps) {
    this.video = deps.video;
    this.grabber = new VideoGrabber(deps.video);
    this.frameCallbacks = new FrameCallbacks(deps.video);
    this.engineWanted = deps.engine ?? 'opencv';
    this.createWorker = deps.createWorker ?? (() => new Worker(new URL('../../workers/vision.worker.ts', import.meta.url), { type: 'module' }));
    this.loadKernel = deps.loadKernel ?? (() => loadMasksKernel(masksWasmUrl));
    this.clock = deps.clock ?? (() => performance.now());
    this.pump = new LivePump(this.inFlight, (n) => this.emit('dropped', n));
  }

  get state(): CameraState { return this.current; }
  /** The recording (masks, measurements, Z/Z*), once the kernel is loaded. */
  get session(): MaskSession | null { return this.recording; }
  get engine(): VisionEngine | null { return this.engineInUse; }
  get dropped(): number { return this.pump.dropped; }
  /** The file being (or last) analysed; '' for the webcam. */
  get fileName(): string { return this.name; }
  /** The exports' file stem. */
  get stem(): string { return recordingStem(this.name); }
  /** The last mask answered. */
  get lastMask(): MaskReply | null { return this.last; }
  /** Frames come in real time (the webcam), so some may be dropped; a file's never are. */
  get realTime(): boolean { return this.current === 'live' || (this.current === 'idle' && !this.name); }
  get running(): boolean { return this.current === 'live' || this.current === 'video'; }

  on<K extends keyof CameraEvents>(event: K, fn: (e: CameraEvents[K]) => void): () => void {
    return this.events.on(event, fn);
  }

  private emit<K extends keyof CameraEvents>(event: K, e: CameraEvents[K]): void {
    this.events.emit(event, e);
  }

  private say(text: string, error = false): void {
    this.emit('message', { text, error });
  }

  private setState(s: CameraState): void {
    this.current = s;
    this.emit('state', s);
  }

  // ---- settings

  setMaskControls(c: MaskControls): void {
    this.controls = { ...c };
    this.vision?.configure(this.settings());
  }

  /** Frames in the live plot's rolling window. */
  setWindow(frames: number): void {
    this.windowFrames = frames;
    this.recording?.setWindow(frames);
  }

  private settings(): VisionSettings {
    return { params: { ...this.controls, floor: this.floor }, grid: GRID, overlayWidth: OVERLAY_WIDTH, thumb: THUMB };
  }

  // ---- the worker and the kernel (both started on first use only)

  private ensureVision(): Promise<VisionEngine> {
    if (!this.vision) {
      const v = new VisionClient(this.createWorker, this.engineWanted);
      v.configure(this.settings());
      v.onProblem((m) => this.say(m, true));
      this.vision = v;
    }
    if (!this.visionReady || !this.vision.started) {
      this.visionReady = this.vision.start().then((r) => {
        this.engineInUse = r.engine;
        this.emit('engine', r.engine);
        if (r.fallbackReason) this.say(`opencv.js did not start (${r.fallbackReason}); using the built-in mask pipeline.`);
        return r.engine;
      });
    }
    return this.visionReady;
  }

  private ensureSession(): Promise<MaskSession> {
    this.recordingReady ??= this.loadKernel().then((k) => {
      k.warmUp();
      const s = new MaskSession(k, { grid: GRID, window: this.windowFrames });
      this.recording = s;
      this.emit('session', s);
      return s;
    });
    return this.recordingReady;
  }

  /** The worker and the kernel, started together (e.g. while the permission prompt is up). */
  private prepare(): Promise<unknown> {
    const ready = Promise.all([this.ensureVision(), this.ensureSession()]);
    // Awaited later, or never when the source fails first: not an unhandled rejection then.
    ready.catch(() => undefined);
    return ready;
  }

  /** Waits for the worker and the kernel; on failure says why and leaves the error state. */
  private async pipelineReady(ready: Promise<unknown>): Promise<boolean> {
    try {
      await ready;
      return true;
    } catch (e) {
      this.setState('error');
      this.say(`The mask pipeline could not start: ${String(e)}`, true);
      return false;
    }
  }

  // ---- sources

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
    const ready = this.prepare();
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
    this.name = '';
    this.pump.resetCount();
    this.emit('source', { kind: 'webcam' });
    this.video.srcObject = stream;
    try { await this.video.play(); } catch { /* autoplay of a muted stream is allowed; metadata follows */ }
    this.t0 = this.clock();
    this.hasBackground = false;
    this.emit('background', null);
    this.setState('live');
    this.say('Step out of view and press "Capture background".');
    if (!(await this.pipelineReady(ready)) || run.aborted) return;
    this.recording!.reset();
    this.scheduleFrame();
  }

  /** Analyses a video file, every frame in order. */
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
    this.hasBackground = false;
    this.pump.resetCount();
    this.emit('background', null);
    this.name = file.name;
    this.emit('source', { kind: 'file', name: file.name });
    this.say(`Opening ${file.name}…`);
    const ready = this.prepare();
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
    this.emit('video', { method: source.method, frames: source.frameCount });
    if (!(await this.pipelineReady(ready)) || run.aborted) return;
    this.setState('video');
    try {
      await this.analyseFile(source, file.name, run);
    } catch (e) {
      if (run.aborted) return;
      this.setState('error');
      this.say(`${file.name}: ${(e as Error).message}`, true);
    }
  }

  /**
   * The background (per-pixel median of frames spread over the clip: a moving person is an
   * outlier at every pixel), then every frame in order, each sent once the worker has room.
   */
  private async analyseFile(source: VideoFrames, name: string, run: AbortSignal): Promise<void> {
    const s = this.recording!;
    s.reset();
    const how = source.method === 'decoder' ? '' : ` (seeking: ${source.fallbackReason})`;
    this.say(`${name}: computing the background from ${BACKGROUND_FRAMES} frames…${how}`);
    let size: { w: number; h: number } | null = null;
    const spread = new Set(spreadIndices(source.frameCount, BACKGROUND_FRAMES));
    const parts = async function* (): AsyncGenerator<BackgroundFrame> {
      for await (const { frame } of source.frames(spread)) {
        size ??= processSize(frame.displayWidth, frame.displayHeight);
        yield { data: frame, width: size.w, height: size.h };
      }
    };
    const sent = await sendBackground(parts(), this.vision!, run);
    if (!sent) return;
    const reply = await sent.median;
    if (run.aborted) return;
    this.useBackground(reply);
    const total = source.frameCount;
    const { w, h } = size!;
    this.say(`${name}: analysing every frame (${total})…`);
    const done = await pumpFrames(source.frames(), this.inFlight, run, ({ frame, index, time }) => {
      if (s.full) {
        frame.close();
        this.stop(`${name}: the recording is full after ${s.length} frames; export it, then open the rest.`);
        return false;
      }
      this.emit('picture', { frame, width: w, height: h });
      this.send({ time, width: w, height: h, frame }, run);
      if (index % 15 === 14) this.say(`${name}: analysing every frame… ${index + 1} of ${total}`);
      return true;
    });
    if (!done) return;
    this.say(`${name}: all ${s.length} frames analysed. Hover the plot to compare body images; scrub to review masks.`);
    this.setState('idle');
    this.emit('fileDone', undefined);
  }

  /** Stops the source (the recording stays), saying `text` when given. */
  stop(text?: string): void {
    this.run.abort();
    this.run = new AbortController();
    this.videoSource?.close();
    this.videoSource = null;
    if (this.capturing) {
      this.capturing.abort();
      this.capturing = null;
      this.emit('countdown', 0);
      this.emit('capture', { active: false });
    }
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

  /** The user's Stop: says what was recorded and what stays. */
  stopRecording(): void {
    const n = this.recording?.length ?? 0;
    this.stop(this.current === 'live'
      ? `Stopped after ${n} frames (${this.dropped} dropped while the pipeline was behind). The recording stays: scrub, export, or start again.`
      : 'Stopped. The frames analysed so far stay: scrub, export, or open the file again.');
  }

  destroy(): void {
    this.destroyed = true;
    this.stop();
    this.vision?.terminate();
    this.vision = null;
    this.visionReady = null;
  }

  // ---- live frames

  private scheduleFrame(): void {
    if (!this.destroyed) this.frameCallbacks.request((now, meta) => this.onFrame(now, meta));
  }

  /**
   * One camera frame (live only: a file's frames come from analyseFile). The camera does not
   * wait: when the worker is behind, the frame is dropped and counted (src/camera/pump.ts).
   */
  private onFrame(now: number, meta?: VideoFrameCallbackMetadata): void {
    if (this.destroyed || this.current !== 'live') return;
    this.scheduleFrame();
    const s = this.recording;
    if (this.capturing || !this.hasBackground || !this.vision || !s) { this.pump.idle(); return; }
    if (s.full) { this.stop('The recording is full; export it, then start again.'); return; }
    if (!this.pump.admit(meta?.presentedFrames)) return;
    if (!this.grabber.ready) return;
    const tg = this.clock();
    // The frame's own timestamp when the browser gives it, else the callback's.
    const time = meta && Number.isFinite(meta.mediaTime) ? meta.mediaTime : (now - this.t0) / 1000;
    const frame = this.grabber.frame(time)!;
    this.stats.grabbed(this.clock() - tg);
    this.send(frame, this.run.signal);
  }

  /** Hands a frame to the worker; its answer joins the recording unless the source stopped first. */
  private send(frame: FrameToMask, run: AbortSignal): void {
    const release = this.inFlight.take();
    this.vision!.mask(frame)
      .then((m) => { if (!run.aborted) this.onMask(m); }, (e: unknown) => {
        if (!run.aborted && !isAbortError(e)) this.say(e instanceof Error ? e.message : String(e), true);
      })
      .finally(release);
  }

  private onMask(m: MaskReply): void {
    const s = this.recording;
    // Frames still on their way when the source stopped are not part of the recording.
    if (!s || this.destroyed || !this.running) return;
    const tm = this.clock();
    this.last = m;
    // Camera frames count from the first one recorded; a file's frames keep their media time.
    if (s.length === 0) this.t0Session = this.current === 'video' ? 0 : m.time;
    const index = s.append(new Uint8Array(m.grid), { time: m.time - this.t0Session, area: m.area, cx: m.cx, cy: m.cy, threshold: m.threshold },
      { data: new Uint8ClampedArray(m.thumb), size: m.thumbSize });
    const self = s.windowPair(index, index);
    const e = { mask: m, index, zStarII: self ? self.zStar : NaN };
    this.emit('frame', e);
    const t = this.clock();
    this.stats.masked(m.ms, t - tm, t);
    this.emit('measured', e);
  }

  // ---- the background, live

  /** After a countdown of `seconds` (to step out of view), takes the background from the camera. */
  async captureBackground(seconds: number): Promise<void> {
    if (!this.running || this.capturing) return;
    const ctl = new AbortController();
    this.capturing = ctl;
    this.emit('capture', { active: true });
    const up = await countdown(seconds, (left) => {
      this.emit('countdown', left);
      this.say(`Step out of view: the background is taken in ${left} s.`);
    }, ctl.signal);
    if (!up || this.destroyed) return;
    this.emit('countdown', 0);
    this.say('Taking the background…');
    // Only the worker's existence is needed: it takes the frames while opencv.js still loads.
    void this.ensureVision().catch(() => undefined);
    const tStart = this.clock();
    let sent: Awaited<ReturnType<typeof sendBackground>>;
    try {
      sent = await sendBackground(this.liveBackgroundFrames(ctl.signal), this.vision!, ctl.signal);
    } catch (e) {
      sent = null;
      if (!ctl.signal.aborted) this.say(`The background could not be taken: ${(e as Error).message}`, true);
    }
    if (ctl.signal.aborted) return;
    this.capturing = null;
    this.emit('capture', { active: false, ms: this.clock() - tStart });
    if (!sent) return;
    const run = this.run.signal;
    try {
      const reply = await sent.median;
      if (!run.aborted) this.useBackground(reply);
    } catch (e) {
      if (!run.aborted && !isAbortError(e)) this.say((e as Error).message, true);
    }
  }

  /** BACKGROUND_FRAMES frames of the camera, one per frame it shows, as RGBA bytes. */
  private async *liveBackgroundFrames(signal: AbortSignal): AsyncGenerator<BackgroundFrame> {
    let taken = 0;
    while (!signal.aborted && !this.destroyed && this.running) {
      const f = await this.grabber.backgroundFrame();
      if (f) { yield f; taken++; }
      if (taken >= BACKGROUND_FRAMES) return;
      await this.grabber.nextFrame(signal);
    }
  }

  private useBackground(reply: BackgroundReply): void {
    this.hasBackground = true;
    this.floor = reply.floor;
    this.backgrounds++;
    this.vision?.configure(this.settings());
    this.recording?.reset();
    this.emit('background', { ...reply, count: this.backgrounds });
    this.emit('reset', undefined);
    this.say(`Background captured (median of ${reply.frames} frames; noise ${reply.noise}, automatic threshold at least ${reply.floor}). Step in and move.`);
  }
}
