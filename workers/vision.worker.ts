/// <reference lib="webworker" />
/**
 * The vision worker: hosts src/camera/visionHost.ts (body masks from camera or video frames,
 * docs/camera.md §5) and src/gestures/host.ts (live gestures, docs/gestures.md §14), each on
 * its own messages. It is only started when the user turns the camera on or opens a video,
 * and opencv.js loads inside it only then.
 */
import type { VisionRequest } from '../src/camera/messages';
import { VisionHost } from '../src/camera/visionHost';
import { GestureHost, loadWorkerCv } from '../src/gestures/host';
import { isGestureRequest, type GestureRequest } from '../src/gestures/messages';

const scope = self as unknown as DedicatedWorkerGlobalScope;
const post = (reply: unknown, transfer: Transferable[] = []) => scope.postMessage(reply, transfer);
const vision = new VisionHost(post);
let gestures: GestureHost | null = null;
scope.onmessage = (ev: MessageEvent<VisionRequest | GestureRequest>) => {
  const m = ev.data;
  if (isGestureRequest(m)) (gestures ??= new GestureHost(post, loadWorkerCv)).receive(m);
  else vision.receive(m);
};
