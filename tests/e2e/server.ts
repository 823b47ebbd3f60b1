/**
 * A small static server for the built site: serves dist/ under a base path, optionally with
 * the cross-origin isolation headers (COOP/COEP), and answers 404 for unknown paths (unlike
 * `vite preview`, which would silently serve index.html).
 */
import { spawn } from 'node:child_process';
import { createServer, type Server } from 'node:http';
import { createServer as createNetServer } from 'node:net';
import { createReadStream, statSync } from 'node:fs';
import { extname, join, normalize, resolve } from 'node:path';
import type { AddressInfo } from 'node:net';
import { PROJECT_ROOT } from '../dataDir';

const TYPES: Record<string, string> = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.json': 'application/json', '.webmanifest': 'application/manifest+json',
  '.svg': 'image/svg+xml', '.png': 'image/png', '.wasm': 'application/wasm', '.xml': 'text/xml', '.txt': 'text/plain',
};

export interface StaticServer { url: string; close(): Promise<void>; requests: string[] }

export async function serveStatic(dir: string, opts: { base?: string; isolation?: boolean } = {}): Promise<StaticServer> {
  const root = resolve(dir);
  const base = opts.base ?? '/';
  const requests: string[] = [];
  const server: Server = createServer((req, res) => {
    const url = new URL(req.url ?? '/', 'http://localhost');
    requests.push(url.pathname);
    if (!url.pathname.startsWith(base)) { res.writeHead(404).end('not found'); return; }
    let rel = decodeURIComponent(url.pathname.slice(base.length));
    if (rel === '' || rel.endsWith('/')) rel += 'index.html';
    const file = normalize(join(root, rel));
    if (!file.startsWith(root)) { res.writeHead(403).end(); return; }
    let size: number;
    try {
      const st = statSync(file);
      if (!st.isFile()) throw new Error('not a file');
      size = st.size;
    } catch {
      res.writeHead(404).end('not found');
      return;
    }
    const headers: Record<string, string | number> = {
      'Content-Type': TYPES[extname(file)] ?? 'application/octet-stream',
      'Content-Length': size,
      'Cache-Control': 'no-cache',
    };
    if (opts.isolation) {
      headers['Cross-Origin-Opener-Policy'] = 'same-origin';
      headers['Cross-Origin-Embedder-Policy'] = 'require-corp';
    }
    res.writeHead(200, headers);
    createReadStream(file).pipe(res);
  });
  await new Promise<void>((ok) => server.listen(0, '127.0.0.1', ok));
  const { port } = server.address() as AddressInfo;
  return {
    url: `http://127.0.0.1:${port}${base}`,
    requests,
    close: () => new Promise<void>((ok) => { server.closeAllConnections(); server.close(() => ok()); }),
  };
}

/** A free TCP port on the loopback interface. */
async function freePort(): Promise<number> {
  const srv = createNetServer();
  await new Promise<void>((ok) => srv.listen(0, '127.0.0.1', ok));
  const { port } = srv.address() as AddressInfo;
  await new Promise<void>((ok) => srv.close(() => ok()));
  return port;
}

/**
 * `vite preview` of a built site (what `npm run preview` runs), in its own process on the
 * loopback interface. Unlike serveStatic it answers CORS requests with `Vary: Origin`, and
 * index.html for unknown paths.
 */
export async function servePreview(dist: string, timeoutMs = 60_000): Promise<{ url: string; close(): Promise<void> }> {
  const port = await freePort();
  const vite = join(PROJECT_ROOT, 'node_modules', 'vite', 'bin', 'vite.js');
  const child = spawn(process.execPath, [vite, 'preview', '--outDir', dist, '--host', '127.0.0.1', '--port', String(port), '--strictPort',
    // Another preview of the same project (a parallel run) is no reason to stop.
    '--bypass-lock'], {
    cwd: PROJECT_ROOT, stdio: ['ignore', 'pipe', 'pipe'],
  });
  let out = '';
  const url = `http://127.0.0.1:${port}/`;
  child.stdout.on('data', (b: Buffer) => { out += b.toString(); });
  child.stderr.on('data', (b: Buffer) => { out += b.toString(); });
  let exited: number | null | undefined;
  child.on('exit', (code) => { exited = code; });
  // Ready is when it answers, not when its log says so: the log may be coloured (FORCE_COLOR in
  // CI puts escape codes inside the URL it prints), and wording changes between vite versions.
  const deadline = Date.now() + timeoutMs;
  for (;;) {
    if (exited !== undefined) throw new Error(`vite preview exited (${exited}):\n${out}`);
    try {
      const res = await fetch(url, { signal: AbortSignal.timeout(2000) });
      await res.arrayBuffer();
      if (res.ok) break;
    } catch { /* not listening yet */ }
    if (Date.now() > deadline) { child.kill('SIGTERM'); throw new Error(`vite preview did not answer in ${timeoutMs} ms:\n${out}`); }
    await new Promise((ok) => setTimeout(ok, 100));
  }
  return {
    url,
    close: () => new Promise<void>((ok) => {
      if (child.exitCode !== null) { ok(); return; }
      child.once('exit', () => ok());
      child.kill('SIGTERM');
    }),
  };
}
