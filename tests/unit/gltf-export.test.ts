// Skeg characters written as skinned, animated glTF and checked by others' implementations:
// Khronos' glTF-Validator (0 errors, 0 warnings) and three.js GLTFLoader + AnimationMixer,
// which must put every joint where Skeg put it at every sampled frame (within 1 mm).
import { readFileSync } from 'node:fs';
import { AnimationMixer, LoopOnce, Vector3 } from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { beforeAll, describe, expect, it } from 'vitest';
import { Character } from '../../web/src/character.js';
import { skinnedGlb, type ExportMesh } from '../../web/src/io/skinned-gltf.js';
import { planNodes } from '../../web/src/io/node-plan.js';
import { loadSkeg } from '../support/wasm-node.js';
import { validateGltf } from '../support/gltf-check.js';
import { FPS, record, skeletonOf, type Recording } from '../support/recording.js';

const read = (name: string) => readFileSync(new URL(`../../public/characters/${name}.json`, import.meta.url), 'utf8');

/** Largest distance over frames and joints between three.js' animated nodes and Skeg's joints. */
async function playbackError(glb: Uint8Array, rec: Recording, joints: readonly string[]): Promise<number> {
  const gltf = await new GLTFLoader().parseAsync(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer, '');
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

/** Test input for the writer only (the product's weights come from the field): each vertex to its nearest bone. */
function nearestBoneWeights(c: Character): ExportMesh {
  const { vertices, triangles } = c.polygonize();
  const positions = c.body.positions().slice(0, 3 * vertices);
  const rest = c.rig.restPositions();
  const bones = c.rig.bones();
  const joints = new Uint16Array((positions.length / 3) * 4);
  const weights = new Float32Array(joints.length);
  for (let v = 0; 3 * v < positions.length; v++) {
    let best = 0;
    let bestD = Infinity;
    for (let b = 0; 2 * b < bones.length; b++) {
      const [a, e] = [bones[2 * b]!, bones[2 * b + 1]!];
      const d = Math.hypot(positions[3 * v]! - (rest[3 * a]! + rest[3 * e]!) / 2, positions[3 * v + 1]! - (rest[3 * a + 1]! + rest[3 * e + 1]!) / 2, positions[3 * v + 2]! - (rest[3 * a + 2]! + rest[3 * e + 2]!) / 2);
      if (d < bestD) [best, bestD] = [b, d];
    }
    joints[4 * v] = best;
    weights[4 * v] = 1;
  }
  return { positions, normals: c.body.normals().slice(0, 3 * vertices), colors: c.body.colors().slice(0, 3 * vertices), indices: c.body.indices().slice(0, 3 * triangles), joints, weights };
}

beforeAll(loadSkeg);

describe.each(['penguin', 'barbapapa', 'noseguy'])('%s as a skinned, animated glTF', (name) => {
  it('a walk of 2 steps: glTF-Validator finds nothing, three.js plays every joint back within 1 mm', async () => {
    const c = Character.fromJSON(read(name));
    (globalThis as { self?: unknown }).self ??= globalThis;
    const rec = record(c, 'walk', Math.ceil(2 * (c.document.gait?.stepSeconds ?? 0.7) * FPS) + 4, (f) => {
      if (f === 0) c.walk();
      if (f === 2) c.walk();
      c.tick(1 / FPS);
    });
    const mesh = nearestBoneWeights(c);
    const glb = await skinnedGlb({ name, skeleton: skeletonOf(c), mesh, clips: [rec.clip] });
    const report = await validateGltf(glb);
    expect(report.messages).toEqual([]);
    expect(report.errors + report.warnings).toBe(0);
    const error = await playbackError(glb, rec, c.rig.jointNames);
    console.log(`${name}: ${rec.positions.length} frames, ${glb.byteLength} bytes, largest joint error in three.js ${(error * 1000).toFixed(4)} mm`);
    expect(error).toBeLessThan(1e-3);
    c.dispose();
  });
});

describe('the node plan', () => {
  it('turns every bone on exactly one node; a joint with several bones out gets branch nodes', () => {
    const c = Character.fromJSON(read('penguin'));
    const sk = skeletonOf(c);
    const plan = planNodes(sk);
    expect(new Set(plan.boneNode).size).toBe(c.rig.boneCount);
    // Parents come before children; node names are the joint names, branch nodes 'joint>child'.
    plan.nodes.forEach((n, k) => expect(n.parent).toBeLessThan(k));
    for (const j of c.rig.jointNames) expect(plan.nodes.filter((n) => n.name === j)).toHaveLength(1);
    const branches = plan.nodes.filter((n) => n.name.includes('>'));
    const fanOut = new Map<number, number>();
    const bones = c.rig.bones();
    for (let b = 0; 2 * b < bones.length; b++) for (const j of [bones[2 * b]!, bones[2 * b + 1]!]) fanOut.set(j, (fanOut.get(j) ?? 0) + 1);
    const expected = [...fanOut].reduce((sum, [j, k]) => sum + Math.max(0, k - (j === sk.root ? 1 : 2)), 0);
    expect(branches).toHaveLength(expected);
    c.dispose();
  });
});
