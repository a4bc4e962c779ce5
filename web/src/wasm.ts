// The one WASM module of the library: a memoised init (browser: fetch; Node: bytes), and views
// over WASM memory that are rebuilt only when `memory.buffer` changes (it detaches when the
// memory grows) or when the Rust side moved or resized the buffer.

import initBindings, { initSync, skegStart, skegVersion, type InitOutput } from '../../rust/pkg/skeg.js';
import { guardTraps } from './wasm-traps.js';

/** What `init` accepts: the module's bytes, a compiled module, or where to fetch it. */
export type WasmSource = BufferSource | WebAssembly.Module | string | URL | Response | Promise<Response>;

let output: InitOutput | null = null;
let pending: Promise<InitOutput> | null = null;

function started(out: InitOutput): InitOutput {
  output = out;
  skegStart();
  guardTraps(); // a Rust panic reaches callers as an Error that names the call (wasm-traps.ts)
  return out;
}

function isSyncSource(source: WasmSource): source is BufferSource | WebAssembly.Module {
  return source instanceof WebAssembly.Module || source instanceof ArrayBuffer || ArrayBuffer.isView(source);
}

/**
 * Loads the WASM module once; later calls return the same promise.
 *
 * With no argument the browser fetches `skeg_bg.wasm` beside the bundled script. In Node, pass
 * the file's bytes (`readFileSync(...)`) or a compiled `WebAssembly.Module`.
 */
export function init(source?: WasmSource): Promise<void> {
  if (output) return Promise.resolve();
  if (!pending) {
    if (source !== undefined && isSyncSource(source)) {
      try {
        pending = Promise.resolve(started(initSync({ module: source })));
      } catch (e) {
        pending = Promise.reject(e);
      }
    } else {
      pending = initBindings(source === undefined ? undefined : { module_or_path: source }).then(started);
    }
    pending.catch(() => {
      pending = null; // a failed load may be retried with another source
    });
  }
  return pending.then(() => undefined);
}

/** Synchronous init from bytes or a compiled module (Node, workers). */
export function initFromBytes(source: BufferSource | WebAssembly.Module): void {
  if (!output) started(initSync({ module: source }));
}

/** True once `init` has completed. */
export function isReady(): boolean {
  return output !== null;
}

/** The instance's exports, for the wrappers in this folder; throws a clear error before init. */
export function wasmExports(): InitOutput {
  if (!output) throw new Error('Skeg WASM is not loaded yet: await init() first');
  return output;
}

/** The WASM linear memory (its buffer is replaced whenever it grows). */
export function wasmMemory(): WebAssembly.Memory {
  return wasmExports().memory;
}

/** The version of the Rust crate inside the loaded module. */
export function version(): string {
  wasmExports();
  return skegVersion();
}

type TypedArrayCtor<T> = { new (buffer: ArrayBufferLike, byteOffset: number, length: number): T };

/**
 * A typed-array view over a buffer owned by a WASM object, found by pointer + length.
 *
 * `get()` returns the cached view while the memory buffer, pointer and length are unchanged,
 * and rebuilds it otherwise (after memory growth, or if the Rust side reallocated). It never
 * copies: the data must be read (or copied out) before the next call into WASM that could
 * grow memory.
 */
export class WasmView<T extends Float32Array | Float64Array | Uint32Array> {
  private view: T | null = null;
  private buffer: ArrayBufferLike | null = null;
  private ptr = -1;
  private len = -1;
  /** How many times the view was (re)built; tests use it to prove views are reused. */
  rebuilds = 0;

  constructor(
    private readonly ctor: TypedArrayCtor<T>,
    private readonly ptrOf: () => number,
    private readonly lenOf: () => number,
  ) {}

  get(): T {
    const buffer = wasmMemory().buffer;
    const ptr = this.ptrOf();
    const len = this.lenOf();
    if (this.view === null || buffer !== this.buffer || ptr !== this.ptr || len !== this.len) {
      this.view = new this.ctor(buffer, ptr, len);
      this.buffer = buffer;
      this.ptr = ptr;
      this.len = len;
      this.rebuilds++;
    }
    return this.view;
  }
}

/** A Float32Array view over WASM memory (see {@link WasmView}). */
export function f32View(ptrOf: () => number, lenOf: () => number): WasmView<Float32Array> {
  return new WasmView(Float32Array, ptrOf, lenOf);
}

/** A Float64Array view over WASM memory (see {@link WasmView}). */
export function f64View(ptrOf: () => number, lenOf: () => number): WasmView<Float64Array> {
  return new WasmView(Float64Array, ptrOf, lenOf);
}

/** A Uint32Array view over WASM memory (see {@link WasmView}). */
export function u32View(ptrOf: () => number, lenOf: () => number): WasmView<Uint32Array> {
  return new WasmView(Uint32Array, ptrOf, lenOf);
}
