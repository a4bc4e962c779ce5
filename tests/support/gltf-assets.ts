// The rigged glTF files made by others (tests/assets/, credits in its README), read as the app
// reads them (in Node, `loadRiggedGltf` leaves textures undecoded: there is no image decoder).
import { readFileSync } from 'node:fs';
import { loadRiggedGltf, type RiggedGltf, type RiggedGltfOptions } from '../../web/src/gltf/load.js';

export const ASSETS = new URL('../assets/', import.meta.url);

/** The bytes of asset `name` (a fresh ArrayBuffer). */
export function assetBytes(name: string): ArrayBuffer {
  const b = readFileSync(new URL(name, ASSETS));
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer;
}

/** `loadRiggedGltf` of `data` named `name`. */
export function loadGltfBytes(data: ArrayBuffer, name: string, options?: RiggedGltfOptions): Promise<RiggedGltf> {
  return loadRiggedGltf(data, name, options);
}

/** `loadRiggedGltf` of asset `name`. */
export function loadAsset(name: string, options?: RiggedGltfOptions): Promise<RiggedGltf> {
  return loadGltfBytes(assetBytes(name), name, options);
}
