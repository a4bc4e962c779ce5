// `skeg export` of a rigged .glb / .gltf made elsewhere: the file read in Node as the app reads
// it (three.js GLTFLoader), then the motion asked for added to the file itself as a clip (or
// written as BVH). Node has no image decoder: the loader leaves textures undecoded (the images
// are kept in the written file untouched).
// In Node it cannot fetch a .gltf's data: URIs either (its FileLoader needs the DOM's
// ProgressEvent), so a .gltf is packed into a .glb first (glTF-Transform), as the same glTF.

import { WebIO } from '@gltf-transform/core';
import type { CharacterDocument } from '../character.js';
import type { ExportMotion } from '../io/character-export.js';
import { exportImported, readImported, type ImportedExport } from '../gltf/imported-export.js';
import { isGlb } from '../io/rigged-gltf.js';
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
  const glb = isGlb(bytes) ? bytes : await packed(bytes, path);
  const data = glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer;
  const source = await readImported(data, path.replace(/^.*[\\/]/, ''));
  const motion = motionOf(source.document);
  try {
    return await exportImported(source, motion, { format: request.format, fps: request.fps, compact: request.compact });
  } catch (e) {
    throw new Error(`${path}: ${e instanceof Error ? e.message : String(e)}`);
  }
}

/** The .gltf text `bytes` as a .glb, its data: URIs embedded. @throws Error "path: fault" */
async function packed(bytes: Uint8Array, path: string): Promise<Uint8Array> {
  let json: unknown;
  try {
    json = JSON.parse(new TextDecoder().decode(bytes));
  } catch {
    throw new Error(`${path}: it is neither a .glb nor a .gltf (JSON) file`);
  }
  const external = ((json as { buffers?: { uri?: unknown }[] }).buffers ?? []).find((b) => typeof b.uri === 'string' && !b.uri.startsWith('data:'));
  if (external) throw new Error(`${path}: a buffer is in another file ('${String(external.uri)}'): embed it (a .glb, or data: URIs)`);
  const io = new WebIO();
  try {
    return await io.writeBinary(await io.readJSON({ json: json as never, resources: {} }));
  } catch (e) {
    throw new Error(`${path}: it cannot be read as glTF: ${e instanceof Error ? e.message : String(e)}`);
  }
}
