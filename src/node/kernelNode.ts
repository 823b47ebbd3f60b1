/**
 * Node side of the similarity kernel (CLI, tests, bench): the same .wasm the browser loads,
 * read from workers/wasm/build next to this module's source tree. Node only (src/node).
 */
import { existsSync, readFileSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { fileURLToPath } from 'node:url';
import { isMainThread, parentPort, Worker, workerData } from 'node:worker_threads';
import type { WorkerLike } from '../lib/workerClient';
import { serveSimilarity } from '../similarity/host';
import { instantiateFromModule, type KernelState, type SimilarityKernel } from '../similarity/kernel';
import { SimilarityPool } from '../similarity/pool';
import { tileShape, type TileRequest } from '../similarity/tile';
import { prepareModuleWorker, startModuleWorker } from './moduleWorker';

const WASM_DIR = new URL('../../workers/wasm/build/', import.meta.url);

const modules = new Map<string, WebAssembly.Module>();

/** Compiles (once per process) workers/wasm/build/<name>.wasm. */
export function similarityModuleNode(shared = false): WebAssembly.Module {
  const name = shared ? 'similarity.shared.wasm' : 'similarity.wasm';
  let m = modules.get(name);
  if (!m) {
    const path = fileURLToPath(new URL(name, WASM_DIR));
    if (!existsSync(path)) throw new Error(`${path} is missing: run \`npm run build:wasm\` (it compiles workers/wasm/*.ts)`);
    m = new WebAssembly.Module(readFileSync(path));
    modules.set(name, m);
  }
  return m;
}

/** A fresh kernel instance with its own memory. */
export async function loadSimilarityKernelNode(): Promise<SimilarityKernel> {
  return loadSimilarityKernelNodeSync();
}

export function loadSimilarityKernelNodeSync(): SimilarityKernel {
  return instantiateFromModule(similarityModuleNode(false));
}

let shared: SimilarityKernel | null = null;

/**
 * D and D* of a tile (default: all N × N pairs) for a body state, computed by the WASM kernel
 * in row chunks. Returns row-major Float32Arrays of tileShape(tile).
 */
export function distanceMatrices(
  state: Pick<KernelState, 'psi' | 'twin' | 'weights'>,
  tile?: TileRequest,
): { D: Float32Array; Dstar: Float32Array; rows: number; cols: number } {
  const J = state.weights.length;
  const n = state.psi.length / (J * 4);
  const req = tile ?? { i0: 0, i1: n, j0: 0, j1: n };
  const { rows, cols } = tileShape(req);
  const k = (shared ??= loadSimilarityKernelNodeSync());
  k.setState({ psi: state.psi, twin: state.twin, weights: state.weights });
  const D = new Float32Array(rows * cols);
  const Dstar = new Float32Array(rows * cols);
  k.tile(req, D, Dstar);
  return { D, Dstar, rows, cols };
}

/**
 * A SimilarityPool on Node worker_threads, running the same host and .wasm as the browser
 * workers (for the bench and tests). `shared` defaults to true: Node always has
 * SharedArrayBuffer.
 */
export async function createSimilarityPoolNode(opts: { workers?: number; shared?: boolean; sharedWindowBytes?: number; memory?: WebAssembly.Memory; bandCells?: number } = {}): Promise<SimilarityPool> {
  const workers = opts.workers ?? Math.max(1, availableParallelism());
  await prepareModuleWorker(import.meta.url);
  return SimilarityPool.create({
    workers,
    shared: opts.shared ?? true,
    sharedWindowBytes: opts.sharedWindowBytes,
    bandCells: opts.bandCells,
    memory: opts.memory,
    createWorker: () => nodeWorker(),
  });
}

// Plain JavaScript, so the thread starts in tens of milliseconds (no TypeScript loader). It
// looks at the stop word every 64 pages (256 KiB).
const PREFAULT_CODE = `
const { parentPort, workerData } = require('node:worker_threads');
const words = new Int32Array(workerData.memory.buffer);
const stop = new Int32Array(workerData.stop);
for (let at = workerData.from; at < workerData.to; at += 4096) {
  if ((at & 0x3ffff) === 0 && Atomics.load(stop, 0) !== 0) break;
  Atomics.add(words, at >> 2, 0);
}
parentPort.postMessage('done');
`;

/**
 * Grows a shared memory to `bytes` and writes each new 4 KiB page once (an atomic add of 0)
 * on a separate thread, so the operating system maps the pages while the caller does
 * something else (parsing a file): a first touch costs about 3 ms per MB on some virtual
 * machines, more than the kernel needs to fill the page. Resolves when they are mapped, or
 * soon after `signal` aborts (the pages not reached then fault in when first written).
 */
export function prefaultMemory(memory: WebAssembly.Memory, bytes: number, signal?: AbortSignal): Promise<void> {
  const from = memory.buffer.byteLength;
  const pages = Math.ceil((bytes - from) / PAGE_BYTES);
  if (!(pages > 0) || signal?.aborted) return Promise.resolve();
  memory.grow(pages);
  const stop = new SharedArrayBuffer(4);
  const w = new Worker(PREFAULT_CODE, { eval: true, workerData: { memory, from, to: memory.buffer.byteLength, stop } });
  signal?.addEventListener('abort', () => Atomics.store(new Int32Array(stop), 0, 1), { once: true });
  return new Promise<void>((resolve) => {
    const done = () => { resolve(); void w.terminate(); };
    w.once('message', done);
    w.once('error', done); // only a missed head start: the pages fault in later
  });
}

const PAGE_BYTES = 65536;

const HOST_ROLE = 'similarity-host';

function nodeWorker(): WorkerLike {
  // The worker runs this very module (see the end of this file).
  const w = startModuleWorker(import.meta.url, { role: HOST_ROLE }, { bundle: true });
  return {
    postMessage: (m, transfer) => w.postMessage(m, transfer as never),
    addEventListener: (type, listener) => {
      if (type === 'message') w.on('message', (data) => listener({ data }));
      else if (type === 'error') w.on('error', (error) => listener({ error, message: error instanceof Error ? error.message : String(error) }));
      else w.on('messageerror', (error) => listener({ error }));
    },
    terminate: () => { void w.terminate(); },
  };
}

if (!isMainThread && (workerData as { role?: string } | null)?.role === HOST_ROLE && parentPort) {
  const port = parentPort;
  serveSimilarity(
    {
      post: (msg, transfer) => port.postMessage(msg, (transfer ?? []) as never),
      listen: (handler) => port.on('message', handler),
    },
    async (shared) => similarityModuleNode(shared),
  );
}
