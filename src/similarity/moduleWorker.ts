/**
 * Node only: a worker_threads Worker that runs a given module of this project. Under tsx or
 * vitest the module is TypeScript, which a bare worker cannot load, so the worker first
 * registers tsx's loader when the module's URL ends in .ts. Used for the similarity pool's
 * workers and the CLI's corpus workers.
 */
import { dirname, join } from 'node:path';
import { createRequire } from 'node:module';
import { pathToFileURL } from 'node:url';
import { Worker } from 'node:worker_threads';

export function startModuleWorker(moduleUrl: string, workerData: unknown): Worker {
  let code = `import(${JSON.stringify(moduleUrl)})`;
  if (moduleUrl.endsWith('.ts')) {
    const tsxRoot = dirname(createRequire(moduleUrl).resolve('tsx/package.json'));
    const tsx = pathToFileURL(join(tsxRoot, 'dist', 'esm', 'api', 'index.mjs')).href;
    code = `import(${JSON.stringify(tsx)}).then((api) => { api.register(); return import(${JSON.stringify(moduleUrl)}); })`;
  }
  return new Worker(code, { eval: true, execArgv: [], workerData });
}
