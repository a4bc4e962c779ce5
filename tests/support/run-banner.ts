// Vitest global setup: says at the top of the run what it leaves out on purpose, so that an
// opt-out is never silent. Today: SKEG_NO_THREADS=1 (no threaded build; its tests skipped).
import { existsSync } from 'node:fs';

export default function setup(): void {
  if (process.env.SKEG_NO_THREADS !== '1') return;
  const built = existsSync(new URL('../../rust/pkg-threads/skeg_bg.wasm', import.meta.url));
  console.warn(
    `\n[skeg] SKEG_NO_THREADS=1: the threaded build's tests (tests/unit/threads.test.ts) are SKIPPED by request` +
      ` (rust/pkg-threads ${built ? 'exists but is not tested' : 'is not built'}). Unset it to run them; they need the pinned nightly (npm run setup).\n`,
  );
}
