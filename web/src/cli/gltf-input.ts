// `skeg export` of a rigged .glb / .gltf made elsewhere: the file read in Node as the app reads
// it (three.js GLTFLoader), then the motion asked for added to the file itself as a clip (or
// written as BVH), through the app's own reader (web/src/gltf/load.ts): the same checks, the
// same messages. Node has no image decoder: the loader leaves textures undecoded (the images
// are kept in the written file untouched).

import type { CharacterDocument } from '../character.js';
import type { ExportMotion } from '../io/character-export.js';
import { exportImported, readImported, type ImportedExport } from '../gltf/imported-export.js';
import type { ExportRequest } from './args.js';

/** Whether the character file named is a glTF (by its extension). */
export function isGltfInput(path: string): boolean {
  return /\.(glb|gltf)$/i.test(path);
}

/**
 * The export `request` asks for of the glTF at `request.character` (bytes from `readBytes`);
 * `motionOf` makes the motion from its character document.
 *
 * # Errors
 * Throws "path: fault" for a file that cannot be read or imported, or a motion it cannot make.
 */
export async function exportGltfInput(request: ExportRequest, readBytes: (path: string) => Uint8Array, motionOf: (doc: CharacterDocument) => ExportMotion): Promise<ImportedExport> {
  const path = request.character;
  let bytes: Uint8Array;
  try {
    bytes = readBytes(path);
  } catch (e) {
    throw new Error(`${path}: cannot read it: ${e instanceof Error ? e.message : String(e)}`);
  }
  // The app's reader (a .gltf packed into a .glb there), its messages naming the file as given.
  const data = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
  const source = await readImported(data, path);
  const motion = motionOf(source.document);
  try {
    return await exportImported(source, motion, { format: request.format, fps: request.fps, compact: request.compact });
  } catch (e) {
    throw new Error(`${path}: ${e instanceof Error ? e.message : String(e)}`);
  }
}
