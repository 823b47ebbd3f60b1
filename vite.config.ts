import { defineConfig, type Plugin } from 'vite';
import { createHash } from 'node:crypto';
import { readdirSync, readFileSync, statSync, writeFileSync, existsSync } from 'node:fs';
import { join, relative, resolve, sep } from 'node:path';

// Cross-origin isolation lets the similarity workers share one WebAssembly.Memory
// (docs/similarity-kernel.md §5: about 5× faster than transferring arrays). The app also works without it.
const isolation = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

/** Files larger than this are cached when first used rather than at install (opencv.js). */
const PRECACHE_MAX_BYTES = 2 * 1024 * 1024;

/**
 * Writes the list of built files (and a version hashed from their contents) into dist/sw.js,
 * so the service worker caches exactly this build and a new build replaces it.
 */
function precacheManifest(): Plugin {
  let outDir = 'dist';
  return {
    name: 'pp-precache',
    apply: 'build',
    configResolved(config) {
      outDir = resolve(config.root, config.build.outDir);
    },
    closeBundle() {
      const sw = join(outDir, 'sw.js');
      if (!existsSync(sw)) return;
      const files: string[] = [];
      const hash = createHash('sha256');
      const walk = (dir: string) => {
        for (const name of readdirSync(dir).sort()) {
          const path = join(dir, name);
          const st = statSync(path);
          if (st.isDirectory()) { walk(path); continue; }
          const rel = relative(outDir, path).split(sep).join('/');
          if (rel === 'sw.js' || rel.endsWith('.map') || st.size > PRECACHE_MAX_BYTES) continue;
          files.push(rel);
          if (rel === 'index.html') files.push('./');
          hash.update(rel).update(readFileSync(path));
        }
      };
      walk(outDir);
      const manifest = { version: hash.digest('hex').slice(0, 12), files };
      const text = readFileSync(sw, 'utf8').replace('self.__PRECACHE__', JSON.stringify(manifest));
      writeFileSync(sw, text);
    },
  };
}

/** Where the page finds the frontal-face cascade, relative to the site's root (docs/gestures.md §2). */
const FACE_CASCADE = 'haarcascade_frontalface_default.xml';

/**
 * The face cascade ships with the `opencv.js` package, not with the repository: served from
 * node_modules in development and copied into the site at build time.
 */
function faceCascade(): Plugin {
  const source = () => readFileSync(resolve('node_modules/opencv.js/tests', FACE_CASCADE));
  return {
    name: 'pp-face-cascade',
    configureServer(server) {
      server.middlewares.use((req, res, next) => {
        if (!req.url || !req.url.split('?')[0]!.endsWith(`/${FACE_CASCADE}`)) return next();
        res.setHeader('Content-Type', 'application/xml');
        res.end(source());
      });
    },
    generateBundle() {
      this.emitFile({ type: 'asset', fileName: FACE_CASCADE, source: source() });
    },
  };
}

export default defineConfig({
  base: './',
  server: { headers: isolation },
  preview: { headers: isolation },
  worker: { format: 'es' },
  plugins: [faceCascade(), precacheManifest()],
  build: {
    target: 'es2022',
    chunkSizeWarningLimit: 12_000,
    // A small .wasm must stay a file, not a data: URL: the workers fetch it and compile it
    // streaming, which needs a response with the application/wasm type.
    assetsInlineLimit: (file: string) => (file.endsWith('.wasm') ? false : undefined),
  },
});
