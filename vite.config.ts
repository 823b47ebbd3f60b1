import { defineConfig } from 'vite';

// Cross-origin isolation lets the similarity workers share one WebAssembly.Memory
// (STACK.md: ~10× faster than transferables). The app also works without it.
const isolation = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

export default defineConfig({
  base: './',
  server: { headers: isolation },
  preview: { headers: isolation },
  worker: { format: 'es' },
  build: {
    target: 'es2022',
    chunkSizeWarningLimit: 12_000,
    // A small .wasm must stay a file, not a data: URL (STACK.md).
    assetsInlineLimit: (file: string) => (file.endsWith('.wasm') ? false : undefined),
  },
});
