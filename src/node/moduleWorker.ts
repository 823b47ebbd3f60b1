/**
 * Node only: a worker_threads Worker that runs a given module of this project. Under tsx or
 * vitest the module is TypeScript, which a bare worker cannot load. Two ways in:
 *
 * - `bundle` (after prepareModuleWorker): the module and what it imports, bundled by esbuild
 *   (which tsx brings) into one script the worker evaluates, so the worker starts in tens of
 *   milliseconds; the bundle is kept on disk until one of its files changes.
 * - otherwise the worker registers tsx's loader first (a few hundred milliseconds per worker:
 *   fine for long-lived workers).
 */
import { mkdir, readFile, rename, stat, writeFile } from 'node:fs/promises';
import { dirname, join } from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { setFlagsFromString } from 'node:v8';
import { Worker } from 'node:worker_threads';

/**
 * Node 20 can abort the whole process (`NodePlatform::ForIsolate … Assertion failed`) when a
 * worker's isolate is disposed while one of its JavaScript functions is still being optimised on
 * a background thread: the compile job asks the platform for an isolate it no longer knows. It
 * hit the command line's pool and the tests now and then, at the end of a run. Isolates made
 * after this flag is set optimise on their own thread instead, so a worker that ends leaves no
 * job behind. The hot loops are WebAssembly, whose compilation this flag does not touch.
 */
setFlagsFromString('--no-concurrent-recompilation');

interface EsbuildLike {
  build(opts: Record<string, unknown>): Promise<{ outputFiles?: Array<{ text: string }>; metafile?: { inputs: Record<string, unknown> } }>;
}

/**
 * A CommonJS bundle has no import.meta: each TypeScript module's `import.meta.url` becomes its
 * own file URL, so paths relative to a module (the .wasm files) stay right.
 */
const ownImportMetaUrl = {
  name: 'own-import-meta-url',
  setup(build: { onLoad(opts: { filter: RegExp }, cb: (args: { path: string }) => Promise<{ contents: string; loader: string }>): void }) {
    build.onLoad({ filter: /\.ts$/ }, async (args) => ({
      contents: (await readFile(args.path, 'utf8')).replaceAll('import.meta.url', JSON.stringify(pathToFileURL(args.path).href)),
      loader: 'ts',
    }));
  },
};

/** Bundles made (or being made) in this process, by module URL; null: esbuild failed. */
const bundles = new Map<string, Promise<string | null>>();
const ready = new Map<string, string | null>();

function tsxRoot(moduleUrl: string): string {
  return dirname(createRequire(moduleUrl).resolve('tsx/package.json'));
}

/** A bundle kept on disk with the size and time of every file in it. */
interface CachedBundle {
  inputs: Array<{ path: string; size: number; mtimeMs: number }>;
  code: string;
}

function cachePath(moduleUrl: string): string {
  const name = fileURLToPath(moduleUrl).replace(/[^A-Za-z0-9]+/g, '_').slice(-120);
  return join(dirname(tsxRoot(moduleUrl)), '.cache', 'performance-physics', `worker-${name}.json`);
}

/** The bundle of an earlier process when none of its files changed since (else null). */
async function cachedBundle(moduleUrl: string): Promise<string | null> {
  try {
    const c = JSON.parse(await readFile(cachePath(moduleUrl), 'utf8')) as CachedBundle;
    for (const f of c.inputs) {
      const st = await stat(f.path);
      if (st.size !== f.size || st.mtimeMs !== f.mtimeMs) return null;
    }
    return typeof c.code === 'string' && c.inputs.length > 0 ? c.code : null;
  } catch {
    return null;
  }
}

async function bundleWithEsbuild(moduleUrl: string): Promise<string | null> {
  const esbuild = createRequire(join(tsxRoot(moduleUrl), 'package.json'))('esbuild') as EsbuildLike;
  const cwd = process.cwd();
  const out = await esbuild.build({
    entryPoints: [fileURLToPath(moduleUrl)], bundle: true, platform: 'node', format: 'cjs', target: 'node20',
    write: false, logLevel: 'silent', metafile: true, absWorkingDir: cwd, plugins: [ownImportMetaUrl],
  });
  const code = out.outputFiles?.[0]?.text ?? null;
  if (code === null) return null;
  try {
    const inputs = await Promise.all(Object.keys(out.metafile?.inputs ?? {}).map(async (rel) => {
      const path = join(cwd, rel);
      const st = await stat(path);
      return { path, size: st.size, mtimeMs: st.mtimeMs };
    }));
    const file = cachePath(moduleUrl);
    await mkdir(dirname(file), { recursive: true });
    // Written aside and renamed: another process may be reading the cache meanwhile.
    const tmp = `${file}.${process.pid}.tmp`;
    await writeFile(tmp, JSON.stringify({ inputs, code } satisfies CachedBundle));
    await rename(tmp, file);
  } catch {
    // No cache (e.g. a read-only install): the next process bundles again.
  }
  return code;
}

/**
 * Bundles a module for startModuleWorker(…, { bundle: true }) as one CommonJS script, in
 * esbuild's own process (this thread stays free, e.g. to parse a file meanwhile). Resolves
 * once the bundle is there; without esbuild the workers fall back to tsx's loader. The bundle
 * is kept in node_modules/.cache and reused by later processes until one of its files
 * changes: starting esbuild costs a fresh command-line process more than its workers do.
 */
export function prepareModuleWorker(moduleUrl: string): Promise<void> {
  if (!moduleUrl.endsWith('.ts')) return Promise.resolve();
  let p = bundles.get(moduleUrl);
  if (!p) {
    p = (async () => {
      try {
        return (await cachedBundle(moduleUrl)) ?? (await bundleWithEsbuild(moduleUrl));
      } catch {
        return null;
      }
    })();
    bundles.set(moduleUrl, p);
    void p.then((code) => ready.set(moduleUrl, code));
  }
  return p.then(() => {});
}

export function startModuleWorker(moduleUrl: string, workerData: unknown, opts: { bundle?: boolean } = {}): Worker {
  if (!moduleUrl.endsWith('.ts')) return new Worker(new URL(moduleUrl), { workerData });
  const bundled = opts.bundle ? ready.get(moduleUrl) ?? null : null;
  if (bundled) return new Worker(bundled, { eval: true, execArgv: [], workerData });
  const tsx = pathToFileURL(join(tsxRoot(moduleUrl), 'dist', 'esm', 'api', 'index.mjs')).href;
  const code = `import(${JSON.stringify(tsx)}).then((api) => { api.register(); return import(${JSON.stringify(moduleUrl)}); })`;
  return new Worker(code, { eval: true, execArgv: [], workerData });
}
