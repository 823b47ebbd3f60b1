/**
 * A click on the 3D view becomes a floor point: floor points projected by a camera come back
 * from their projection, wherever the camera looks from; clicks above the horizon miss.
 */
import { describe, expect, it } from 'vitest';
import { PerspectiveCamera, Vector3 } from 'three';
import { floorPointAt } from '../../src/views/floorPick';

function camera(at: [number, number, number], look: [number, number, number]): PerspectiveCamera {
  const c = new PerspectiveCamera(38, 1.5, 0.05, 200);
  c.position.set(...at);
  c.lookAt(...look);
  c.updateMatrixWorld();
  c.updateProjectionMatrix();
  return c;
}

describe('a click on the floor', () => {
  it('returns the floor point that projects to the clicked pixel, from several cameras', () => {
    for (const [at, look] of [[[2.6, 1.7, 3.6], [0, 0.9, 0]], [[-4, 3, 1], [1, 0, -2]], [[0.5, 8, 0.2], [0, 0, 0]]] as const) {
      const c = camera([...at], [...look]);
      for (const p of [[0, 0], [1, -2], [-1.5, 0.7], [0.3, 2.2]] as const) {
        const ndc = new Vector3(p[0], 0, p[1]).project(c);
        if (Math.abs(ndc.x) > 1 || Math.abs(ndc.y) > 1 || ndc.z > 1) continue;
        const back = floorPointAt(c, ndc.x, ndc.y)!;
        expect(back[0]).toBeCloseTo(p[0], 6);
        expect(back[1]).toBeCloseTo(p[1], 6);
      }
    }
  });

  it('misses above the horizon and beyond the distance limit', () => {
    const c = camera([2.6, 1.7, 3.6], [0, 0.9, 0]);
    // A point straight ahead at eye height is above the floor for ever.
    const up = new Vector3(-2.6 * 10, 1.7, -3.6 * 10).project(c);
    expect(floorPointAt(c, up.x, up.y)).toBeNull();
    expect(floorPointAt(c, 0, 1)).toBeNull();
    const far = new Vector3(-20, 0, -30).project(c);
    expect(floorPointAt(c, far.x, far.y, 10)).toBeNull();
    expect(floorPointAt(c, far.x, far.y, 100)).not.toBeNull();
  });
});
