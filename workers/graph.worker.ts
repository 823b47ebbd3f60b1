/**
 * Runs analyzeMotion off the page: hosts src/graph/host.ts (the messages are in
 * src/graph/messages.ts; the page's side is src/app/graphJob.ts).
 */
import { serveGraph } from '../src/graph/host';
import type { GraphReply, GraphRequest } from '../src/graph/messages';

declare const self: DedicatedWorkerGlobalScope;

serveGraph({
  post: (m: GraphReply, transfer?: Transferable[]) => self.postMessage(m, transfer ?? []),
  listen: (handler) => self.addEventListener('message', (ev: MessageEvent<GraphRequest>) => handler(ev.data)),
});
