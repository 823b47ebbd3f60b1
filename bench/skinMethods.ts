/**
 * The two skin models side by side (docs/gestures.md §3): the Gaussian in the chroma plane and
 * histogram back-projection.
 *
 * - On rendered scenes, against the painter's labels: the share of forearm pixels found
 *   (recall) and of background pixels wrongly taken (false positives), and the semaphore
 *   reading of each scene.
 * - On the shared photos (../shared/data/images, or PP_DATA_DIR): the share of the face box
 *   taken as skin, the share of the rest of the frame taken as skin, the forearm blobs found.
 *   No photo comes with skin labels, so these are read together with the overlay PNGs.
 *
 *   npx tsx bench/skinMethods.ts [--every N]
 */
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { decodeImage } from '../src/cli/imageFile';
import { loadFaceCascade } from '../src/gestures/faces';
import { GesturePipeline } from '../src/gestures/pipeline';
import { readSemaphore } from '../src/gestures/recogniser';
import { SEMAPHORE_SIGNS } from '../src/gestures/semaphore';
import type { SkinMethod } from '../src/gestures/skin';
import { buildSemaphoreTemplates } from '../src/gestures/templates';
import { LABEL_LEFT_FOREARM, LABEL_RIGHT_FOREARM } from '../src/gestures/vitruvian';
import { loadOpencvNode, readFaceCascade } from '../src/node/gesturesNode';
import { renderScene, sceneGrid } from './gestureScenes';

const k = process.argv.indexOf('--every');
const every = Math.max(1, Number(k >= 0 ? process.argv[k + 1] : 60) || 60);
const METHODS: SkinMethod[] = ['gaussian', 'backprojection'];
const { cv } = await loadOpencvNode();
const cascade = loadFaceCascade(cv, readFaceCascade());

const W = 640;
const H = 480;
const grid = sceneGrid(SEMAPHORE_SIGNS).filter((_, i) => i % every === 0);
console.log(`rendered scenes: ${grid.length} (every ${every}th of the bench grid)`);
for (const method of METHODS) {
  const p = new GesturePipeline(cv, cascade, W, H, { detectEveryFrame: true, skin: { method } });
  const templates = buildSemaphoreTemplates(p);
  let arm = 0, armHit = 0, bg = 0, bgHit = 0, correct = 0, ms = 0;
  for (const spec of grid) {
    const scene = renderScene(spec, W, H);
    const frame = p.process(scene.raster.rgba);
    ms += frame.timings.skin;
    if (frame.psi) {
      const r = readSemaphore(frame.psi, templates);
      if (r.symbol === spec.symbol && !r.mirrored) correct++;
    }
    if (!frame.face) continue;
    const mask = p.skin.mask.data as Uint8Array;
    const labels = scene.raster.labels!;
    for (let i = 0; i < mask.length; i++) {
      const l = labels[i]!;
      if (l === LABEL_RIGHT_FOREARM || l === LABEL_LEFT_FOREARM) { arm++; if (mask[i]) armHit++; }
      else if (l === 0) { bg++; if (mask[i]) bgHit++; }
    }
  }
  p.delete();
  console.log(`  ${method.padEnd(14)} forearm recall ${(armHit / arm).toFixed(3)}, background false positives ${(bgHit / bg).toFixed(4)}, semaphore ${((100 * correct) / grid.length).toFixed(1)} %, skin stage ${(ms / grid.length).toFixed(1)} ms`);
}

const dataDir = process.env.PP_DATA_DIR ? resolve(process.env.PP_DATA_DIR) : resolve('..', 'shared', 'data');
const images = join(dataDir, 'images');
if (!existsSync(images)) {
  console.log(`photos: ${images} not found (set PP_DATA_DIR); skipped`);
} else {
  console.log('photos: face box taken as skin / rest of the frame taken as skin / forearm blobs (areas, px)');
  for (const file of readdirSync(images).filter((f) => /\.(jpe?g|png)$/i.test(f)).sort()) {
    const img = decodeImage(file, new Uint8Array(readFileSync(join(images, file))));
    const row: string[] = [];
    for (const method of METHODS) {
      const p = new GesturePipeline(cv, cascade, img.width, img.height, { detectEveryFrame: true, skin: { method } });
      const frame = p.process(img.data);
      const mask = p.skin.mask.data as Uint8Array;
      p.delete();
      if (!frame.face) { row.push(`${method}: no face`); continue; }
      const f = frame.face;
      let inFace = 0, faceN = 0, out = 0, outN = 0;
      for (let y = 0; y < img.height; y++) {
        for (let x = 0; x < img.width; x++) {
          const inside = x >= f.x && x < f.x + f.width && y >= f.y && y < f.y + f.height;
          const hit = mask[y * img.width + x]! > 0;
          if (inside) { faceN++; if (hit) inFace++; } else { outN++; if (hit) out++; }
        }
      }
      row.push(`${method}: ${(inFace / faceN).toFixed(3)} / ${(out / outN).toFixed(3)} / ${frame.blobs.map((b) => b.area).join(', ') || 'none'}`);
    }
    console.log(`  ${file}: ${row.join('; ')}`);
  }
}
