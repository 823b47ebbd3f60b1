/**
 * Where the shared real data lives: env PP_DATA_DIR, else ../shared/data from the project
 * root. Tests that need it use `describeData`, which skips with a clear message when absent.
 */
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe } from 'vitest';

export const PROJECT_ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
export const DATA_DIR = process.env.PP_DATA_DIR ? resolve(process.env.PP_DATA_DIR) : join(PROJECT_ROOT, '..', 'shared', 'data');
export const HAS_DATA = existsSync(join(DATA_DIR, 'cmu', 'amc'));

if (!HAS_DATA) {
  console.warn(`[tests] real data not found at ${DATA_DIR} (set PP_DATA_DIR): tests on CMU files are skipped`);
}

export function dataPath(...parts: string[]): string {
  return join(DATA_DIR, ...parts);
}

export function readData(...parts: string[]): string {
  return readFileSync(dataPath(...parts), 'utf8');
}

/** describe() that skips, saying why, when the shared data folder is absent. */
export const describeData: typeof describe = (HAS_DATA ? describe : describe.skip) as typeof describe;

/**
 * Files in a data folder ending with `ext`; empty when the data is absent (describe.skip still
 * runs its body to collect tests, so listings must not throw).
 */
export function listData(ext: string, ...parts: string[]): string[] {
  if (!HAS_DATA) return [];
  return readdirSync(dataPath(...parts)).filter((f) => f.endsWith(ext)).sort();
}
