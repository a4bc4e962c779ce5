// One export of a Skeg character for every caller (the app's File menu and key, the element's
// `exportAnimation()`, the command line): the motion asked for sampled into a clip on a fresh
// character, then written as a skinned, animated .glb (with the rest body and its weights) or
// as BVH.

import type { CharacterDocument } from '../character.js';
import { exportSkeleton, keyframesClip, stillClip, walkClip, DEFAULT_FPS } from '../anim/clips.js';
import { Rig } from '../rig.js';
import { bvhText } from './bvh.js';
import type { ExportClip, ExportSkeleton } from './node-plan.js';
import { restBodyMesh } from './skinned-body.js';
import { skinnedGlb } from './skinned-gltf.js';

/** The motion of an export. */
export type ExportMotion =
  | { kind: 'walk'; steps: number; turnPerStep?: number; inPlace?: boolean }
  | { kind: 'keyframes'; keyframes: readonly Float32Array[]; secondsPerKeyframe?: number }
  /** One frame: the rest pose, or the pose given as bone rotations and the document root's position. */
  | { kind: 'pose'; pose?: { rotations: ArrayLike<number>; root: readonly [number, number, number] } }
  /** A clip already sampled on this character (a recording), its root the document's. */
  | { kind: 'clip'; clip: ExportClip };

/** An export's result, with what the caller may report. */
export interface CharacterExport {
  data: Uint8Array | string;
  skeleton: ExportSkeleton;
  clip: ExportClip;
  /** Vertices of the skinned body (0: none, or BVH). */
  vertices: number;
}

/** The clip of `motion` on a fresh character from `doc`. @throws Error with the clip maker's message */
export function exportClip(doc: CharacterDocument, motion: ExportMotion, fps = DEFAULT_FPS): { skeleton: ExportSkeleton; clip: ExportClip } {
  if (motion.kind === 'walk') return walkClip(doc, motion.steps, { fps, turnPerStep: motion.turnPerStep, inPlace: motion.inPlace });
  if (motion.kind === 'clip') {
    // The recording's skeleton: the rig alone (no body to build).
    const rig = Rig.fromJSON(doc.skeleton);
    try {
      return { skeleton: exportSkeleton(rig, doc.skeleton), clip: motion.clip };
    } finally {
      rig.dispose();
    }
  }
  if (motion.kind === 'keyframes') return keyframesClip(doc, motion.keyframes, { fps, ...(motion.secondsPerKeyframe === undefined ? {} : { secondsPerKeyframe: motion.secondsPerKeyframe }) });
  return stillClip(doc, motion.pose);
}

/** How to write an export. */
export interface ExportOptions {
  format?: 'glb' | 'bvh';
  fps?: number;
  generator?: string;
  /** A .glb in small integers (quantised mesh, int16 rotations; see compact-gltf.ts): about a third of the size. */
  compact?: boolean;
}

/**
 * `doc` with `motion` as a .glb (default) or BVH.
 * @throws Error with the message of the part at fault (the document, the motion, the body)
 */
export async function exportCharacter(doc: CharacterDocument, motion: ExportMotion, options: ExportOptions = {}): Promise<CharacterExport> {
  const { skeleton, clip } = exportClip(doc, motion, options.fps);
  if (options.format === 'bvh') return { data: bvhText(skeleton, clip), skeleton, clip, vertices: 0 };
  const mesh = restBodyMesh(doc) ?? undefined;
  const data = await skinnedGlb({ name: doc.name, skeleton, mesh, clips: [clip], generator: options.generator ?? 'Skeg', compact: options.compact === true });
  return { data, skeleton, clip, vertices: mesh ? mesh.positions.length / 3 : 0 };
}
