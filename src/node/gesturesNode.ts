/**
 * The gesture pipeline's dependencies in Node (CLI, bench, tests): opencv.js from
 * @techstark/opencv-js and the frontal-face cascade shipped by the `opencv.js` package
 * (never copied into the repository).
 */
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { opencvReady } from '../camera/cvMask';
import type { GesturesCv as Cv } from '../gestures/opencvGestures';

const require = createRequire(import.meta.url);

/** Where the installed `opencv.js` package keeps the cascade. */
export function faceCascadePath(): string {
  return join(dirname(require.resolve('opencv.js/package.json')), 'tests', 'haarcascade_frontalface_default.xml');
}

export function readFaceCascade(): Uint8Array {
  return new Uint8Array(readFileSync(faceCascadePath()));
}

let cvPromise: Promise<{ cv: Cv }> | null = null;

/** opencv.js, initialised once per process (wrapped: its module's own then() never settles). */
export function loadOpencvNode(): Promise<{ cv: Cv }> {
  // The full opencv.js build has every member the gesture slice declares.
  cvPromise ??= opencvReady(require('@techstark/opencv-js')).then(({ cv }) => ({ cv: cv as unknown as Cv }));
  return cvPromise;
}
