/**
 * Which dropped files make which clips, pure (names only). One ASF with many AMCs gives a clip
 * each; an AMC without its ASF pairs with a skeleton of the same subject loaded earlier (CMU
 * naming: NN_TT.amc ↔ NN.asf), saying so, or waits for one; a BVH is a clip on its own.
 */

export interface NamedFile { name: string }

export type FileKind = 'asf' | 'amc' | 'bvh' | 'other';

export function fileKind(name: string): FileKind {
  const m = /\.([a-z0-9]+)$/i.exec(name);
  const ext = m ? m[1]!.toLowerCase() : '';
  return ext === 'asf' || ext === 'amc' || ext === 'bvh' ? ext : 'other';
}

/** The subject of a CMU trial or skeleton name (`135_04.amc`, `135.asf` → 135), or null. */
export function subjectOf(name: string): number | null {
  const base = name.replace(/^.*[\\/]/, '');
  const trial = /(\d+)_[^\\/]*\.amc$/i.exec(base);
  if (trial) return Number(trial[1]);
  const skel = /(?:^|[^\d])(\d+)\.asf$/i.exec(base);
  if (skel) return Number(skel[1]);
  return null;
}

function stem(name: string): string {
  return name.replace(/^.*[\\/]/, '').replace(/\.[^.]*$/, '').toLowerCase();
}

/** Whether an AMC and an ASF belong together by name: same subject, or `walk.amc` ↔ `walk.asf`. */
export function belongsTo(amc: string, asf: string): boolean {
  const sa = subjectOf(amc);
  const sb = subjectOf(asf);
  if (sa !== null && sb !== null) return sa === sb;
  const a = stem(amc);
  const b = stem(asf);
  return a === b || a.startsWith(`${b}_`) || a.startsWith(`${b}-`);
}

export type Job<F> =
  | { kind: 'amc'; asf: F; amc: F }
  | { kind: 'bvh'; file: F };

export interface Plan<F> {
  /** Clips to make, in the order the files came. */
  jobs: Job<F>[];
  /** Skeletons to keep for AMCs that come later. */
  skeletons: F[];
  /** AMCs still without a skeleton. */
  waiting: F[];
  /** Sentences for the status line: pairings made across batches, what is missing. */
  notes: string[];
  /** Files that are not motion files. */
  rejected: F[];
}

/**
 * Plans one batch. `known` are skeletons from earlier batches, `pending` AMCs from earlier
 * batches still waiting for one. Within a batch a single ASF serves every AMC (whatever its
 * name); with several ASFs each AMC takes the one of its subject.
 */
export function planFiles<F extends NamedFile>(files: readonly F[], known: readonly F[] = [], pending: readonly F[] = []): Plan<F> {
  const plan: Plan<F> = { jobs: [], skeletons: [], waiting: [], notes: [], rejected: [] };
  const asfs: F[] = [];
  const amcs: F[] = [];
  const order: F[] = [];
  for (const f of files) {
    const kind = fileKind(f.name);
    if (kind === 'asf') asfs.push(f);
    else if (kind === 'amc') { amcs.push(f); order.push(f); }
    else if (kind === 'bvh') order.push(f);
    else plan.rejected.push(f);
  }
  plan.skeletons.push(...asfs);

  const pick = (amc: F, pool: readonly F[]): F | null => {
    // Prefer the newest skeleton of the right subject.
    for (let k = pool.length - 1; k >= 0; k--) if (belongsTo(amc.name, pool[k]!.name)) return pool[k]!;
    return null;
  };

  const handleAmc = (amc: F, fromEarlier: boolean) => {
    let asf = pick(amc, asfs);
    if (!asf && asfs.length === 1) {
      // One skeleton in the batch serves every AMC in it, unless the names say it belongs to
      // another subject and a skeleton of the right one is already loaded.
      const only = asfs[0]!;
      const bothNumbered = subjectOf(amc.name) !== null && subjectOf(only.name) !== null;
      if (!bothNumbered) asf = only;
      else if (!fromEarlier && !pick(amc, known)) {
        asf = only;
        plan.notes.push(`${amc.name} read with ${only.name}, a different subject`);
      }
    }
    if (asf) {
      if (fromEarlier) plan.notes.push(`${amc.name} paired with ${asf.name}`);
      plan.jobs.push({ kind: 'amc', asf, amc });
      return;
    }
    asf = pick(amc, known);
    if (asf) {
      plan.notes.push(`${amc.name} paired with ${asf.name} loaded earlier`);
      plan.jobs.push({ kind: 'amc', asf, amc });
      return;
    }
    plan.waiting.push(amc);
    const s = subjectOf(amc.name);
    plan.notes.push(`${amc.name} needs its skeleton${s !== null ? ` (${String(s).padStart(2, '0')}.asf)` : ' (.asf)'}: open it too`);
  };

  // AMCs from earlier batches first: a newly opened ASF is often what they waited for.
  if (asfs.length > 0) {
    for (const amc of pending) handleAmc(amc, true);
  } else {
    plan.waiting.push(...pending);
  }
  for (const f of order) {
    if (fileKind(f.name) === 'bvh') plan.jobs.push({ kind: 'bvh', file: f });
    else handleAmc(f, false);
  }
  for (const f of plan.rejected) plan.notes.push(`${f.name} is not a motion file (.asf, .amc or .bvh)`);
  return plan;
}
