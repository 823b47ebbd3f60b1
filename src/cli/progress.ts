/**
 * Progress of a corpus run on stderr: a bar redrawn in place on a terminal, one plain line per
 * finished trial otherwise (logs of batch schedulers, CI).
 */

export interface ProgressSink {
  isTTY?: boolean;
  columns?: number;
  write(s: string): unknown;
}

export interface ProgressBar {
  /** One trial finished: ok, or the error's message. */
  tick(trial: string, ms: number, error?: string): void;
  /** Ends the bar's line. */
  finish(): void;
}

function clock(s: number): string {
  const m = Math.floor(s / 60);
  return `${m}:${String(Math.floor(s % 60)).padStart(2, '0')}`;
}

export function createProgress(total: number, sink: ProgressSink, now: () => number = () => performance.now()): ProgressBar {
  const t0 = now();
  let done = 0;
  let errors = 0;
  const tty = sink.isTTY === true;
  return {
    tick(trial, ms, error) {
      done++;
      if (error !== undefined) errors++;
      if (!tty) {
        sink.write(`[${done}/${total}] ${trial} ${error === undefined ? `ok ${(ms / 1000).toFixed(2)} s` : `error: ${error}`}\n`);
        return;
      }
      const elapsed = (now() - t0) / 1000;
      const eta = done > 0 ? (elapsed / done) * (total - done) : 0;
      const tail = ` ${done}/${total} ${errors ? `${errors} error${errors > 1 ? 's' : ''} ` : ''}eta ${clock(eta)} ${trial}`;
      const width = Math.max(10, Math.min(40, (sink.columns ?? 80) - tail.length - 3));
      const filled = total > 0 ? Math.round((width * done) / total) : width;
      sink.write(`\r\x1b[K[${'#'.repeat(filled)}${'.'.repeat(width - filled)}]${tail}`);
    },
    finish() {
      if (tty && done > 0) sink.write('\n');
    },
  };
}
