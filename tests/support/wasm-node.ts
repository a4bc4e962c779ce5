// Loads the real release WASM build (rust/pkg, made by `npm run build:wasm`) from its bytes,
// the way Node users of the library do. Shared by the unit tests and the benchmarks.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { initFromBytes } from '../../web/src/wasm.js';

export const WASM_PATH = fileURLToPath(new URL('../../rust/pkg/skeg_bg.wasm', import.meta.url));

/** Instantiates the module once per process (later calls are no-ops). */
export function loadSkeg(): void {
  initFromBytes(readFileSync(WASM_PATH));
}
