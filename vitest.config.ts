import { availableParallelism } from 'node:os';
import { defineConfig } from 'vitest/config';

export default defineConfig({
  test: {
    projects: [
      {
        test: {
          name: 'unit',
          include: ['tests/unit/**/*.test.ts'],
          environment: 'node',
          // Builds the WebAssembly kernels when they are missing or stale (one clear message if it cannot).
          globalSetup: ['tests/unit/setup.ts'],
          testTimeout: 60_000,
          // One file per core (vitest leaves one core free by default: on two cores, one file
          // at a time). Each file is one thread of work; the pool tests start their own workers.
          maxWorkers: availableParallelism(),
        },
      },
      {
        test: {
          name: 'e2e',
          include: ['tests/e2e/**/*.test.ts'],
          environment: 'node',
          globalSetup: ['tests/e2e/setup.ts'],
          testTimeout: 120_000,
          hookTimeout: 180_000,
          // One browser at a time: the machine has two cores.
          fileParallelism: false,
        },
      },
    ],
  },
});
