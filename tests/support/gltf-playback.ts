// Playing a written glTF back in three.js (GLTFLoader's result, AnimationMixer) and measuring
// it against what Skeg put where: the joint nodes of an imported file, and its skinned vertices.
import { AnimationMixer, LoopOnce, Vector3, type Object3D, type SkinnedMesh } from 'three';
import type { GLTF } from 'three/addons/loaders/GLTFLoader.js';
import type { SkinRig } from '../../web/src/gltf/skin-rig.js';

/** Every 7th skinned vertex of `root`, in world space, as three.js skins it now. */
export function skinnedWorld(root: Object3D): Vector3[] {
  const out: Vector3[] = [];
  root.updateMatrixWorld(true);
  root.traverse((o) => {
    const mesh = o as SkinnedMesh;
    if (!mesh.isSkinnedMesh) return;
    const count = mesh.geometry.getAttribute('position').count;
    for (let i = 0; i < count; i += 7) out.push(mesh.getVertexPosition(i, new Vector3()).applyMatrix4(mesh.matrixWorld));
  });
  return out;
}

/**
 * Plays `out`'s clip `clip` once and returns the farthest any joint of `rig` (the rig the file
 * was imported as: its first node places each joint) lands from `joints[f]` (x, y, z per joint,
 * Skeg's positions at frame f) at each frame f / fps; world positions are multiplied by `scale`
 * (the import's display scale) first.
 */
export function worstJointError(out: GLTF, clip: string, rig: SkinRig, joints: readonly Float32Array[], fps: number, scale = 1): number {
  const byIndex = new Map<number, Object3D>();
  out.scene.traverse((o) => { const i = out.parser.associations.get(o)?.nodes; if (i !== undefined && !byIndex.has(i)) byIndex.set(i, o); });
  const mixer = new AnimationMixer(out.scene);
  const animation = out.animations.find((a) => a.name === clip);
  if (!animation) throw new Error(`the file has no clip '${clip}'`);
  mixer.clipAction(animation).setLoop(LoopOnce, 1).play().clampWhenFinished = true;
  const w = new Vector3();
  let worst = 0;
  for (const [f, p] of joints.entries()) {
    mixer.setTime(f / fps);
    out.scene.updateMatrixWorld(true);
    for (const [j, joint] of rig.joints.entries()) {
      byIndex.get(joint.identities[0]!.index)!.getWorldPosition(w).multiplyScalar(scale);
      worst = Math.max(worst, Math.hypot(w.x - p[3 * j]!, w.y - p[3 * j + 1]!, w.z - p[3 * j + 2]!));
    }
  }
  return worst;
}
