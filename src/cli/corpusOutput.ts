/**
 * Corpus results on disk (docs/corpus.md §2): one JSON line per trial (.jsonl) or one row of a
 * flat table (.csv). Lines are appended one whole write at a time as each trial finishes, so a
 * run that is killed keeps every finished trial; `--resume` reads them back and skips them.
 */
import { closeSync, existsSync, openSync, readdirSync, readFileSync, statSync, writeSync } from 'node:fs';
import { join } from 'node:path';

/** A finished trial, as written. Key order is fixed: lines compare as text. */
export interface TrialRecord {
  trial: string;
  file: string;
  frames?: number;
  fps?: number;
  classification?: { labels: string[]; period_s: number | null; symmetricFraction?: number };
  motifs?: Array<{ label: string; from: number; to: number; period_s?: number; score?: number; [k: string]: unknown }>;
  symmetricFraction?: number;
  graph?: { nodes: number; edges: number };
  timings?: Record<string, number>;
  error?: string;
}

export type OutputFormat = 'jsonl' | 'csv';

export function formatOf(path: string): OutputFormat {
  return /\.csv$/i.test(path) ? 'csv' : 'jsonl';
}

export const CSV_COLUMNS = [
  'trial', 'file', 'frames', 'fps', 'classification', 'period_s', 'symmetricFraction', 'motifs', 'motif_spans',
  'nodes', 'edges', 'parse_ms', 'similarity_ms', 'analysis_ms', 'total_ms', 'error',
] as const;

function csvField(v: unknown): string {
  if (v === undefined || v === null) return '';
  const s = typeof v === 'number' ? (Number.isInteger(v) ? String(v) : String(Number(v.toPrecision(6)))) : String(v);
  // Never a newline inside a field: one trial is one physical line, which resume relies on.
  const flat = s.replace(/[\r\n]+/g, ' ');
  return /[",]/.test(flat) ? `"${flat.replace(/"/g, '""')}"` : flat;
}

/** `label from-to` per motif, with `@score` when the motif has one, `;`-separated. */
function motifSpans(r: TrialRecord): string {
  return (r.motifs ?? []).map((m) => `${m.label} ${m.from}-${m.to}${typeof m.score === 'number' ? `@${Number(m.score.toPrecision(3))}` : ''}`).join('; ');
}

export function csvRow(r: TrialRecord): string {
  const t = r.timings ?? {};
  const cells: Record<(typeof CSV_COLUMNS)[number], unknown> = {
    trial: r.trial, file: r.file, frames: r.frames, fps: r.fps,
    classification: r.classification?.labels.join(' '), period_s: r.classification?.period_s,
    symmetricFraction: r.symmetricFraction, motifs: r.motifs?.length, motif_spans: r.motifs ? motifSpans(r) : undefined,
    nodes: r.graph?.nodes, edges: r.graph?.edges,
    parse_ms: t.parse_ms, similarity_ms: t.similarity_ms, analysis_ms: t.analysis_ms, total_ms: t.total_ms,
    error: r.error,
  };
  return CSV_COLUMNS.map((c) => csvField(cells[c])).join(',');
}

export function formatLine(r: TrialRecord, format: OutputFormat): string {
  return (format === 'csv' ? csvRow(r) : JSON.stringify(r)) + '\n';
}

/** The first field of a CSV line (RFC 4180 quoting), and the second. */
function csvFirstTwo(line: string): [string, string] | null {
  const out: string[] = [];
  let k = 0;
  while (out.length < 2 && k <= line.length) {
    let v = '';
    if (line[k] === '"') {
      k++;
      for (;;) {
        if (k >= line.length) return null; // unterminated: a torn line
        if (line[k] === '"') {
          if (line[k + 1] === '"') { v += '"'; k += 2; continue; }
          k++;
          break;
        }
        v += line[k++];
      }
    } else {
      const e = line.indexOf(',', k);
      v = line.slice(k, e < 0 ? line.length : e);
      k = e < 0 ? line.length : e;
    }
    out.push(v);
    if (line[k] !== ',') break;
    k++;
  }
  return out.length === 2 ? [out[0]!, out[1]!] : null;
}

/** Reads the records of a .jsonl output; torn or foreign lines are skipped. */
export function readJsonl(path: string): TrialRecord[] {
  const out: TrialRecord[] = [];
  for (const line of readFileSync(path, 'utf8').split('\n')) {
    if (!line.trim()) continue;
    try {
      const r = JSON.parse(line) as TrialRecord;
      if (r && typeof r.file === 'string' && typeof r.trial === 'string') out.push(r);
    } catch {
      // A line cut short by a killed run: that trial is simply done again.
    }
  }
  return out;
}

/** `file` of every trial already in an output (for --resume). */
export function finishedFiles(path: string): Set<string> {
  const done = new Set<string>();
  if (!existsSync(path)) return done;
  if (formatOf(path) === 'jsonl') {
    for (const r of readJsonl(path)) done.add(r.file);
    return done;
  }
  const lines = readFileSync(path, 'utf8').split('\n');
  const complete = lines.slice(0, -1); // the part after the last newline may be torn
  for (const line of complete.slice(1)) {
    const f = csvFirstTwo(line);
    if (f && f[1]) done.add(f[1]);
  }
  return done;
}

/**
 * An output opened for appending: writes the CSV header into a new or empty file and ends a
 * torn last line first, so the next record starts on a line of its own.
 */
export class OutputFile {
  readonly format: OutputFormat;
  private readonly fd: number;

  constructor(readonly path: string, append: boolean) {
    this.format = formatOf(path);
    const had = append && existsSync(path) ? statSync(path).size : 0;
    this.fd = openSync(path, append ? 'a' : 'w');
    if (had > 0) {
      const text = readFileSync(path);
      if (text[text.length - 1] !== 0x0a) writeSync(this.fd, '\n');
    } else if (this.format === 'csv') {
      writeSync(this.fd, CSV_COLUMNS.join(',') + '\n');
    }
  }

  /** One whole line in one write. */
  write(r: TrialRecord): void {
    writeSync(this.fd, formatLine(r, this.format));
  }

  close(): void {
    closeSync(this.fd);
  }
}

/** Orders records by file, the key of a trial. */
export function byFile(a: TrialRecord, b: TrialRecord): number {
  return a.file < b.file ? -1 : a.file > b.file ? 1 : 0;
}

/**
 * Combines shard outputs (.jsonl files, or folders of them) into one output, one line per
 * file sorted by file; a success wins over an error for the same file (a retried shard).
 * Returns the number of trials written.
 */
export function mergeOutputs(inputs: string[], out: string): { trials: number; errors: number } {
  const files: string[] = [];
  for (const p of inputs) {
    if (!existsSync(p)) throw new Error(`--merge: ${p} does not exist`);
    if (statSync(p).isDirectory()) files.push(...readdirSync(p).filter((f) => f.endsWith('.jsonl')).sort().map((f) => join(p, f)));
    else files.push(p);
  }
  const best = new Map<string, TrialRecord>();
  for (const f of files) {
    for (const r of readJsonl(f)) {
      const had = best.get(r.file);
      if (!had || (had.error !== undefined && r.error === undefined)) best.set(r.file, r);
    }
  }
  const records = [...best.values()].sort(byFile);
  const o = new OutputFile(out, false);
  try {
    for (const r of records) o.write(r);
  } finally {
    o.close();
  }
  return { trials: records.length, errors: records.filter((r) => r.error !== undefined).length };
}
