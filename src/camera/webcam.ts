/**
 * The webcam (docs/camera.md §5): asking for it, and what to tell the user when the browser
 * refuses. Page only (navigator.mediaDevices); `describeCameraError` is pure.
 */

/** Why there is no live camera, as the panel's state. */
export type CameraProblem = 'denied' | 'no-camera' | 'error';

/** Whether this page can ask for a camera at all (it needs https or localhost). */
export function webcamAvailable(): boolean {
  return typeof navigator !== 'undefined' && typeof navigator.mediaDevices?.getUserMedia === 'function';
}

/** The camera's stream at about 640 × 480, 30 fps, no audio. Rejects as getUserMedia does. */
export function openWebcam(): Promise<MediaStream> {
  return navigator.mediaDevices.getUserMedia({ video: { width: { ideal: 640 }, height: { ideal: 480 }, frameRate: { ideal: 30 } }, audio: false });
}

export const NO_CAMERA_ACCESS = 'This browser gives no camera access here (the camera needs https or localhost). You can open a video file instead.';

/** What a getUserMedia failure means for the user, by the error's name. */
export function describeCameraError(e: unknown): { state: CameraProblem; text: string } {
  const name = (e as { name?: string } | null)?.name ?? '';
  if (name === 'NotAllowedError' || name === 'SecurityError' || name === 'PermissionDeniedError') {
    return { state: 'denied', text: 'Camera permission was denied. Allow the camera for this page in the browser\'s site settings and press "Enable webcam" again — or open a video file instead. The rest of the app works as before.' };
  }
  if (name === 'NotFoundError' || name === 'OverconstrainedError' || name === 'DevicesNotFoundError') {
    return { state: 'no-camera', text: 'No camera was found. Connect one and press "Enable webcam" again, or open a video file instead.' };
  }
  if (name === 'NotReadableError' || name === 'TrackStartError' || name === 'AbortError') {
    return { state: 'no-camera', text: 'The camera is in use by another program or could not start. Close the other program and try again, or open a video file.' };
  }
  return { state: 'error', text: `The camera could not start (${name || String(e)}). You can open a video file instead.` };
}

/** Stops every track of a stream (the camera's light goes off). */
export function stopStream(stream: MediaStream): void {
  for (const t of stream.getTracks()) t.stop();
}
