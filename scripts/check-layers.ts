/**
 * The layer check (docs/architecture.md §1): reads every import of the project's TypeScript
 * (with TypeScript's own pre-parser, so imports shown in comments do not count) and fails when
 * one goes the wrong way:
 *
 * - the layers lib ← mocap ← similarity ← graph ← camera ← app ← views ← main: a module
 *   imports only its own layer and the ones before it;
 * - workers (workers/*.ts) host domain code (lib … camera) and import nothing else;
 * - Node-only code (src/node, src/cli) imports no app, views or main, and is imported only by
 *   Node code (src/node, src/cli, tests, bench, scripts, build configs); a Node built-in
 *   (`node:fs`, …) is imported only there;
 * - the drawing libraries (d3, three) are imported by views only;
 * - every folder of src is in a layer (a new one must be placed here and in the doc).
 *
 *   npx tsx scripts/check-layers.ts [root]    # exit code 1 and one line per bad import
 */
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { builtinModules } from 'node:module';
import { dirname, join, relative, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import ts from 'typescript';

/** The layers, lowest first: each may import itself and those before it. */
export const LAYERS = ['lib', 'mocap', 'similarity', 'graph', 'synthesis', 'camera', 'gestures', 'app', 'views', 'main'] as const;
/** The layers workers and Node-only code may build on. */
const DOMAIN = new Set<string>(['lib', 'mocap', 'similarity', 'graph', 'synthesis', 'camera', 'gestures']);
const DRAWING = new Set(['d3', 'three']);
const NODE_BUILTINS = new Set(builtinModules.flatMap((m) => [m, `node:${m}`]));

/** Where a file belongs: a layer, a worker, Node-only code in src, or a Node entry (tests, bench, scripts, configs). */
export type Place =
  | { kind: 'layer'; layer: (typeof LAYERS)[number]; rank: number }
  | { kind: 'worker' }
  | { kind: 'node' }
  | { kind: 'entry' }
  | { kind: 'unplaced'; folder: string };

export function placeOf(rel: string): Place {
  const p = rel.split(sep).join('/');
  if (p === 'src/main.ts') return { kind: 'layer', layer: 'main', rank: LAYERS.indexOf('main') };
  if (/^workers\/[^/]+\.ts$/.test(p)) return { kind: 'worker' };
  if (p.startsWith('src/node/') || p.startsWith('src/cli/')) return { kind: 'node' };
  const m = /^src\/([^/]+)\//.exec(p);
  if (m) {
    const k = (LAYERS as readonly string[]).indexOf(m[1]!);
    if (k >= 0 && m[1] !== 'main') return { kind: 'layer', layer: LAYERS[k]!, rank: k };
    return { kind: 'unplaced', folder: `src/${m[1]}` };
  }
  return { kind: 'entry' };
}

const describe = (p: Place) => (p.kind === 'layer' ? p.layer : p.kind === 'unplaced' ? p.folder : p.kind === 'node' ? 'Node-only code' : p.kind);

export interface Violation {
  file: string;
  line: number;
  specifier: string;
  problem: string;
}

function listTs(root: string, dir: string, out: string[]): void {
  let names: string[];
  try {
    names = readdirSync(join(root, dir));
  } catch {
    return;
  }
  for (const name of names.sort()) {
    const rel = join(dir, name);
    if (name === 'node_modules' || name === 'dist' || name.startsWith('.')) continue;
    // The AssemblyScript kernels are another language compiled on their own.
    if (rel.split(sep).join('/') === 'workers/wasm') continue;
    const st = statSync(join(root, rel));
    if (st.isDirectory()) listTs(root, rel, out);
    else if (/\.(ts|mts)$/.test(name) && !name.endsWith('.d.ts')) out.push(rel);
  }
}

/** The project files the check reads: src, workers, tests, bench, scripts and the root's configs. */
export function projectFiles(root: string): string[] {
  const out: string[] = [];
  for (const dir of ['src', 'workers', 'tests', 'bench', 'scripts']) listTs(root, dir, out);
  for (const name of readdirSync(root).sort()) if (/\.config\.(ts|mts)$/.test(name)) out.push(name);
  return out;
}

/** The project file a relative specifier names (TypeScript's extension-less resolution), or null. */
function resolveRelative(root: string, from: string, spec: string): string | null {
  const base = resolve(root, dirname(from), spec);
  for (const c of [base, `${base}.ts`, `${base}.mts`, join(base, 'index.ts')]) {
    try {
      if (statSync(c).isFile()) return relative(root, c);
    } catch { /* try the next */ }
  }
  return null;
}

function lineOf(text: string, pos: number): number {
  let line = 1;
  for (let k = 0; k < pos && k < text.length; k++) if (text.charCodeAt(k) === 10) line++;
  return line;
}

/** Why `from` may not import `to` (null when it may). */
function ruleFor(from: Place, to: Place): string | null {
  if (from.kind === 'entry') return null;
  if (to.kind === 'unplaced') return null; // reported once, for the file itself
  if (to.kind === 'entry') return 'src and workers import nothing from tests, bench or scripts';
  if (to.kind === 'worker') return 'workers are started (new Worker(new URL(…))), never imported';
  if (from.kind === 'worker') {
    return to.kind === 'layer' && DOMAIN.has(to.layer) ? null : `a worker hosts domain code (${[...DOMAIN].join(', ')}) only`;
  }
  if (from.kind === 'node') {
    if (to.kind === 'node') return null;
    return to.kind === 'layer' && DOMAIN.has(to.layer) ? null : 'Node-only code builds on domain code only, never on the page (app, views, main)';
  }
  if (from.kind === 'layer') {
    if (to.kind === 'node') return 'Node-only code (src/node, src/cli) is imported only by Node code';
    if (to.kind === 'layer' && to.rank > from.rank) return `${from.layer} is below ${to.layer} (${LAYERS.join(' ← ')})`;
  }
  return null;
}

/** Every import that breaks a rule, under `root` (default: this repository). */
export function checkLayers(root: string): Violation[] {
  const out: Violation[] = [];
  const unplaced = new Set<string>();
  for (const file of projectFiles(root)) {
    const from = placeOf(file);
    if (from.kind === 'unplaced') {
      if (!unplaced.has(from.folder)) {
        unplaced.add(from.folder);
        out.push({ file, line: 1, specifier: '', problem: `${from.folder} is in no layer: place it in scripts/check-layers.ts and docs/architecture.md §1` });
      }
      continue;
    }
    const text = readFileSync(join(root, file), 'utf8');
    const info = ts.preProcessFile(text, true, true);
    for (const ref of info.importedFiles) {
      const spec = ref.fileName;
      const line = lineOf(text, ref.pos);
      const nodeOnly = from.kind === 'node' || from.kind === 'entry';
      if (!spec.startsWith('.')) {
        const pkg = spec.startsWith('@') ? spec.split('/').slice(0, 2).join('/') : spec.split('/')[0]!;
        if (NODE_BUILTINS.has(spec) || NODE_BUILTINS.has(pkg)) {
          if (!nodeOnly) out.push({ file, line, specifier: spec, problem: `a Node built-in in ${describe(from)} code: only src/node, src/cli, tests, bench and scripts run in Node` });
        } else if (DRAWING.has(pkg) && !(from.kind === 'layer' && from.layer === 'views') && from.kind !== 'entry') {
          out.push({ file, line, specifier: spec, problem: `${pkg} draws: only views import it` });
        }
        continue;
      }
      // Asset imports (`…/masks.wasm?url`, styles) are the bundler's, not modules of a layer.
      if (/\?|\.(css|wasm|json|svg|png)$/.test(spec)) continue;
      const target = resolveRelative(root, file, spec);
      if (!target) {
        out.push({ file, line, specifier: spec, problem: 'resolves to no file' });
        continue;
      }
      const why = ruleFor(from, placeOf(target));
      if (why) out.push({ file, line, specifier: spec, problem: `${describe(from)} imports ${describe(placeOf(target))} (${target.split(sep).join('/')}): ${why}` });
    }
  }
  return out;
}

const invoked = process.argv[1] !== undefined && resolve(process.argv[1]) === fileURLToPath(import.meta.url);
if (invoked) {
  const root = resolve(process.argv[2] ?? join(dirname(fileURLToPath(import.meta.url)), '..'));
  const bad = checkLayers(root);
  for (const v of bad) console.error(`${v.file}:${v.line}: ${v.specifier ? `'${v.specifier}': ` : ''}${v.problem}`);
  if (bad.length > 0) {
    console.error(`check-layers: ${bad.length} import${bad.length === 1 ? '' : 's'} against the layers (docs/architecture.md §1)`);
    process.exit(1);
  }
  console.log(`check-layers: ${projectFiles(root).length} files, every import follows the layers`);
}
