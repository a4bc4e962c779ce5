// Entry of the single-file embed: the WASM module is inlined (base64) and instantiated from
// bytes, so no second file and no fetch (a strict connect-src is fine too).
// Provided by vite.lib.config.ts (library build only).
import wasmBase64 from 'virtual:skeg-wasm-base64';
import { initFromBytes } from './wasm.js';
import { defineSkegViewer } from './element.js';

function bytesOf(base64: string): Uint8Array {
  const binary = atob(base64);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

initFromBytes(bytesOf(wasmBase64));
defineSkegViewer();

export { SkegViewerElement, defineSkegViewer, type SkegReadyDetail, type SkegStepDetail, type SkegDragDetail, type SkegDragEdgeDetail, type SkegErrorDetail, type SkegViewerEventMap, type ReflectedProperties } from './element.js';
