/**
 * Browser worker hosting the similarity kernel (see src/similarity/host.ts). Started by
 * SimilarityPool; loads similarity.wasm, or similarity.shared.wasm when the page hands it a
 * shared WebAssembly.Memory (cross-origin isolated pages).
 */
import { serveSimilarity } from '../src/similarity/host';
import type { FromWorker, ToWorker } from '../src/similarity/messages';

const scope = self as unknown as DedicatedWorkerGlobalScope;

// Written literally so vite emits both files as assets (never inlined: vite.config.ts).
const OWN_URL = new URL('./wasm/build/similarity.wasm', import.meta.url);
const SHARED_URL = new URL('./wasm/build/similarity.shared.wasm', import.meta.url);

async function load(shared: boolean): Promise<WebAssembly.Module> {
  const url = shared ? SHARED_URL : OWN_URL;
  const res = await fetch(url);
  if (!res.ok) throw new Error(`similarity worker: ${url.pathname} answered ${res.status} (was \`npm run build:wasm\` run?)`);
  // Streaming compilation needs the application/wasm type, which some static hosts omit.
  if ((res.headers.get('content-type') ?? '').includes('application/wasm')) return WebAssembly.compileStreaming(res);
  return WebAssembly.compile(await res.arrayBuffer());
}

serveSimilarity(
  {
    post: (msg: FromWorker, transfer?: Transferable[]) => scope.postMessage(msg, transfer ?? []),
    listen: (handler) => scope.addEventListener('message', (e: MessageEvent<ToWorker>) => handler(e.data)),
  },
  load,
);
