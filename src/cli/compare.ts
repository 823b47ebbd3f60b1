/**
 * `npm run analyze -- … --compare-amc T2.amc` (or --compare-bvh): two recordings against each
 * other (docs/compare.md). The rectangle of D and D* between every frame of A (across) and of
 * B (up), its picture, its matrices, and the dynamic-time-warping path that aligns the two.
 */
import { writeFileSync } from 'node:fs';
import { basename } from 'node:path';
import { crossRequest, crossState, readCrossRectangle } from '../similarity/cross';
import { rasterRectangle } from '../similarity/picture';
import type { AnalyzeArgs } from './args';
import type { DistanceEngine } from './engine';
import type { LoadedClip } from './loadInput';
import { writeRectNpy } from './npyWriter';
import { encodePng } from './png';
import { OVERVIEW_MAX, usedState } from './trial';

export interface CompareInputs {
  a: LoadedClip;
  b: LoadedClip;
  /** Names for the report. */
  inputA: Record<string, string>;
  inputB: Record<string, string>;
}

export async function runCompare(args: AnalyzeArgs, inputs: CompareInputs, engine: DistanceEngine, timings: Record<string, number>): Promise<Record<string, unknown>> {
  let t = performance.now();
  const ua = usedState(inputs.a, { step: args.step });
  const ub = usedState(inputs.b, { step: args.step });
  const cross = crossState(ua.state, ub.state);
  timings.state_ms = performance.now() - t;

  // Overview: both axes subsampled alike until the longer one fits OVERVIEW_MAX.
  t = performance.now();
  engine.setState({ psi: cross.psi, twin: cross.twin, weights: cross.weights });
  const ovStep = Math.max(1, Math.ceil(Math.max(cross.nA, cross.nB) / OVERVIEW_MAX));
  const ov = await engine.rect(crossRequest(cross, ovStep));
  timings.similarity_ms = performance.now() - t;

  t = performance.now();
  const { path, meanAngle, medianD, thetaHalf, beta, mirroredFraction } = readCrossRectangle(ov.D, ov.Dstar, ov.rows, ov.cols, args.thetaHalf);
  timings.dtw_ms = performance.now() - t;

  t = performance.now();
  if (args.png) {
    const img = rasterRectangle(ov.D, ov.Dstar, ov.rows, ov.cols, beta, args.width, path);
    writeFileSync(args.png, encodePng(img.width, img.height, img.rgba));
  }
  const frameA = (k: number) => ua.fileFrames[k * ovStep]!;
  const frameB = (k: number) => ub.fileFrames[k * ovStep]!;
  const warp = {
    cost: path.cost,
    meanCost: path.meanCost,
    meanAngle,
    length: path.a.length,
    mirroredFraction,
    /** [frame of A, frame of B] per step, file frame numbers. */
    path: Array.from(path.a, (a, k) => [frameA(a), frameB(path.b[k]!)]),
  };
  // The NPY files are full resolution; the overview's views are no longer needed after this.
  if (args.npy) await writeRectNpy(`${args.npy}.D.npy`, `${args.npy}.Dstar.npy`, crossRequest(cross), engine);
  timings.write_ms = performance.now() - t;

  return {
    mode: 'compare',
    a: { ...inputs.inputA, framesUsed: cross.nA, fps: ua.state.fps, frameRange: { from: ua.fileFrames[0], to: ua.fileFrames[ua.fileFrames.length - 1], step: args.step } },
    b: { ...inputs.inputB, framesUsed: cross.nB, fps: ub.state.fps, frameRange: { from: ub.fileFrames[0], to: ub.fileFrames[ub.fileFrames.length - 1], step: args.step } },
    axes: 'columns: frames of a (across); rows: frames of b (up)',
    joints: cross.joints,
    droppedJoints: { a: cross.droppedA, b: cross.droppedB },
    weights: Array.from(cross.weights),
    overviewStep: ovStep,
    overviewShape: [ov.rows, ov.cols],
    npyShape: args.npy ? [cross.nB, cross.nA] : undefined,
    medianD,
    thetaHalf,
    thetaHalfAuto: args.thetaHalf === undefined,
    beta,
    dtw: warp,
    kernel: engine.name,
  };
}

export function inputNames(asf: string | undefined, amc: string | undefined, bvh: string | undefined): Record<string, string> {
  return bvh ? { bvh: basename(bvh) } : { asf: basename(asf!), amc: basename(amc!) };
}
