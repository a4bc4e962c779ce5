// The viewer's recording (bone rotations and the root joint's position per frame, as
// PoseRecorder keeps them) as a clip of an imported file's joint nodes: each frame poses a
// scratch rig built from the character's skeleton, SkinPoser writes that pose into the nodes and
// `capture` reads their local transforms back. The nodes are put back as they were after, so
// the displayed pose (posed by Skeg or by a playing clip) does not change.

import { documentRoot } from '../anim/clips.js';
import type { ExportClip } from '../io/node-plan.js';
import type { NodeClip } from '../io/rigged-gltf.js';
import { Rig, type SkeletonDocument } from '../rig.js';
import type { SkinPoser } from './skin-pose.js';

/**
 * `clip` (recorded on a rig of `skeleton`, whose root position is the document root's, see
 * `documentRoot`) as a NodeClip of the nodes `poser` drives, named `name`.
 *
 * # Errors
 * Throws when the clip is empty or was recorded on a skeleton with another number of bones;
 * nothing changes.
 */
export function recordedNodeClip(poser: SkinPoser, skeleton: SkeletonDocument, clip: ExportClip, name = clip.name): NodeClip {
  const bones = skeleton.bones.length;
  const frames = clip.roots.length / 3;
  if (!(frames >= 1) || !Number.isInteger(frames)) throw new Error(`the recording '${clip.name}' has no frames`);
  if (clip.rotations.length !== frames * 4 * bones) {
    throw new Error(`the recording '${clip.name}' has ${clip.rotations.length / (4 * frames)} bones a frame; this character has ${bones}: it was made on another character`);
  }
  const nodes = poser.fileNodes;
  const translations = new Float32Array(3 * frames * nodes.length);
  const rotations = new Float32Array(4 * frames * nodes.length);
  const rig = Rig.fromJSON(skeleton);
  const saved = poser.snapshot();
  try {
    // The recorder's root: the root position set below is this joint's.
    rig.setRoot(rig.jointNames[documentRoot(rig, skeleton)]!);
    for (let f = 0; f < frames; f++) {
      rig.setPose(clip.rotations.subarray(4 * bones * f, 4 * bones * (f + 1)), [clip.roots[3 * f]!, clip.roots[3 * f + 1]!, clip.roots[3 * f + 2]!]);
      poser.apply(rig.boneRotations(), rig.positions());
      poser.capture(translations, rotations, f);
    }
  } finally {
    poser.restore(saved);
    rig.dispose();
  }
  return { name, fps: clip.fps, nodes, translations, rotations };
}
