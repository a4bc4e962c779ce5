// What the viewer exports as an animated glTF (the app's File menu and G key, the element's
// `exportAnimation()`): the recording when asked, else the saved keyframes played by IK, else
// the walk, else the current pose. A Skeg character leaves as a skinned body with that clip; an
// imported file leaves as itself (its own meshes, skins and clips kept) with the clip added on
// its joint nodes: the clip is sampled on a fresh character from the same document, as for a
// Skeg character, then written into the nodes (recordedNodeClip).

import type { Character } from '../character.js';
import { exportCharacter, exportClip, type ExportMotion } from '../io/character-export.js';
import { documentRoot } from '../anim/clips.js';
import { riggedGlb, type RiggedExportReport } from '../io/rigged-gltf.js';
import type { CharacterLook } from './character-look.js';
import type { ExportClip } from '../io/node-plan.js';
import { SkinnedLook } from './skinned-look.js';

/** Options of an animated export. */
export interface AnimationExportOptions {
  /** Keyframes (joint positions) to play; two or more make the clip. */
  keyframes?: readonly Float32Array[];
  secondsPerKeyframe?: number;
  /** The last seconds of what the character did (the viewer's recording) instead of keyframes or a walk. */
  recording?: ExportClip;
  /** Walk steps when there are no keyframes (default 8). */
  steps?: number;
  fps?: number;
  /** A compact .glb (quantised mesh, int16 rotations; see io/compact-gltf.ts); an imported file's added clips in int16. */
  compact?: boolean;
}

/** The .glb bytes and a line saying what they hold. @throws Error with the part's message */
export async function animationGlb(character: Character, look: CharacterLook, options: AnimationExportOptions = {}): Promise<{ bytes: Uint8Array; note: string }> {
  const motion = exportMotion(character, options);
  const what = motion.kind === 'clip' ? recorded(motion.clip) : motion.kind === 'keyframes' ? `${motion.keyframes.length} keyframes` : motion.kind === 'walk' ? `a walk of ${motion.steps} steps` : 'the current pose';
  if (look instanceof SkinnedLook) {
    const fileName = look.imported.fileName;
    if (motion.kind === 'pose') {
      const report = { rootedMeshes: 0, normalisedVertices: 0 } as RiggedExportReport;
      const bytes = await riggedGlb(look.imported.source, [look.poseClip('Skeg pose')], report, { compact: options.compact });
      if (report.omitted) return { bytes, note: `${fileName} at rest: nothing moved, so no clip was added` };
      return { bytes, note: `${fileName} with the current pose as the clip 'Skeg pose'` };
    }
    const { clip } = exportClip(character.document, motion, options.fps);
    const nodeClip = look.recordingClip(character, clip);
    const bytes = await riggedGlb(look.imported.source, [nodeClip], undefined, { compact: options.compact });
    return { bytes, note: `${fileName} with ${what} as the clip '${nodeClip.name}', ${clip.roots.length / 3} frames` };
  }
  const result = await exportCharacter(character.document, motion, { fps: options.fps, compact: options.compact });
  return { bytes: result.data as Uint8Array, note: `${character.name}: ${what}, ${result.clip.roots.length / 3} frames, a skinned body of ${result.vertices} vertices${options.compact ? ', compact' : ''}` };
}

/** The motion `options` ask of `character`: the recording, else two or more keyframes, else the walk, else the current pose. */
function exportMotion(character: Character, options: AnimationExportOptions): ExportMotion {
  if (options.recording) return { kind: 'clip', clip: options.recording };
  if ((options.keyframes?.length ?? 0) >= 2) {
    return { kind: 'keyframes', keyframes: options.keyframes!, ...(options.secondsPerKeyframe === undefined ? {} : { secondsPerKeyframe: options.secondsPerKeyframe }) };
  }
  if (character.gait) return { kind: 'walk', steps: options.steps ?? 8 };
  const rig = character.rig;
  const root = documentRoot(rig, character.document.skeleton);
  const p = rig.positions();
  return { kind: 'pose', pose: { rotations: Float32Array.from(rig.boneRotations()), root: [p[3 * root]!, p[3 * root + 1]!, p[3 * root + 2]!] } };
}

/** "the last 4.2 s" of a recording. */
function recorded(clip: ExportClip): string {
  return `the last ${(clip.roots.length / 3 / clip.fps).toFixed(1)} s`;
}
