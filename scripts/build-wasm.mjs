#!/usr/bin/env node
// Compiles every workers/wasm/*.ts (AssemblyScript) to workers/wasm/build/<name>.wasm, and,
// for sources whose first line carries `// @shared-memory`, also <name>.shared.wasm (imported,
// shared memory) for workers that write into one WebAssembly.Memory.
// Called by `npm install` (prepare), `npm test`, `npm start`, `npm run build` and `npm run bench`,
// so it must be a fast no-op when nothing changed: an output is rebuilt only when it is older
// than its source or than this script (which holds the flags).
import { readdirSync, readFileSync, statSync, mkdirSync, existsSync, rmSync } from 'node:fs';
import { dirname, join, relative, basename } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');
const SRC_DIR = join(ROOT, 'workers', 'wasm');
const OUT_DIR = join(SRC_DIR, 'build');
const SELF = fileURLToPath(import.meta.url);

// docs/stack.md: SIMD is required for v128; the stub runtime and no abort import keep the module
// free of a GC and of host imports, so the same file loads in Node and in the browser.
const BASE_FLAGS = ['--enable', 'simd', '-O3', '--runtime', 'stub', '--noAssert', '--use', 'abort=', '--initialMemory', '1'];
const SHARED_FLAGS = ['--enable', 'threads', '--importMemory', '--sharedMemory', '--maximumMemory', '16384'];

const force = process.argv.includes('--force');

function mtime(path) {
  return existsSync(path) ? statSync(path).mtimeMs : -Infinity;
}

const sources = existsSync(SRC_DIR)
  ? readdirSync(SRC_DIR).filter((f) => f.endsWith('.ts') && !f.endsWith('.d.ts')).sort()
  : [];

const jobs = [];
const selfTime = mtime(SELF);
for (const file of sources) {
  const src = join(SRC_DIR, file);
  const name = basename(file, '.ts');
  const firstLine = readFileSync(src, 'utf8').split('\n', 1)[0] ?? '';
  const variants = [{ out: join(OUT_DIR, `${name}.wasm`), flags: [] }];
  if (firstLine.includes('@shared-memory')) variants.push({ out: join(OUT_DIR, `${name}.shared.wasm`), flags: SHARED_FLAGS });
  const srcTime = Math.max(mtime(src), selfTime);
  for (const v of variants) {
    if (force || mtime(v.out) <= srcTime) jobs.push({ src, ...v });
  }
}

if (jobs.length === 0) {
  process.exit(0);
}

mkdirSync(OUT_DIR, { recursive: true });
// Loading the compiler costs about a second, so only when something is to be built.
const asc = await import('assemblyscript/asc');
let failed = 0;
for (const job of jobs) {
  const args = [relative(ROOT, job.src), '-o', relative(ROOT, job.out), ...BASE_FLAGS, ...job.flags];
  const t0 = performance.now();
  let errText = '';
  const stderr = { write(s) { errText += typeof s === 'string' ? s : Buffer.from(s).toString(); return true; } };
  const stdout = { write(s) { process.stdout.write(s); return true; } };
  // A failed compile must not leave an older .wasm behind that looks current.
  rmSync(job.out, { force: true });
  let result;
  try {
    const cwd = process.cwd();
    process.chdir(ROOT);
    try {
      result = await asc.main(args, { stdout, stderr });
    } finally {
      process.chdir(cwd);
    }
  } catch (e) {
    result = { error: e };
  }
  if (result.error || !existsSync(job.out)) {
    failed++;
    process.stderr.write(`build-wasm: FAILED to compile ${relative(ROOT, job.src)} → ${relative(ROOT, job.out)}\n`);
    if (errText) process.stderr.write(errText.endsWith('\n') ? errText : errText + '\n');
    if (result.error) process.stderr.write(`build-wasm: ${result.error.message ?? result.error}\n`);
    continue;
  }
  if (errText) process.stderr.write(errText); // warnings
  console.log(`build-wasm: ${relative(ROOT, job.out)} (${statSync(job.out).size} bytes, ${Math.round(performance.now() - t0)} ms)`);
}
if (failed > 0) {
  process.stderr.write(`build-wasm: ${failed} of ${jobs.length} WebAssembly build(s) failed; fix the AssemblyScript errors above.\n`);
  process.exit(1);
}
