/// <reference lib="webworker" />
/**
 * The vision worker: hosts src/camera/visionHost.ts (body masks from camera or video frames,
 * docs/camera.md §5). It is only started when the user turns the camera on or opens a video,
 * and opencv.js loads inside it only then.
 */
import type { VisionRequest } from '../src/camera/messages';
import { VisionHost } from '../src/camera/visionHost';

const scope = self as unknown as DedicatedWorkerGlobalScope;
const host = new VisionHost((reply, transfer = []) => scope.postMessage(reply, transfer));
scope.onmessage = (ev: MessageEvent<VisionRequest>) => host.receive(ev.data);
