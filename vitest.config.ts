// Tests live in tests/, not under vite.config.ts's root (web/): unit tests load the real WASM
// build from bytes in Node; browser tests drive real headless Chromium against dist/.
import { defineConfig } from 'vitest/config';

export default defineConfig({
  test: {
    projects: [
      {
        test: {
          name: 'unit',
          root: '.',
          include: ['tests/unit/**/*.test.ts'],
          environment: 'node',
          testTimeout: 60_000,
          // Prints any opt-out (SKEG_NO_THREADS=1) at the top of the run.
          globalSetup: ['tests/support/run-banner.ts'],
          // The unit tests first (two workers), then the browser tests one file at a time: the
          // two projects would otherwise share the machine's two cores with Chromium's
          // SwiftShader, and the frame-paced browser tests would time out under the load.
          sequence: { groupOrder: 0 },
          setupFiles: ['tests/support/console-guard.ts'],
        },
      },
      {
        test: {
          name: 'browser',
          root: '.',
          include: ['tests/e2e/**/*.test.ts'],
          environment: 'node',
          testTimeout: 120_000,
          hookTimeout: 120_000,
          fileParallelism: false,
          sequence: { groupOrder: 1 },
          setupFiles: ['tests/support/console-guard.ts'],
        },
      },
    ],
  },
});
