/**
 * Which trials a corpus folder holds (docs/corpus.md §1): every BVH file, and every AMC with
 * the ASF skeleton of its subject. Pure apart from listing the folder.
 */
import { readdirSync, statSync } from 'node:fs';
import { basename, dirname, join, relative, sep } from 'node:path';
import { belongsTo, fileKind, subjectOf } from '../mocap/pairing';

export interface CorpusTrial {
  /** The take's name: the file name up to its first dot (`35_01`, `16_15` for 16_15.daz.bvh). */
  trial: string;
  /** Path relative to the corpus folder, with `/`: the trial's key in outputs. */
  file: string;
  /** Absolute paths. */
  amc?: string;
  asf?: string;
  bvh?: string;
  /** Why it cannot be analysed (an AMC without a skeleton). */
  problem?: string;
}

function walk(dir: string, out: string[]): void {
  let names: string[];
  try {
    names = readdirSync(dir);
  } catch {
    return;
  }
  for (const name of names.sort()) {
    if (name.startsWith('.') || name === 'node_modules') continue;
    const p = join(dir, name);
    let st;
    try {
      st = statSync(p); // follows symbolic links
    } catch {
      continue; // a dangling link
    }
    if (st.isDirectory()) walk(p, out);
    else if (st.isFile() && fileKind(name) !== 'other') out.push(p);
  }
}

const posix = (p: string) => p.split(sep).join('/');

/**
 * Whether an AMC and an ASF go together: the same CMU subject (`35_01.amc` ↔ `35.asf`), the
 * same name (`walk.amc` ↔ `walk.asf`, `walk_2.amc`), or a take number after it
 * (`charleston1.amc` ↔ `charleston.asf`).
 */
export function amcMatchesAsf(amc: string, asf: string): boolean {
  if (belongsTo(amc, asf)) return true;
  if (subjectOf(amc) !== null && subjectOf(asf) !== null) return false;
  const a = basename(amc).replace(/\.amc$/i, '').toLowerCase();
  const b = basename(asf).replace(/\.asf$/i, '').toLowerCase();
  return a.startsWith(b) && /^[ _-]?\d+$/.test(a.slice(b.length));
}

/** Length of the common leading folders of two paths: nearer skeletons win. */
function sharedDepth(a: string, b: string): number {
  const x = dirname(a).split(sep);
  const y = dirname(b).split(sep);
  let k = 0;
  while (k < x.length && k < y.length && x[k] === y[k]) k++;
  return k;
}

/** The trials under `root`, sorted by file. */
export function findTrials(root: string): CorpusTrial[] {
  const files: string[] = [];
  walk(root, files);
  const asfs = files.filter((f) => fileKind(f) === 'asf');
  const trials: CorpusTrial[] = [];
  for (const f of files) {
    const kind = fileKind(f);
    if (kind === 'asf') continue;
    const file = posix(relative(root, f));
    const trial = basename(f).replace(/\..*$/, '');
    if (kind === 'bvh') {
      trials.push({ trial, file, bvh: f });
      continue;
    }
    // The skeleton of the subject nearest in the folder tree; ties by name.
    const candidates = asfs.filter((s) => amcMatchesAsf(f, s))
      .sort((x, y) => sharedDepth(f, y) - sharedDepth(f, x) || (x < y ? -1 : x > y ? 1 : 0));
    if (candidates.length === 0) {
      const s = subjectOf(f);
      trials.push({ trial, file, amc: f, problem: `no skeleton for this AMC under the corpus folder (expected ${s !== null ? `${String(s).padStart(2, '0')}.asf` : 'an .asf of the same name'})` });
    } else {
      trials.push({ trial, file, amc: f, asf: candidates[0]! });
    }
  }
  return trials.sort((a, b) => (a.file < b.file ? -1 : a.file > b.file ? 1 : 0));
}

/**
 * The shard (0 … count − 1) of a trial: FNV-1a of its file path, so every machine of a job
 * array decides alone and the same trial always lands in the same shard.
 */
export function shardOf(file: string, count: number): number {
  let h = 0x811c9dc5;
  for (let k = 0; k < file.length; k++) {
    h ^= file.charCodeAt(k);
    h = Math.imul(h, 0x01000193) >>> 0;
  }
  return h % count;
}
