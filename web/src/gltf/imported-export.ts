// One export of an imported rigged glTF with no viewer (the command line): the file read as the
// app reads it, its character document, the motion asked for sampled on a fresh character from
// that document (as for a Skeg character: the walk, keyframes, the rest pose), then written back
// into the file itself as a clip of its joint nodes, or as BVH.

import { exportClip, type CharacterExport, type ExportMotion } from '../io/character-export.js';
import { bvhText } from '../io/bvh.js';
import { riggedGlb } from '../io/rigged-gltf.js';
import { importedCharacter, type ImportedDocument } from './imported-character.js';
import { loadRiggedGltf, type RiggedGltf } from './load.js';
import { recordedNodeClip } from './recorded-clip.js';
import { SkinPoser } from './skin-pose.js';

/** The height the app shows an imported character at (viewer/imported-file.ts), metres: the walk's sizes and a BVH's units. */
const DISPLAY_HEIGHT = 1.2;

/** An imported file read for export: what was loaded and its character document. */
export interface ImportedSource {
  imported: RiggedGltf;
  document: ImportedDocument;
}

/** An imported file's export, with the file's own clips kept (their names). */
export type ImportedExport = CharacterExport & { ownClips: string[] };

/**
 * `data` (the bytes of the .glb or .gltf `fileName`) read as the app reads it.
 *
 * # Errors
 * The import's `ImportError` ("file: fault") for a file that cannot be read or has no skin.
 */
export async function readImported(data: ArrayBuffer, fileName: string): Promise<ImportedSource> {
  const imported = await loadRiggedGltf(data, fileName, { fitHeight: DISPLAY_HEIGHT });
  return { imported, document: importedCharacter(imported).document };
}

/**
 * The file of `source` with `motion` added as a clip (default), or that motion as BVH (at the
 * app's display size).
 *
 * # Errors
 * Throws the clip maker's message for a motion it cannot make (no walk in its joint names,
 * keyframes of another skeleton).
 */
export async function exportImported(source: ImportedSource, motion: ExportMotion, options: { format?: 'glb' | 'bvh'; fps?: number; compact?: boolean } = {}): Promise<ImportedExport> {
  const { imported, document } = source;
  const { skeleton, clip } = exportClip(document, motion, options.fps);
  const ownClips = imported.gltf.animations.map((a) => a.name);
  if (options.format === 'bvh') return { data: bvhText(skeleton, clip), skeleton, clip, vertices: 0, ownClips };
  const nodeClip = recordedNodeClip(new SkinPoser(imported.rig), document.skeleton, clip);
  return { data: await riggedGlb(imported.source, [nodeClip], undefined, { compact: options.compact }), skeleton, clip, vertices: 0, ownClips };
}
