// Public entry of the Skeg library. It only re-exports; nothing inside web/src imports it.

export { init, initFromBytes, isReady, version, wasmMemory, type WasmSource } from './wasm.js';
export { Swing } from './swing.js';
export { DynamicMesh, DynamicLines } from './render/dynamic-buffers.js';
