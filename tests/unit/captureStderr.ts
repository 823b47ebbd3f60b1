/** Collects what the code under test writes to stderr (and keeps it off the test output). */
import { afterEach, beforeEach, vi } from 'vitest';

/** Installs the capture around every test of the file; the array is refilled per test. */
export function captureStderr(): string[] {
  const lines: string[] = [];
  beforeEach(() => {
    lines.length = 0;
    vi.spyOn(process.stderr, 'write').mockImplementation((chunk: string | Uint8Array) => {
      lines.push(String(chunk));
      return true;
    });
  });
  afterEach(() => vi.restoreAllMocks());
  return lines;
}
