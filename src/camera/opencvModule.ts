/**
 * The opencv.js package behind a module with no `then` export: the vision worker imports this
 * one dynamically, so the 10.9 MB library loads in the background while the worker already
 * answers messages. (A dynamic import of the package itself resolves to a namespace that
 * copies the module's own `then()`, and awaiting it never settles: docs/camera.md §8.)
 */
import cvModule from '@techstark/opencv-js';

export function opencvModule(): unknown {
  return cvModule;
}
