/**
 * Where a click on the 3D view lands on the floor: the ray from the camera through the clicked
 * point, met with the floor plane y = 0 (the Drive panel's target, docs/synthesis.md §9).
 */
import { Vector3, type Camera } from 'three';

/**
 * The floor point (x, z; metres) under a canvas point given in normalised device coordinates
 * (−1 … 1, y up), or null when the ray misses the floor — it points at or above the horizon —
 * or meets it farther than `maxDistance` metres away.
 */
export function floorPointAt(camera: Camera, ndcX: number, ndcY: number, maxDistance = 100): [number, number] | null {
  camera.updateMatrixWorld();
  const origin = new Vector3().setFromMatrixPosition(camera.matrixWorld);
  const dir = new Vector3(ndcX, ndcY, 0.5).unproject(camera).sub(origin).normalize();
  if (!(dir.y < -1e-9)) return null;
  const t = -origin.y / dir.y;
  if (!(t >= 0 && t <= maxDistance)) return null;
  return [origin.x + t * dir.x, origin.z + t * dir.z];
}

/** A press counts as a click (not the start of an orbit) when it moved less than this, CSS pixels. */
export const CLICK_SLOP_PX = 5;
