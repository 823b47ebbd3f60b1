/**
 * Every frame of a video file, in presentation order, at the pace of whoever reads them: a
 * file is analysed frame by frame, never sampled in real time, so the same file gives the same
 * body images however busy the machine is (docs/camera.md §6). The camera pipeline's frame
 * pump (src/camera/pump.ts) reads frames from here and sends each one to the vision worker,
 * waiting when the worker is behind.
 *
 *   const v = await openVideoFrames(file, videoElement);
 *   for await (const { frame, index, time } of v.frames()) { …; frame.close() or transfer it }
 *
 * WebM and MP4 files are demuxed here (demux.ts) and decoded by WebCodecs' VideoDecoder: every
 * decoded frame comes out, none is skipped. Other files the browser can play (another codec,
 * Ogg, …) are read by seeking the <video> element in steps of 1/SEEK_FPS s and keeping each new
 * frame: as repeatable as the browser's seeking is.
 */
import { readVideoTrack } from './demux';
import { UnsupportedVideo, type VideoTrack } from './videoTrack';

/** Frames a second the seeking fallback looks at. */
export const SEEK_FPS = 30;
/** Encoded chunks queued in the decoder, and decoded frames waiting, at most. */
const DECODE_AHEAD = 4;

export interface VideoFileFrame {
  /** The picture; the reader closes it (or transfers it, which closes it here). */
  frame: VideoFrame;
  /** 0-based position in presentation order. */
  index: number;
  /** Presentation time in seconds. */
  time: number;
}

export interface VideoFrames {
  /** 'decoder': every frame the file holds; 'seek': the <video> element seeked frame by frame. */
  readonly method: 'decoder' | 'seek';
  /** Frames in the file (for 'seek', the number of steps over its duration). */
  readonly frameCount: number;
  /** Why the decoder was not used, for 'seek'. */
  readonly fallbackReason?: string;
  /**
   * The frames in presentation order, or only those whose index is in `pick`. Each call
   * starts again from the first frame; leaving the loop early stops the decoding.
   */
  frames(pick?: ReadonlySet<number>): AsyncGenerator<VideoFileFrame>;
  close(): void;
}

export async function openVideoFrames(file: File, video: HTMLVideoElement): Promise<VideoFrames> {
  const bytes = new Uint8Array(await file.arrayBuffer());
  let reason: string;
  try {
    const track = readVideoTrack(bytes, file.name);
    const config: VideoDecoderConfig = { codec: track.codec, codedWidth: track.codedWidth, codedHeight: track.codedHeight, description: track.description };
    if (typeof VideoDecoder !== 'function') throw new UnsupportedVideo(file.name, 'this browser has no VideoDecoder');
    const support = await VideoDecoder.isConfigSupported(config);
    if (!support.supported) throw new UnsupportedVideo(file.name, `this browser cannot decode ${track.codec}`);
    return decoderFrames(bytes, track, config);
  } catch (e) {
    if (!(e instanceof UnsupportedVideo)) throw e;
    reason = e.reason;
  }
  return seekFrames(file, video, reason);
}

function decoderFrames(bytes: Uint8Array, track: VideoTrack, config: VideoDecoderConfig): VideoFrames {
  /** Each running frames() loop: its decoder, and how to wake it when it must stop. */
  const running = new Map<VideoDecoder, () => void>();
  let closed = false;
  return {
    method: 'decoder',
    frameCount: track.samples.length,
    async *frames(pick) {
      const ready: VideoFrame[] = [];
      let failure: Error | null = null;
      let flushed = false;
      let wake: (() => void) | null = null;
      const nudge = () => { const w = wake; wake = null; w?.(); };
      const decoder = new VideoDecoder({
        output: (f) => { ready.push(f); nudge(); },
        error: (e) => { if (!closed) failure = e instanceof Error ? e : new Error(String(e)); nudge(); },
      });
      running.set(decoder, nudge);
      decoder.configure(config);
      let next = 0;
      let index = 0;
      let flushing = false;
      try {
        while (!closed) {
          while (next < track.samples.length && decoder.decodeQueueSize < DECODE_AHEAD && ready.length < DECODE_AHEAD) {
            const s = track.samples[next++]!;
            decoder.decode(new EncodedVideoChunk({
              type: s.key ? 'key' : 'delta', timestamp: s.timestamp, duration: s.duration || undefined,
              data: bytes.subarray(s.offset, s.offset + s.size),
            }));
          }
          if (next >= track.samples.length && !flushing) {
            flushing = true;
            decoder.flush().then(() => { flushed = true; nudge(); }, (e: unknown) => { failure ??= e instanceof Error ? e : new Error(String(e)); nudge(); });
          }
          const f = ready.shift();
          if (f) {
            const i = index++;
            if (pick && !pick.has(i)) { f.close(); continue; }
            yield { frame: f, index: i, time: f.timestamp / 1e6 };
            continue;
          }
          if (failure) throw new Error(`decoding frame ${index + 1}: ${(failure as Error).message}`);
          if (flushed) return;
          await new Promise<void>((r) => { wake = r; });
        }
      } finally {
        for (const f of ready) f.close();
        running.delete(decoder);
        if (decoder.state !== 'closed') decoder.close();
      }
    },
    close() {
      // Stops every loop: each wakes, finds `closed` and ends (its finally closes its decoder).
      closed = true;
      for (const wake of [...running.values()]) wake();
    },
  };
}

async function seekFrames(file: File, video: HTMLVideoElement, reason: string): Promise<VideoFrames> {
  const url = URL.createObjectURL(file);
  video.srcObject = null;
  video.loop = false;
  video.src = url;
  try {
    await new Promise<void>((resolve, reject) => {
      video.addEventListener('loadeddata', () => resolve(), { once: true });
      video.addEventListener('error', () => reject(new Error(video.error?.message || 'decode error')), { once: true });
    });
  } catch (e) {
    URL.revokeObjectURL(url);
    video.removeAttribute('src');
    throw new Error(`${reason}; the browser cannot play it either (${(e as Error).message})`, { cause: e });
  }
  const duration = await knownDuration(video);
  const steps = Math.max(1, Math.floor(duration * SEEK_FPS + 1e-6));
  let closed = false;
  return {
    method: 'seek',
    frameCount: steps,
    fallbackReason: reason,
    async *frames(pick) {
      let last = NaN;
      for (let k = 0; k < steps && !closed; k++) {
        if (pick && !pick.has(k)) continue;
        await seek(video, k / SEEK_FPS);
        const frame = new VideoFrame(video);
        // A frame lasting longer than a step shows up again: keep it once.
        if (frame.timestamp === last) { frame.close(); continue; }
        last = frame.timestamp;
        yield { frame, index: k, time: frame.timestamp / 1e6 };
      }
    },
    close() {
      closed = true;
      video.pause();
      video.removeAttribute('src');
      video.load();
      URL.revokeObjectURL(url);
    },
  };
}

async function knownDuration(video: HTMLVideoElement): Promise<number> {
  if (Number.isFinite(video.duration) && video.duration > 0) return video.duration;
  // Recorded webm files often carry no duration: seeking far forces the browser to find it.
  await seek(video, 1e7);
  const d = Number.isFinite(video.duration) ? video.duration : video.currentTime;
  return d > 0 ? d : 0;
}

/**
 * Seeks and waits until the frame at `t` is the one the element shows: 'seeked' says the seek
 * is done, and (where the browser has it) the video-frame callback that follows says the new
 * frame was handed to the compositor — without it, a busy page sometimes still shows the frame
 * from before the seek. The callback is not promised for a seek that lands on the frame already
 * shown, so after 'seeked' it gets a grace of SEEK_FRAME_GRACE_MS.
 */
function seek(video: HTMLVideoElement, t: number): Promise<void> {
  return new Promise((resolve, reject) => {
    let seeked = false;
    let presented = typeof video.requestVideoFrameCallback !== 'function';
    let grace: ReturnType<typeof setTimeout> | undefined;
    const finish = () => {
      if (!seeked || !presented) return;
      clearTimeout(grace);
      video.removeEventListener('seeked', onSeeked);
      video.removeEventListener('error', fail);
      resolve();
    };
    const onSeeked = () => {
      seeked = true;
      if (!presented) grace = setTimeout(() => { presented = true; finish(); }, SEEK_FRAME_GRACE_MS);
      finish();
    };
    const fail = () => {
      clearTimeout(grace);
      video.removeEventListener('seeked', onSeeked);
      video.removeEventListener('error', fail);
      reject(new Error(video.error?.message || 'seek failed'));
    };
    if (!presented) video.requestVideoFrameCallback(() => { presented = true; finish(); });
    video.addEventListener('seeked', onSeeked);
    video.addEventListener('error', fail);
    video.currentTime = t;
  });
}

/** How long after 'seeked' the seeking reader waits for the new frame to be presented. */
const SEEK_FRAME_GRACE_MS = 250;

/** Why a chosen file is not opened as a video (its type says it is something else), or null. */
export function notAVideo(file: File): string | null {
  return file.type && !file.type.startsWith('video/') ? `${file.name}: not a video file (${file.type}). Open an mp4 or webm.` : null;
}

/** What to tell the user when the browser cannot decode a file. */
export function undecodableVideo(name: string, e: unknown): string {
  const why = (e instanceof Error ? e.message : String(e)).split('\n')[0];
  return `${name}: this browser cannot decode the video (${why}). Try a webm (VP8/VP9) or an H.264 mp4.`;
}
