/**
 * vitest globalSetup of the e2e project: builds the site (wasm, then `vite build`, into a
 * fresh folder so two runs at once never serve each other's half-written files), serves it
 * twice (with COOP/COEP at /, and on a sub-path without any special header, like a plain
 * static host) and hands the URLs to the tests through `inject('site')`.
 * PP_E2E_NO_BUILD=1 serves the existing dist/ instead (for quick reruns after `npm run build`).
 */
import { execFileSync, spawn } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { setPriority, tmpdir } from 'node:os';
import { join } from 'node:path';
import type { TestProject } from 'vitest/node';
import { PROJECT_ROOT } from '../dataDir';
import { WRITER_PID } from './fixtureClips';
import { serveStatic } from './server';

declare module 'vitest' {
  export interface ProvidedContext {
    /** The two servers' URLs, and the built site's folder (for servers a test starts itself). */
    site: { isolated: string; plain: string; dist: string };
    /** The folder where tests/e2e/fixtureClips.ts writes the clips some tests play. */
    fixtureClips: string;
  }
}

export default async function setup(project: TestProject): Promise<() => Promise<void>> {
  // The clips of the gestures and long tests are rendered in their own process while the site
  // builds (tests/e2e/fixtureClips.ts).
  const fixtureClips = mkdtempSync(join(tmpdir(), 'pp-clips-'));
  // One process (node with tsx's loader, not tsx's CLI, which runs the script in a child): its
  // pid is the writer's, for a test that must stop it.
  const clipWriter = spawn(process.execPath, ['--import', 'tsx', join(PROJECT_ROOT, 'tests', 'e2e', 'fixtureClips.ts')], {
    cwd: PROJECT_ROOT, stdio: ['ignore', 'ignore', 'inherit'], env: { ...process.env, PP_FIXTURE_CLIPS_DIR: fixtureClips },
  });
  // At the lowest priority: it has until its tests start, and the tests before them play video
  // in real time.
  if (clipWriter.pid !== undefined) {
    // So that a test that finds it starved can stop it and write its clips itself.
    writeFileSync(join(fixtureClips, WRITER_PID), String(clipWriter.pid));
    try { setPriority(clipWriter.pid, 19); } catch { /* not allowed here: it runs at normal priority */ }
  }
  project.provide('fixtureClips', fixtureClips);
  let dist = join(PROJECT_ROOT, 'dist');
  let scratch: string | null = null;
  if (!process.env.PP_E2E_NO_BUILD || !existsSync(join(dist, 'index.html'))) {
    scratch = mkdtempSync(join(tmpdir(), 'pp-site-'));
    dist = join(scratch, 'dist');
    // vitest sets NODE_ENV=test, which would make vite build a development bundle (no service
    // worker, no minification): build what `npm run build` builds.
    const env = { ...process.env, NODE_ENV: 'production' };
    const run = (args: string[]) => execFileSync(process.execPath, args, { cwd: PROJECT_ROOT, env, stdio: ['ignore', 'ignore', 'inherit'] });
    run([join(PROJECT_ROOT, 'scripts', 'build-wasm.mjs')]);
    run([join(PROJECT_ROOT, 'node_modules', 'vite', 'bin', 'vite.js'), 'build', '--logLevel', 'warn', '--outDir', dist, '--emptyOutDir']);
  }
  const isolated = await serveStatic(dist, { isolation: true });
  const plain = await serveStatic(dist, { base: '/some/sub/path/' });
  project.provide('site', { isolated: isolated.url, plain: plain.url, dist });
  return async () => {
    if (clipWriter.exitCode === null) clipWriter.kill('SIGTERM');
    rmSync(fixtureClips, { recursive: true, force: true });
    await isolated.close();
    await plain.close();
    if (scratch) rmSync(scratch, { recursive: true, force: true });
  };
}
