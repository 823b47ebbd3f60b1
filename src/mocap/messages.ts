/**
 * Messages between the page and the parse worker (workers/parse.worker.ts), one module for both
 * sides (docs/architecture.md §3). Every request carries an id (the page's WorkerClient sets
 * it); its replies carry the same id: progress while reading, then the clip, the skeleton or a
 * failure as file + line + problem (an InputError on the page).
 */
import type { ParsedClip } from './parsedClip';

export type ParseRequest =
  | { type: 'amc'; id: number; asf: File; amc: File }
  | { type: 'bvh'; id: number; file: File }
  | { type: 'asf'; id: number; file: File }
  | { type: 'synth'; id: number; name: string };

export type ParseReply =
  | { type: 'progress'; id: number; fraction: number; file: string }
  | { type: 'clip'; id: number; clip: ParsedClip }
  | { type: 'skeleton'; id: number; file: string; bones: number }
  | { type: 'error'; id: number; file: string; line: number; problem: string };
