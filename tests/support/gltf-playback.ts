// Playing a written glTF back in three.js (GLTFLoader + AnimationMixer, another implementation
// than ours) and measuring it against Skeg: the joints at every sampled frame (of a Skeg
// character, or the joint nodes of an imported file), and the skinned body.
import { AnimationMixer, LoopOnce, Vector3, type Object3D, type SkinnedMesh } from 'three';
import type { GLTF } from 'three/addons/loaders/GLTFLoader.js';
import { gltfLoader } from '../../web/src/gltf/load.js';
import type { SkinRig } from '../../web/src/gltf/skin-rig.js';
import { FPS, type Recording } from './recording.js';

/** `glb` parsed by three.js (the loader wants an ArrayBuffer of its own). */
function parse(glb: Uint8Array) {
  (globalThis as { self?: unknown }).self ??= globalThis;
  return gltfLoader().parseAsync(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer, '');
}

/** Largest distance over frames and joints between three.js' animated nodes and Skeg's joints. */
export async function playbackError(glb: Uint8Array, rec: Recording, joints: readonly string[]): Promise<number> {
  const gltf = await parse(glb);
  const clip = gltf.animations.find((a) => a.name === rec.clip.name)!;
  const mixer = new AnimationMixer(gltf.scene);
  // Played once and held at its end: a repeating action wraps its last frame's time to the first.
  mixer.clipAction(clip).setLoop(LoopOnce, 1).play().clampWhenFinished = true;
  const nodes = joints.map((j) => gltf.scene.getObjectByName(j)!);
  const w = new Vector3();
  let worst = 0;
  for (const [f, p] of rec.positions.entries()) {
    mixer.setTime(f / FPS);
    gltf.scene.updateMatrixWorld(true);
    for (const [j, node] of nodes.entries()) {
      node.getWorldPosition(w);
      worst = Math.max(worst, Math.hypot(w.x - p[3 * j]!, w.y - p[3 * j + 1]!, w.z - p[3 * j + 2]!));
    }
  }
  return worst;
}

/** Mean and largest distance from each point of `a` to the nearest vertex of `b` (a grid hash of b, cells of `h`). */
export function nearestDistances(a: ArrayLike<number>, b: ArrayLike<number>, h: number): { mean: number; max: number } {
  const cells = new Map<string, number[]>();
  const key = (x: number, y: number, z: number) => `${Math.floor(x / h)},${Math.floor(y / h)},${Math.floor(z / h)}`;
  for (let i = 0; i < b.length; i += 3) {
    const k = key(b[i]!, b[i + 1]!, b[i + 2]!);
    (cells.get(k) ?? cells.set(k, []).get(k)!).push(i);
  }
  let sum = 0;
  let max = 0;
  for (let i = 0; i < a.length; i += 3) {
    let best = Infinity;
    for (let r = 1; best === Infinity && r < 50; r++) {
      const [cx, cy, cz] = [Math.floor(a[i]! / h), Math.floor(a[i + 1]! / h), Math.floor(a[i + 2]! / h)];
      for (let dx = -r; dx <= r; dx++) for (let dy = -r; dy <= r; dy++) for (let dz = -r; dz <= r; dz++) {
        for (const j of cells.get(`${cx + dx},${cy + dy},${cz + dz}`) ?? []) best = Math.min(best, Math.hypot(a[i]! - b[j]!, a[i + 1]! - b[j + 1]!, a[i + 2]! - b[j + 2]!));
      }
    }
    sum += best;
    max = Math.max(max, best);
  }
  return { mean: sum / (a.length / 3), max };
}

/** Skinned vertex positions of every SkinnedMesh under `root` (world space, as three.js draws them). */
export function skinnedPositions(root: Object3D): Float32Array {
  const out: number[] = [];
  const v = new Vector3();
  root.updateMatrixWorld(true);
  root.traverse((o) => {
    const mesh = o as SkinnedMesh;
    if (!mesh.isSkinnedMesh) return;
    for (let i = 0; i < mesh.geometry.getAttribute('position').count; i++) out.push(...mesh.getVertexPosition(i, v).applyMatrix4(mesh.matrixWorld).toArray());
  });
  return Float32Array.from(out);
}

/** The skinned body of `glb` (world space) with its first clip played once to `seconds` and held. */
export async function skinnedBodyAt(glb: Uint8Array, seconds: number): Promise<Float32Array> {
  const gltf = await parse(glb);
  const mixer = new AnimationMixer(gltf.scene);
  mixer.clipAction(gltf.animations[0]!).setLoop(LoopOnce, 1).play().clampWhenFinished = true;
  mixer.setTime(seconds);
  return skinnedPositions(gltf.scene);
}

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
 * (the import's display scale) first. With `only`, the joints placed by those nodes alone.
 */
/**
 * The nodes of `out` whose motion moves what is drawn: skin joints, nodes with a mesh and their
 * ancestors (what the rigged export animates; a bare chain end such as LowerLeg.R_end is none).
 */
export function carrierNodes(out: GLTF): Set<number> {
  const json = out.parser.json as { nodes?: { children?: number[]; mesh?: number }[]; skins?: { joints: number[] }[] };
  const nodes = json.nodes ?? [];
  const parent = new Map<number, number>();
  nodes.forEach((n, i) => n.children?.forEach((c) => parent.set(c, i)));
  const carriers = new Set<number>();
  const mark = (i: number | undefined) => {
    for (; i !== undefined && !carriers.has(i); i = parent.get(i)) carriers.add(i);
  };
  for (const skin of json.skins ?? []) skin.joints.forEach(mark);
  nodes.forEach((n, i) => n.mesh !== undefined && mark(i));
  return carriers;
}

export function worstJointError(out: GLTF, clip: string, rig: SkinRig, joints: readonly Float32Array[], fps: number, scale = 1, only?: ReadonlySet<number>): number {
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
      if (only && !only.has(joint.identities[0]!.index)) continue;
      byIndex.get(joint.identities[0]!.index)!.getWorldPosition(w).multiplyScalar(scale);
      worst = Math.max(worst, Math.hypot(w.x - p[3 * j]!, w.y - p[3 * j + 1]!, w.z - p[3 * j + 2]!));
    }
  }
  return worst;
}
