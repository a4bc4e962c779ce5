// The rigged glTF files made by others (tests/assets/, credits in its README) and three.js
// GLTFLoader in Node: it reads `self.URL` for embedded images, whose decoding then fails
// without a DOM (logged by the loader, not thrown; muted here).
import { readFileSync } from 'node:fs';
import { vi } from 'vitest';
import { loadRiggedGltf, type RiggedGltf, type RiggedGltfOptions } from '../../web/src/gltf/load.js';

export const ASSETS = new URL('../assets/', import.meta.url);

/** The bytes of asset `name` (a fresh ArrayBuffer). */
export function assetBytes(name: string): ArrayBuffer {
  const b = readFileSync(new URL(name, ASSETS));
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer;
}

/** Runs `f` with GLTFLoader's Node needs met and its texture messages muted. */
export async function quietly<T>(f: () => Promise<T>): Promise<T> {
  (globalThis as { self?: unknown }).self ??= globalThis;
  const quiet = vi.spyOn(console, 'error').mockImplementation(() => {});
  try {
    return await f();
  } finally {
    quiet.mockRestore();
  }
}

/** `loadRiggedGltf` of `data` named `name`. */
export function loadGltfBytes(data: ArrayBuffer, name: string, options?: RiggedGltfOptions): Promise<RiggedGltf> {
  return quietly(() => loadRiggedGltf(data, name, options));
}

/** `loadRiggedGltf` of asset `name`. */
export function loadAsset(name: string, options?: RiggedGltfOptions): Promise<RiggedGltf> {
  return loadGltfBytes(assetBytes(name), name, options);
}
