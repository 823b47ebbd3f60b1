/**
 * vitest globalSetup of the unit project: the kernel tests load workers/wasm/build/*.wasm, which
 * a fresh clone does not have (and an edited kernel source makes stale). scripts/build-wasm.mjs
 * builds what is missing or older than its source and is a no-op otherwise; when it cannot
 * build, the run stops here with one message instead of a failure in every file that loads a
 * kernel.
 */
import { spawnSync } from 'node:child_process';
import { join } from 'node:path';
import { PROJECT_ROOT } from '../dataDir';

export default function setup(): void {
  const r = spawnSync(process.execPath, [join(PROJECT_ROOT, 'scripts', 'build-wasm.mjs')], { cwd: PROJECT_ROOT, encoding: 'utf8' });
  if (r.stdout.trim()) process.stdout.write(`${r.stdout.trimEnd().replace(/^/gm, '[unit setup] ')}\n`);
  if (r.status !== 0) {
    const why = (r.stderr || r.error?.message || `exit code ${r.status}`).trim();
    throw new Error(`The WebAssembly kernels (workers/wasm/build/*.wasm) are missing or out of date and could not be built.\n` +
      `Run \`npm ci\` (which builds them), or \`npm run build:wasm\` to see the compiler's errors.\n${why}`);
  }
}
