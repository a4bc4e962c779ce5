// What the viewer exports as an animated glTF (the app's File menu and G key, the element's
// `exportAnimation()`): an imported file with the current pose added as a clip; a Skeg
// character with its saved keyframes played by IK, else its walk, else the current pose.

import type { Character } from '../character.js';
import { exportCharacter, type ExportMotion } from '../io/character-export.js';
import { documentRoot } from '../anim/clips.js';
import { riggedGlb } from '../io/rigged-gltf.js';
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
  if (look instanceof SkinnedLook) {
    const bytes = await riggedGlb(look.imported.source, [look.poseClip('Skeg pose')], undefined, { compact: options.compact });
    return { bytes, note: `${look.imported.fileName} with the current pose as the clip 'Skeg pose'` };
  }
  const doc = character.document;
  let motion: ExportMotion;
  if (options.recording) {
    motion = { kind: 'clip', clip: options.recording };
  } else if ((options.keyframes?.length ?? 0) >= 2) {
    motion = { kind: 'keyframes', keyframes: options.keyframes!, ...(options.secondsPerKeyframe === undefined ? {} : { secondsPerKeyframe: options.secondsPerKeyframe }) };
  } else if (character.gait) {
    motion = { kind: 'walk', steps: options.steps ?? 8 };
  } else {
    const rig = character.rig;
    const root = documentRoot(rig, doc.skeleton);
    const p = rig.positions();
    motion = { kind: 'pose', pose: { rotations: Float32Array.from(rig.boneRotations()), root: [p[3 * root]!, p[3 * root + 1]!, p[3 * root + 2]!] } };
  }
  const result = await exportCharacter(doc, motion, { fps: options.fps, compact: options.compact });
  const what = motion.kind === 'clip' ? `the last ${(options.recording!.roots.length / 3 / options.recording!.fps).toFixed(1)} s` : motion.kind === 'keyframes' ? `${options.keyframes!.length} keyframes` : motion.kind === 'walk' ? `a walk of ${motion.steps} steps` : 'the current pose';
  return { bytes: result.data as Uint8Array, note: `${character.name}: ${what}, ${result.clip.roots.length / 3} frames, a skinned body of ${result.vertices} vertices${options.compact ? ', compact' : ''}` };
}
