/**
 * `npm run synthesize`: drives a figure on a recording's motion graph toward a target
 * (docs/synthesis.md §4–7) and writes what it played.
 *
 *   npm run synthesize -- (--asf S --amc T | --bvh T) --target X,Z [--start X,Z] [--seconds S]
 *     [--seed N] [--beta-m M] [--max-turn DEG] [--amc-out F] [--bvh-out F] [--json F]
 *
 * Prints one summary line (and whether the graph can steer at these settings) on stdout. Bad
 * input or usage: exit code 2 and one line on stderr, as `npm run analyze` does.
 */
import { writeFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import { bodyState } from '../mocap/state';
import {
  buildSynthesisModel, createSynthesisController, DEFAULT_MARKOV, floorHeight, footSkate, maxTransitionJumpDeg, pathSequence, playedSteps,
  recordSynthesis, type PathEntry, sourceMaxJumpDeg, steeringReport, synthesisSource, writeAmc, writeBvh,
} from '../synthesis/index';
import { reportFailure } from './failure';
import { loadAsfAmc, loadBvh } from './loadInput';
import { graphOfClip } from './synthesisGraph';

export const SYNTHESIZE_USAGE = 'usage: npm run synthesize -- (--asf S.asf --amc T.amc | --bvh T.bvh) --target X,Z [--start X,Z] [--seconds S] '
  + '[--seed N] [--beta-m M] [--max-turn DEG] [--amc-out F.amc] [--bvh-out F.bvh] [--json F.json]';

export interface SynthesizeArgs {
  asf?: string;
  amc?: string;
  bvh?: string;
  target: [number, number];
  start: [number, number];
  seconds: number;
  seed: number;
  /** The Markov weights' length scale ℓ (β_m = 1/ℓ²), metres. */
  betaM: number;
  maxTurnDeg: number;
  amcOut?: string;
  bvhOut?: string;
  json?: string;
}

class SynthesizeUsage extends Error {}

const VALUE_FLAGS = ['--asf', '--amc', '--bvh', '--target', '--start', '--seconds', '--seed', '--beta-m', '--max-turn', '--amc-out', '--bvh-out', '--json'];

export function parseSynthesizeArgs(argv: string[]): SynthesizeArgs {
  const a: Partial<SynthesizeArgs> = { start: [0, 0], seconds: 30, seed: 1, betaM: DEFAULT_MARKOV.lengthScale_m, maxTurnDeg: DEFAULT_MARKOV.maxTurnDeg };
  const point = (flag: string, v: string): [number, number] => {
    const m = /^\s*(-?[\d.]+(?:e-?\d+)?)\s*,\s*(-?[\d.]+(?:e-?\d+)?)\s*$/i.exec(v);
    const p = m ? [Number(m[1]), Number(m[2])] : [NaN, NaN];
    if (!p.every(Number.isFinite)) throw new SynthesizeUsage(`${flag} expects X,Z in metres (e.g. 3,0), got "${v}"`);
    return p as [number, number];
  };
  const num = (flag: string, v: string, ok: (x: number) => boolean, what: string): number => {
    const x = Number(v);
    if (v.trim() === '' || !Number.isFinite(x) || !ok(x)) throw new SynthesizeUsage(`${flag} expects ${what}, got "${v}"`);
    return x;
  };
  for (let k = 0; k < argv.length; k++) {
    const flag = argv[k]!;
    if (!VALUE_FLAGS.includes(flag)) throw new SynthesizeUsage(`unknown option "${flag}"`);
    const v = argv[++k];
    if (v === undefined || v.startsWith('--')) throw new SynthesizeUsage(`${flag} needs a value`);
    switch (flag) {
      case '--asf': a.asf = v; break;
      case '--amc': a.amc = v; break;
      case '--bvh': a.bvh = v; break;
      case '--target': a.target = point(flag, v); break;
      case '--start': a.start = point(flag, v); break;
      case '--seconds': a.seconds = num(flag, v, (x) => x > 0 && x <= 3600, 'seconds in (0, 3600]'); break;
      case '--seed': a.seed = num(flag, v, (x) => Number.isInteger(x), 'a whole number'); break;
      case '--beta-m': a.betaM = num(flag, v, (x) => x > 0, 'a length scale in metres > 0'); break;
      case '--max-turn': a.maxTurnDeg = num(flag, v, (x) => x >= 0 && x <= 180, 'degrees in [0, 180]'); break;
      case '--amc-out': a.amcOut = v; break;
      case '--bvh-out': a.bvhOut = v; break;
      case '--json': a.json = v; break;
    }
  }
  if (a.bvh && (a.asf || a.amc)) throw new SynthesizeUsage('give either --bvh or --asf with --amc, not both');
  if (!a.bvh && !(a.asf && a.amc)) throw new SynthesizeUsage(a.asf || a.amc ? '--asf and --amc go together' : 'no input: give --asf S.asf --amc T.amc or --bvh T.bvh');
  if (!a.target) throw new SynthesizeUsage('no target: give --target X,Z (metres on the floor)');
  if (a.amcOut && a.bvh) throw new SynthesizeUsage('--amc-out needs an ASF skeleton: give --asf with --amc (or write --bvh-out)');
  return a as SynthesizeArgs;
}

/** The run's JSON report (the fields docs/synthesis.md §7 lists). */
export interface SynthesizeReport {
  paths: PathEntry[];
  reached: boolean;
  timeToTarget_s: number | null;
  finalDistance_m: number;
  maxTransitionJumpDeg: number;
  sourceMaxJumpDeg: number;
  footSkate: number;
  sourceFootSkate: number;
  /** Extra: the same measure over the very recorded frames the walk played, in the recording. */
  playedFootSkate: number;
  pruned: number;
  /** Extra: paths left out because alone they skate more than the bound (docs/synthesis.md §5.3). */
  skatingLeftOut: number;
  addedTurnDeg: number;
}

export async function runSynthesize(args: SynthesizeArgs): Promise<{ report: SynthesizeReport; steering: string }> {
  const loaded = args.bvh ? loadBvh(args.bvh) : await loadAsfAmc(args.asf!, args.amc!);
  const clip = loaded.clip;
  const state = bodyState(clip);
  const model = buildSynthesisModel(synthesisSource(clip, state), graphOfClip(clip, state));
  const c = createSynthesisController(model, { seed: args.seed, lengthScale_m: args.betaM, maxTurnDeg: args.maxTurnDeg });
  const steering = steeringReport(model, args.maxTurnDeg, args.seconds);
  if (model.paths.length === 0) throw new Error(`${clip.name}: ${steering.message}`);
  c.reset(args.start, 0, args.seed);
  c.setTarget(args.target[0], args.target[1]);
  const rec = recordSynthesis(c, { seconds: args.seconds });
  const out = rec.clip;
  const floor = floorHeight(clip);
  if (args.amcOut) writeFileSync(args.amcOut, writeAmc(out, loaded.skeleton!));
  if (args.bvhOut) writeFileSync(args.bvhOut, writeBvh(out));
  const status = rec.status;
  const report: SynthesizeReport = {
    paths: pathSequence(model, rec.played),
    reached: status.reached,
    timeToTarget_s: status.timeToTarget_s,
    finalDistance_m: status.distance_m ?? Math.hypot(args.target[0] - args.start[0], args.target[1] - args.start[1]),
    maxTransitionJumpDeg: maxTransitionJumpDeg(out, rec.transitions),
    sourceMaxJumpDeg: sourceMaxJumpDeg(model),
    footSkate: footSkate(out, { floorY: floor }),
    sourceFootSkate: footSkate(clip, { floorY: floor }),
    playedFootSkate: footSkate(clip, { floorY: floor }, playedSteps(rec.played)),
    pruned: model.pruned.length,
    skatingLeftOut: model.sliding.length,
    addedTurnDeg: c.addedTurnDeg(),
  };
  if (args.json) writeFileSync(args.json, JSON.stringify(report, null, 2) + '\n');
  return { report, steering: steering.message };
}

export async function main(argv: string[]): Promise<number> {
  let args: SynthesizeArgs;
  try {
    args = parseSynthesizeArgs(argv);
  } catch (e) {
    if (e instanceof SynthesizeUsage) {
      process.stderr.write(`synthesize: ${e.message} (${SYNTHESIZE_USAGE.replace(/^usage: /, 'usage: ')})\n`);
      return 2;
    }
    throw e;
  }
  try {
    const { report: r, steering } = await runSynthesize(args);
    const where = r.reached ? `reached target in ${r.timeToTarget_s!.toFixed(1)} s` : `still walking (distance ${r.finalDistance_m.toFixed(1)} m)`;
    process.stdout.write(`${where} (${r.paths.length} paths); ${steering}; jump ${r.maxTransitionJumpDeg.toFixed(1)}° at transitions `
      + `(source ${r.sourceMaxJumpDeg.toFixed(1)}°), foot skating ${(r.footSkate * 100).toFixed(1)}% (source ${(r.sourceFootSkate * 100).toFixed(1)}%), `
      + `${r.pruned} paths pruned, ${r.addedTurnDeg.toFixed(0)}° of turn added\n`);
    return 0;
  } catch (e) {
    return reportFailure('synthesize', e);
  }
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) {
  main(process.argv.slice(2)).then((code) => process.exit(code));
}
