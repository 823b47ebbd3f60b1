/**
 * `npm run gestures -- --image photo.jpg --json out.json [--png overlay.png]` (docs/gestures.md
 * §11): a real photo through the whole pipeline, the report's fields consistent with each
 * other, the overlay drawn, and bad images refused with exit code 2 and one line on stderr.
 */
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import jpeg from 'jpeg-js';
import { PNG } from 'pngjs';
import { afterAll, describe, expect, it } from 'vitest';
import { main, parseGesturesArgs } from '../../src/cli/gestures';
import { OVERLAY_COLOURS } from '../../src/gestures/overlay';
import { Raster } from '../../src/gestures/paint';
import { gestureState, GESTURE_STATE_LENGTH } from '../../src/gestures/particles';
import { SEMAPHORE } from '../../src/gestures/semaphore';
import { renderBody, VITRUVIAN } from '../../src/gestures/vitruvian';
import { captureStderr } from './captureStderr';
import { dataPath, PROJECT_ROOT } from '../dataDir';

const stderr = captureStderr();
const dir = mkdtempSync(join(tmpdir(), 'pp-gestures-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

const PHOTO = dataPath('images', 'messi5.jpg');
const describePhoto = existsSync(PHOTO) ? describe : describe.skip;
if (!existsSync(PHOTO)) console.warn(`[tests] ${PHOTO} not found (set PP_DATA_DIR): the gestures CLI test on a photo is skipped`);

describe('the gestures CLI’s arguments', () => {
  it('needs an image and an output', () => {
    expect(() => parseGesturesArgs([])).toThrow(/--image is required/);
    expect(() => parseGesturesArgs(['--image', 'a.jpg'])).toThrow(/--json/);
    expect(() => parseGesturesArgs(['--image', 'a.jpg', '--json'])).toThrow(/needs a value/);
    expect(() => parseGesturesArgs(['--image', 'a.jpg', '--json', 'o.json', '--skin', 'hsv'])).toThrow(/gaussian or backprojection/);
    expect(parseGesturesArgs(['--image', 'a.jpg', '--png', 'o.png'])).toMatchObject({ image: 'a.jpg', png: 'o.png', skin: 'gaussian' });
  });
});

describe('bad images', () => {
  const cases: [string, Uint8Array | null, RegExp][] = [
    ['missing.jpg', null, /cannot read the file/],
    ['empty.jpg', new Uint8Array(0), /empty/],
    ['text.jpg', new TextEncoder().encode('not an image at all\n'), /not a JPEG or PNG/],
  ];
  // A JPEG of the project's own model, cut short in the middle of its scan.
  const raster = new Raster(160, 120);
  raster.fill([120, 130, 140]);
  renderBody(raster, VITRUVIAN, { x: 80, y: 60, head: 16, right: 180, left: 0 });
  const whole = jpeg.encode({ data: Buffer.from(raster.rgba), width: 160, height: 120 }, 90).data;
  cases.push(['truncated.jpg', new Uint8Array(whole.subarray(0, Math.floor(whole.length / 3))), /unreadable JPEG/]);
  const png = PNG.sync.write(Object.assign(new PNG({ width: 160, height: 120 }), { data: Buffer.from(raster.rgba) }));
  cases.push(['truncated.png', new Uint8Array(png.subarray(0, Math.floor(png.length / 2))), /unreadable PNG/]);

  for (const [name, bytes, why] of cases) {
    it(`${name}: exit code 2, one line on stderr`, async () => {
      const file = join(dir, name);
      if (bytes) writeFileSync(file, bytes);
      const code = await main(['--image', file, '--json', join(dir, 'out.json')]);
      expect(code).toBe(2);
      const text = stderr.join('');
      expect(text.trim().split('\n')).toHaveLength(1);
      expect(text).toMatch(why);
      expect(text).toContain(name);
    });
  }

  it('from the command line too (npm run gestures)', () => {
    const file = join(dir, 'text.jpg');
    writeFileSync(file, 'not an image\n');
    const r = spawnSync(process.execPath, ['--import', 'tsx', join(PROJECT_ROOT, 'src/cli/gestures.ts'), '--image', file, '--json', join(dir, 'x.json')], { encoding: 'utf8', cwd: PROJECT_ROOT });
    expect(r.status).toBe(2);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(/not a JPEG or PNG/);
  });
});

describePhoto('a real photo (messi5.jpg: a footballer with bare forearms, a small face)', () => {
  it('writes faces, blobs with moments and ellipses, Ψ and the nearest symbol with its Z; draws the overlay', { timeout: 300_000 }, async () => {
    const json = join(dir, 'messi.json');
    const png = join(dir, 'messi.png');
    const code = await main(['--image', PHOTO, '--json', json, '--png', png, '--quiet']);
    expect(code, stderr.join('')).toBe(0);
    const r = JSON.parse(readFileSync(json, 'utf8'));
    expect(r.image).toMatchObject({ width: 548, height: 342 });
    // The manifest: one (small) frontal face.
    expect(r.faces).toHaveLength(1);
    expect(r.face).toEqual(r.faces[0]);
    expect(r.face.height).toBeLessThan(0.15 * 342);
    expect(r.status).toBe('ok');
    expect(r.blobs).toHaveLength(2);
    for (const b of r.blobs) {
      expect(b.moments.m00).toBe(b.area);
      expect(b.ellipse.semiAxes[0]).toBeCloseTo(2 * Math.sqrt(b.moments.lambdaPlus), 2);
      expect(b.moments.lambdaPlus).toBeGreaterThanOrEqual(b.moments.lambdaMinus);
    }
    expect(r.psi).toHaveLength(GESTURE_STATE_LENGTH);
    // Ψ follows from the reported features and scales (to the report's rounding).
    const again = gestureState({ c1: r.features.c1, c2: r.features.c2, alpha: r.features.alpha, eta: r.features.eta }, r.scales);
    for (let i = 0; i < GESTURE_STATE_LENGTH; i++) expect(again[i]).toBeCloseTo(r.psi[i], 2);
    expect(SEMAPHORE.map((p) => p.symbol)).toContain(r.letter.symbol);
    expect(r.letter.z).toBeGreaterThanOrEqual(-1);
    expect(r.letter.z).toBeLessThanOrEqual(1);
    expect(r.letter.z).toBeGreaterThanOrEqual(r.letter.runnerUpZ);

    const img = PNG.sync.read(readFileSync(png));
    expect([img.width, img.height]).toEqual([548, 342]);
    // The face box's top edge is drawn in the face colour.
    const [fr, fg, fb] = OVERLAY_COLOURS.face;
    const y = Math.round(r.face.y);
    let hits = 0;
    for (let x = Math.ceil(r.face.x); x < r.face.x + r.face.width; x++) {
      const p = (y * img.width + x) * 4;
      if (img.data[p] === fr && img.data[p + 1] === fg && img.data[p + 2] === fb) hits++;
    }
    expect(hits).toBeGreaterThan(0.8 * r.face.width);
  });
});
