/** Command-line parsing for `npm run analyze`: strict, with one-line errors. */

export interface Shard {
  /** 0-based. */
  index: number;
  count: number;
}

export interface AnalyzeArgs {
  asf?: string;
  amc?: string;
  bvh?: string;
  /** The second recording of a comparison. */
  compareAsf?: string;
  compareAmc?: string;
  compareBvh?: string;
  /** Corpus mode: every trial under this folder. */
  corpus?: string;
  /** Corpus and merge output: .jsonl (one JSON line per trial) or .csv. */
  out?: string;
  shard?: Shard;
  resume: boolean;
  /** Merge mode: JSONL outputs (files or folders of them) to combine into --out. */
  merge: string[];
  /** Threads: the pool size for one file, trials at once for a corpus (default: cores). */
  jobs?: number;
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
       [--npy PREFIX] [--dot out.dot] [--graphml out.graphml] [--jobs N] [--quiet]
   or: npm run analyze -- (--asf S.asf --amc T.amc | --bvh T.bvh)
       (--compare-asf S2.asf --compare-amc T2.amc | --compare-amc T2.amc | --compare-bvh T2.bvh)
       [--step S] [--theta-half DEG] [--json out.json] [--png out.png] [--width PX] [--npy PREFIX]
   or: npm run analyze -- --corpus DIR --out results.jsonl|results.csv [--jobs N] [--shard I/N]
       [--resume] [--step S] [--theta-half DEG] [--theta-symmetric DEG]
   or: npm run analyze -- --merge shard.jsonl|DIR [--merge …] --out results.jsonl|results.csv`;

export class UsageError extends Error {}

const VALUE_FLAGS = new Set([
  '--asf', '--amc', '--bvh', '--compare-asf', '--compare-amc', '--compare-bvh', '--corpus', '--out', '--shard', '--merge',
  '--jobs', '--from', '--to', '--step', '--theta-half', '--theta-symmetric', '--json', '--png', '--npy', '--dot', '--graphml', '--width',
]);

export function parseArgs(argv: string[]): AnalyzeArgs {
  const a: AnalyzeArgs = { step: 1, width: 1200, quiet: false, help: false, resume: false, merge: [] };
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
    if (flag === '--resume') { a.resume = true; continue; }
    if (!VALUE_FLAGS.has(flag)) throw new UsageError(`unknown option "${flag}"`);
    const v = argv[++k];
    if (v === undefined || v.startsWith('--')) throw new UsageError(`${flag} needs a value`);
    switch (flag) {
      case '--asf': a.asf = v; break;
      case '--amc': a.amc = v; break;
      case '--bvh': a.bvh = v; break;
      case '--compare-asf': a.compareAsf = v; break;
      case '--compare-amc': a.compareAmc = v; break;
      case '--compare-bvh': a.compareBvh = v; break;
      case '--corpus': a.corpus = v; break;
      case '--out': a.out = v; break;
      case '--merge': a.merge.push(v); break;
      case '--shard': {
        const m = /^(\d+)\/(\d+)$/.exec(v);
        const index = m ? Number(m[1]) : NaN;
        const count = m ? Number(m[2]) : NaN;
        if (!m || count < 1 || index >= count) throw new UsageError(`--shard expects I/N with 0 ≤ I < N (e.g. 0/4), got "${v}"`);
        a.shard = { index, count };
        break;
      }
      case '--jobs': a.jobs = intArg(flag, v, 1); break;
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
  if (a.from !== undefined && a.to !== undefined && a.from > a.to) throw new UsageError(`--from ${a.from} is after --to ${a.to}`);
  const oneFile = a.asf || a.amc || a.bvh;
  const comparing = a.compareAsf || a.compareAmc || a.compareBvh;
  const perFileOutputs = (['json', 'png', 'npy', 'dot', 'graphml'] as const).filter((k) => a[k] !== undefined);
  if (a.merge.length > 0 || a.corpus) {
    const mode = a.corpus ? '--corpus' : '--merge';
    if (a.corpus && a.merge.length > 0) throw new UsageError('give either --corpus or --merge, not both');
    if (oneFile || comparing) throw new UsageError(`${mode} takes no --asf/--amc/--bvh/--compare-* files`);
    if (!a.out) throw new UsageError(`${mode} needs --out results.jsonl (or .csv)`);
    if (!/\.(jsonl|csv)$/i.test(a.out)) throw new UsageError(`--out must end in .jsonl or .csv, got "${a.out}"`);
    if (perFileOutputs.length > 0) throw new UsageError(`--${perFileOutputs[0]} is for one file; ${mode} writes one line per trial to --out`);
    if (a.merge.length > 0 && (a.shard || a.resume)) throw new UsageError('--shard and --resume belong to --corpus');
    return a;
  }
  if (a.shard || a.resume || a.out) throw new UsageError(`${a.out ? '--out' : a.shard ? '--shard' : '--resume'} belongs to --corpus`);
  if (a.bvh && (a.asf || a.amc)) throw new UsageError('give either --bvh or --asf with --amc, not both');
  if (!a.bvh && !(a.asf && a.amc)) throw new UsageError(a.asf || a.amc ? '--asf and --amc go together' : 'no input: give --asf S.asf --amc T.amc, --bvh T.bvh or --corpus DIR');
  if (comparing) {
    if (a.compareBvh && (a.compareAsf || a.compareAmc)) throw new UsageError('give either --compare-bvh or --compare-amc (with --compare-asf), not both');
    if (a.compareAsf && !a.compareAmc) throw new UsageError('--compare-asf needs --compare-amc');
    if (a.compareAmc && !a.compareAsf && !a.asf) throw new UsageError('--compare-amc needs --compare-asf (or an --asf to share)');
    if (a.dot || a.graphml) throw new UsageError(`--${a.dot ? 'dot' : 'graphml'} is for one recording; a comparison writes --json, --png and --npy`);
    if (a.from !== undefined || a.to !== undefined) throw new UsageError('--from/--to are for one recording; a comparison uses every frame (see --step)');
  }
  return a;
}
