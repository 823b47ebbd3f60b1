/**
 * The worker side of the similarity pool, independent of the worker API: the browser worker
 * (workers/similarity.worker.ts) and Node's worker_threads (kernelNode.ts) both plug in a port
 * and a way to get the compiled .wasm.
 *
 * A part is computed in chunks of rows; between chunks the host yields to the event loop so a
 * 'cancel' (or a newer request queued behind) is seen within one chunk (~2 ms). With a shared
 * memory the chunks are claimed from a counter that all workers of a pass share
 * (docs/similarity-kernel.md §5).
 */
import { chunkRowsFor, instantiateFromModule, warmUpModule, type PreparedTile, type SimilarityKernel } from './kernel';
import type { HostPort } from '../lib/workerClient';
import type { FromWorker, ToWorker } from './messages';

/** Compiles similarity.shared.wasm (shared = true) or similarity.wasm. */
export type ModuleLoader = (shared: boolean) => Promise<WebAssembly.Module>;

/** How often progress is reported, at most. */
const PROGRESS_MS = 30;

function defaultYield(): Promise<void> {
  const g = globalThis as { setImmediate?: (f: () => void) => void };
  if (typeof g.setImmediate === 'function') return new Promise((r) => g.setImmediate!(r));
  // setTimeout(0) is clamped to 4 ms when nested; a message round trip is not.
  return new Promise((r) => {
    const ch = new MessageChannel();
    ch.port1.onmessage = () => { ch.port1.close(); r(); };
    ch.port2.postMessage(0);
  });
}

/**
 * Rows to claim when `left` rows of a pass remain for `claimers` workers: a share of what is
 * left (guided self-scheduling: large bands first, few claims), down to `minRows`, so that the
 * workers finish within one small band of each other.
 */
export function claimSize(left: number, claimers: number, minRows: number): number {
  if (left <= 0) return 0;
  return Math.min(left, Math.max(minRows, Math.ceil(left / (2 * claimers))));
}

export function serveSimilarity(port: HostPort<ToWorker, FromWorker>, load: ModuleLoader, yieldToEvents: () => Promise<void> = defaultYield): void {
  let kernel: SimilarityKernel | null = null;
  const cancelled = new Set<number>();
  // Everything but 'cancel' runs in arrival order, one at a time.
  let queue: Promise<void> = Promise.resolve();
  const enqueue = (id: number, f: () => Promise<void> | void) => {
    queue = queue.then(f).catch((e: unknown) => {
      port.post({ type: 'error', id, message: e instanceof Error ? e.message : String(e) });
    });
  };

  const init = async (id: number, memory?: WebAssembly.Memory) => {
    const module = await load(memory !== undefined);
    kernel = instantiateFromModule(module, memory);
    port.post({ type: 'ready', id, heapBase: kernel.heapBase, shared: kernel.shared });
    // While the page or the command line prepares Ψ, a fresh worker has nothing to do: the
    // module's optimised code is then ready for the first request (which waits in the queue
    // for this). Only a head start: a failure here would be one no request asked for.
    try {
      warmUpModule(module);
    } catch {
      // the first request compiles what it runs
    }
  };

  const setState = (msg: Extract<ToWorker, { type: 'state' }>) => {
    if (!kernel) throw new Error('similarity worker: state before init');
    if (kernel.shared) {
      if (msg.psiPtr === undefined) throw new Error('similarity worker: shared memory state without psiPtr');
      kernel.attachState(msg.psiPtr, msg.nFrames, msg.twin, msg.weights);
    } else {
      if (!msg.psi) throw new Error('similarity worker: state without psi');
      kernel.setState({ psi: msg.psi, twin: msg.twin, weights: msg.weights });
    }
  };

  const tile = async (msg: Extract<ToWorker, { type: 'tile' }>) => {
    const { id, r0, r1 } = msg;
    // Ids only grow: a cancel for an older part can no longer matter.
    for (const c of cancelled) if (c < id) cancelled.delete(c);
    if (cancelled.delete(id)) { port.post({ type: 'cancelled', id }); return; }
    const k = kernel;
    if (!k) throw new Error('similarity worker: tile before init');
    let p: PreparedTile;
    if (k.shared) {
      if (!msg.out) throw new Error('similarity worker: shared memory tile without output pointers');
      p = k.prepare(msg.req, msg.out.scratch);
    } else {
      p = k.prepare(msg.req);
    }
    const cols = p.cols;
    const n = r1 - r0;
    const reuse = (msg.reuse ?? []).filter((b) => b.byteLength >= n * cols * 4);
    const band = (): Float32Array => {
      const b = reuse.pop();
      return b ? new Float32Array(b, 0, n * cols) : new Float32Array(n * cols);
    };
    const D = k.shared ? null : band();
    const Dstar = k.shared ? null : band();
    const chunk = chunkRowsFor(cols);
    // Shared memory: the part is rows [r0, r1) of the pass and out.d its first row; with a
    // claim counter the workers of the pass take bands of rows from it in turn.
    const claims = msg.out?.claim !== undefined ? new Int32Array(k.memory.buffer, msg.out.claim, 1) : null;
    const claimers = Math.max(1, msg.out?.claimers ?? 1);
    const minRows = Math.max(1, msg.out?.claimRows ?? chunk);
    let taken = false;
    const take = (): [number, number] | null => {
      if (!claims) {
        if (taken) return null;
        taken = true;
        return [r0, r1];
      }
      for (;;) {
        const got = Atomics.load(claims, 0);
        const band = claimSize(r1 - r0 - got, claimers, minRows);
        if (band === 0) return null;
        if (Atomics.compareExchange(claims, 0, got, got + band) === got) return [r0 + got, r0 + got + band];
      }
    };
    let done = 0;
    let lastReport = performance.now();
    for (let band = take(); band; band = take()) {
      const [b0, b1] = band;
      for (let r = b0; r < b1; r += chunk) {
        const e = Math.min(b1, r + chunk);
        if (msg.out) {
          k.computeRows(p, r, e, msg.out.d + (r - r0) * cols * 4, msg.out.s + (r - r0) * cols * 4, cols);
          if (msg.mirror) {
            // Part rows start at out.d; the square matrix starts r0 rows earlier.
            k.mirrorRows(msg.out.d - r0 * cols * 4, cols, r, e);
            k.mirrorRows(msg.out.s - r0 * cols * 4, cols, r, e);
          }
        } else k.computeRowsInto(p, r, e, D!, Dstar, (r - r0) * cols);
        done += e - r;
        if (e < r1) {
          await yieldToEvents();
          if (cancelled.delete(id)) { port.post({ type: 'cancelled', id }); return; }
          const now = performance.now();
          if (now - lastReport >= PROGRESS_MS) {
            lastReport = now;
            port.post({ type: 'progress', id, rows: done });
          }
        }
      }
    }
    cancelled.delete(id);
    if (D && Dstar) port.post({ type: 'result', id, r0, r1, rows: done, D, Dstar }, [D.buffer, Dstar.buffer]);
    else port.post({ type: 'result', id, r0, r1, rows: done });
  };

  port.listen((msg) => {
    switch (msg.type) {
      case 'init': enqueue(msg.id, () => init(msg.id, msg.memory)); break;
      case 'state': enqueue(-1, () => setState(msg)); break;
      case 'tile': enqueue(msg.id, () => tile(msg)); break;
      case 'cancel': cancelled.add(msg.id); break;
      default: port.post({ type: 'error', id: -1, message: `similarity worker: unknown message ${JSON.stringify((msg as { type?: unknown }).type)}` });
    }
  });
}
