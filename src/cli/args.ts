/** Command-line parsing for `npm run analyze`: strict, with one-line errors. */

export interface AnalyzeArgs {
  asf?: string;
  amc?: string;
  bvh?: string;
  from?: number;
  to?: number;
  step: number;
  thetaHalf?: number;
  thetaSymmetric?: number;
  json?: string;
  png?: string;
  npy?: string;
  dot?: string;
  graphml?: string;
  width: number;
  quiet: boolean;
  help: boolean;
}

export const USAGE = `usage: npm run analyze -- (--asf S.asf --amc T.amc | --bvh T.bvh) [--from F] [--to F] [--step S]
       [--theta-half DEG] [--theta-symmetric DEG] [--json out.json] [--png out.png] [--width PX]
       [--npy PREFIX] [--dot out.dot] [--graphml out.graphml] [--quiet]`;

export class UsageError extends Error {}

const VALUE_FLAGS = new Set(['--asf', '--amc', '--bvh', '--from', '--to', '--step', '--theta-half', '--theta-symmetric', '--json', '--png', '--npy', '--dot', '--graphml', '--width']);

export function parseArgs(argv: string[]): AnalyzeArgs {
  const a: AnalyzeArgs = { step: 1, width: 1200, quiet: false, help: false };
  const intArg = (flag: string, v: string, min: number): number => {
    const n = Number(v);
    if (!Number.isInteger(n) || n < min) throw new UsageError(`${flag} expects a whole number ≥ ${min}, got "${v}"`);
    return n;
  };
  const angleArg = (flag: string, v: string): number => {
    const n = Number(v);
    if (!Number.isFinite(n) || n <= 0 || n >= 180) throw new UsageError(`${flag} expects an angle in degrees (0, 180), got "${v}"`);
    return n;
  };
  for (let k = 0; k < argv.length; k++) {
    const flag = argv[k]!;
    if (flag === '--help' || flag === '-h') { a.help = true; continue; }
    if (flag === '--quiet' || flag === '-q') { a.quiet = true; continue; }
    if (!VALUE_FLAGS.has(flag)) throw new UsageError(`unknown option "${flag}"`);
    const v = argv[++k];
    if (v === undefined || v.startsWith('--')) throw new UsageError(`${flag} needs a value`);
    switch (flag) {
      case '--asf': a.asf = v; break;
      case '--amc': a.amc = v; break;
      case '--bvh': a.bvh = v; break;
      case '--from': a.from = intArg(flag, v, 1); break;
      case '--to': a.to = intArg(flag, v, 1); break;
      case '--step': a.step = intArg(flag, v, 1); break;
      case '--theta-half': a.thetaHalf = angleArg(flag, v); break;
      case '--theta-symmetric': a.thetaSymmetric = angleArg(flag, v); break;
      case '--json': a.json = v; break;
      case '--png': a.png = v; break;
      case '--npy': a.npy = v; break;
      case '--dot': a.dot = v; break;
      case '--graphml': a.graphml = v; break;
      case '--width': a.width = intArg(flag, v, 16); break;
    }
  }
  if (a.help) return a;
  if (a.bvh && (a.asf || a.amc)) throw new UsageError('give either --bvh or --asf with --amc, not both');
  if (!a.bvh && !(a.asf && a.amc)) throw new UsageError(a.asf || a.amc ? '--asf and --amc go together' : 'no input: give --asf S.asf --amc T.amc or --bvh T.bvh');
  if (a.from !== undefined && a.to !== undefined && a.from > a.to) throw new UsageError(`--from ${a.from} is after --to ${a.to}`);
  return a;
}
