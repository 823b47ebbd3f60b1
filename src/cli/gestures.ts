/**
 * `npm run gestures -- --image photo.jpg --json out.json [--png overlay.png]`: one still through
 * the gesture pipeline (docs/gestures.md §11): faces, forearm blobs, Ψ and the nearest semaphore
 * symbol with its Z. Exit code 2 with one line on stderr for a bad or unreadable image or bad
 * usage.
 */
import { writeFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import { loadFaceCascade } from '../gestures/faces';
import { loadOpencvNode, readFaceCascade } from '../node/gesturesNode';
import { gestureOverlay } from '../gestures/overlay';
import { GesturePipeline, type GestureFrame } from '../gestures/pipeline';
import { readSemaphore, type SemaphoreReading } from '../gestures/recogniser';
import type { SkinMethod } from '../gestures/skin';
import { buildSemaphoreTemplates } from '../gestures/templates';
import { InputError } from '../mocap/errors';
import { readImage } from './imageFile';
import { drawOverlay } from './overlayRaster';
import { encodePng } from './png';

export const GESTURES_USAGE = `usage: npm run gestures -- --image photo.jpg|photo.png --json out.json [--png overlay.png]
       [--skin gaussian|backprojection] [--quiet]`;

export interface GesturesArgs {
  image?: string;
  json?: string;
  png?: string;
  skin: SkinMethod;
  quiet: boolean;
  help: boolean;
}

class UsageError extends Error {}

export function parseGesturesArgs(argv: string[]): GesturesArgs {
  const a: GesturesArgs = { skin: 'gaussian', quiet: false, help: false };
  for (let k = 0; k < argv.length; k++) {
    const flag = argv[k]!;
    if (flag === '--help' || flag === '-h') { a.help = true; continue; }
    if (flag === '--quiet' || flag === '-q') { a.quiet = true; continue; }
    if (!['--image', '--json', '--png', '--skin'].includes(flag)) throw new UsageError(`unknown option "${flag}"`);
    const v = argv[++k];
    if (v === undefined || v.startsWith('--')) throw new UsageError(`${flag} needs a value`);
    if (flag === '--image') a.image = v;
    else if (flag === '--json') a.json = v;
    else if (flag === '--png') a.png = v;
    else if (v === 'gaussian' || v === 'backprojection') a.skin = v;
    else throw new UsageError(`--skin expects gaussian or backprojection, got "${v}"`);
  }
  if (!a.help && !a.image) throw new UsageError('--image is required');
  if (!a.help && !a.json && !a.png) throw new UsageError('give --json out.json and/or --png overlay.png');
  return a;
}

const round = (v: number, d = 4) => Number(v.toFixed(d));
const box = (b: { x: number; y: number; width: number; height: number }) => ({ x: round(b.x, 1), y: round(b.y, 1), width: round(b.width, 1), height: round(b.height, 1) });

/** The JSON report of one frame and its reading. */
export function gestureReport(file: string, frame: GestureFrame, letter: SemaphoreReading | null, skin: SkinMethod): Record<string, unknown> {
  return {
    image: { file, width: frame.width, height: frame.height },
    coordinates: {
      boxes: 'pixels, origin at the top-left corner, rows down',
      moments: 'pixels, origin at the bottom-left corner, y up (docs/gestures.md §4)',
    },
    status: frame.status,
    message: frame.message,
    faces: frame.faces.map(box),
    face: frame.face ? box(frame.face) : null,
    skin: { method: skin, ...(frame.skin ? { mean: frame.skin.mean.map((v) => round(v, 5)), covariance: frame.skin.covariance.map((v) => round(v, 7)), samples: frame.skin.samples } : {}) },
    blobs: frame.blobs.map((b) => {
      const m = b.moments;
      return {
        area: b.area,
        box: box(b.box),
        moments: {
          m00: m.m00,
          centroid: [round(m.cx, 3), round(m.cy, 3)],
          mu20: round(m.mu20, 3),
          mu11: round(m.mu11, 3),
          mu02: round(m.mu02, 3),
          theta: round(m.theta, 5),
          lambdaPlus: round(m.lambdaPlus, 3),
          lambdaMinus: round(m.lambdaMinus, 3),
          c: [round(m.cx2, 3), round(m.cy2, 3)],
        },
        ellipse: {
          centre: [round(m.cx, 3), round(frame.height - m.cy, 3)],
          semiAxes: [round(2 * Math.sqrt(m.lambdaPlus), 3), round(2 * Math.sqrt(m.lambdaMinus), 3)],
          angleDegrees: round((m.theta * 180) / Math.PI, 3),
          frame: 'centre in pixels (rows down); angle counter-clockwise from +x with y up',
        },
      };
    }),
    features: frame.features
      ? {
        alpha: frame.features.alpha.map((v) => round(v, 3)),
        eta: frame.features.eta.map((v) => round(v, 3)),
        c1: frame.features.c1.map((v) => round(v, 3)),
        c2: frame.features.c2.map((v) => round(v, 3)),
      }
      : null,
    scales: frame.scales ? { cMax: round(frame.scales.cMax, 3), alphaMax: round(frame.scales.alphaMax, 3), etaMax: round(frame.scales.etaMax, 3) } : null,
    psi: frame.psi ? frame.psi.map((v) => round(v, 9)) : null,
    letter: letter
      ? { symbol: letter.symbol, z: round(letter.z, 6), mirrored: letter.mirrored, runnerUp: letter.runnerUp, runnerUpZ: round(letter.runnerUpZ, 6) }
      : null,
  };
}

export async function main(argv: string[]): Promise<number> {
  let args: GesturesArgs;
  try {
    args = parseGesturesArgs(argv);
  } catch (e) {
    process.stderr.write(`gestures: ${(e as Error).message}\n${GESTURES_USAGE}\n`);
    return 2;
  }
  if (args.help) {
    process.stdout.write(GESTURES_USAGE + '\n');
    return 0;
  }
  try {
    const image = readImage(args.image!);
    const { cv } = await loadOpencvNode();
    const cascade = loadFaceCascade(cv, readFaceCascade());
    const options = { detectEveryFrame: true, skin: { method: args.skin } };
    const templatePipeline = new GesturePipeline(cv, cascade, 640, 480, options);
    const templates = buildSemaphoreTemplates(templatePipeline);
    templatePipeline.delete();
    const pipeline = new GesturePipeline(cv, cascade, image.width, image.height, options);
    const frame = pipeline.process(image.data);
    pipeline.delete();
    const letter = frame.psi ? readSemaphore(frame.psi, templates) : null;
    const report = gestureReport(args.image!, frame, letter, args.skin);
    if (args.json) writeFileSync(args.json, JSON.stringify(report, null, 2) + '\n');
    if (args.png) {
      const rgba = new Uint8Array(image.data);
      drawOverlay(rgba, image.width, image.height, gestureOverlay(frame));
      writeFileSync(args.png, encodePng(image.width, image.height, rgba));
    }
    if (!args.quiet) {
      const l = letter ? `; nearest symbol ${letter.symbol}${letter.mirrored ? ' (mirrored)' : ''}, Z ${letter.z.toFixed(3)}` : '';
      process.stderr.write(`${args.image}: ${frame.message}${l}\n`);
    }
    return 0;
  } catch (e) {
    const msg = e instanceof InputError ? e.message : (e instanceof Error ? e.message : String(e)).split('\n')[0];
    process.stderr.write(`gestures: ${msg}\n`);
    return 2;
  }
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) {
  main(process.argv.slice(2)).then((code) => process.exit(code));
}
