// Skeg's solved pose written into the joint nodes of a glTF made by others
// (RobotExpressive.glb, Fox.glb): the nodes land exactly on Skeg's joints, the rest pose
// reproduces the file's own transforms, and the skinned meshes follow a dragged hand.
import { AnimationMixer, Vector3, type Object3D, type SkinnedMesh } from 'three';
import { beforeAll, describe, expect, it } from 'vitest';
import { Rig } from '../../web/src/rig.js';
import type { RiggedGltf } from '../../web/src/gltf/load.js';
import { SkinPoser } from '../../web/src/gltf/skin-pose.js';
import { mapHumanoid, poseRoot } from '../../web/src/gltf/humanoid.js';
import { loadSkeg } from '../support/wasm-node.js';
import { loadAsset } from '../support/gltf-assets.js';


const w = new Vector3();

/** Largest distance between each joint's first node (world) and Skeg's joint position. */
function nodeError(imported: RiggedGltf, rig: Rig): number {
  const p = rig.positions();
  let worst = 0;
  for (const [j, joint] of imported.rig.joints.entries()) {
    joint.nodes[0]!.getWorldPosition(w);
    worst = Math.max(worst, Math.hypot(w.x - p[3 * j]!, w.y - p[3 * j + 1]!, w.z - p[3 * j + 2]!));
  }
  return worst;
}

beforeAll(loadSkeg);

describe.each(['RobotExpressive.glb', 'Fox.glb'])('%s posed by Skeg', (file) => {
  it('at rest, every joint node keeps the file\'s own local transform', async () => {
    const imported = await loadAsset(file);
    const before = imported.rig.joints.flatMap((j) => j.nodes.map((n) => [n.position.clone(), n.quaternion.clone()] as const));
    const rig = Rig.fromJSON(imported.rig.skeleton);
    new SkinPoser(imported.rig).apply(rig.boneRotations(), rig.positions());
    const after = imported.rig.joints.flatMap((j) => j.nodes.map((n) => [n.position, n.quaternion] as const));
    for (const [k, [p, q]] of before.entries()) {
      // Measured: positions within 1.8e-7 (relative), rotations 1 − |dot| within 9.2e-8.
      expect(after[k]![0].distanceTo(p)).toBeLessThan(5e-7 * Math.max(1, p.length()));
      expect(Math.abs(after[k]![1].dot(q))).toBeGreaterThan(1 - 2.5e-7);
    }
    rig.dispose();
  });

  it('after a drag, every joint node sits on its Skeg joint', async () => {
    const imported = await loadAsset(file);
    const rig = Rig.fromJSON(imported.rig.skeleton);
    const poser = new SkinPoser(imported.rig);
    const size = Math.max(...imported.rig.skeleton.joints.map((j) => j.position[1]));
    const leaf = imported.rig.skeleton.bones[imported.rig.skeleton.bones.length - 1]![1];
    const start = rig.jointPosition(leaf);
    // A leaf reachable by the rig's own chain: move it towards its grandparent's side.
    rig.setGoal(leaf, [start[0] + 0.1 * size, start[1] + 0.1 * size, start[2]]);
    rig.solve({ maxSteps: 50, tolerance: 1e-4 * size });
    poser.apply(rig.boneRotations(), rig.positions());
    // Placed on the joint (measured: 3.3e-16 × height, double precision).
    expect(nodeError(imported, rig)).toBeLessThan(1e-15 * size);
    rig.dispose();
  });
});

describe('the skin follows', () => {
  it('RobotExpressive.glb: dragging the left palm 0.2 m moves the vertices around it about as far', async () => {
    const imported = await loadAsset('RobotExpressive.glb');
    const rig = Rig.fromJSON(imported.rig.skeleton);
    const poser = new SkinPoser(imported.rig);
    const palm = rig.jointPosition('Palm2.L');
    // The skinned vertices nearest the palm at rest (the left hand's meshes).
    const meshes: SkinnedMesh[] = [];
    imported.gltf.scene.traverse((o) => { if ((o as SkinnedMesh).isSkinnedMesh) meshes.push(o as SkinnedMesh); });
    const near: { mesh: SkinnedMesh; i: number; rest: Vector3 }[] = [];
    for (const mesh of meshes) {
      const count = mesh.geometry.getAttribute('position').count;
      for (let i = 0; i < count; i++) {
        const v = mesh.getVertexPosition(i, new Vector3()).applyMatrix4(mesh.matrixWorld);
        if (Math.hypot(v.x - palm[0], v.y - palm[1], v.z - palm[2]) < 0.25) near.push({ mesh, i, rest: v });
      }
    }
    expect(near).toHaveLength(18);
    const target: [number, number, number] = [palm[0], palm[1] + 0.2, palm[2]];
    rig.setGoal('Palm2.L', target);
    expect(rig.solve({ maxSteps: 50, tolerance: 1e-4 }).status).toBe('converged');
    poser.apply(rig.boneRotations(), rig.positions());
    const moved = near.map(({ mesh, i, rest }) => mesh.getVertexPosition(i, new Vector3()).applyMatrix4(mesh.matrixWorld).distanceTo(rest));
    const mean = moved.reduce((a, b) => a + b, 0) / moved.length;
    console.log(`palm drag 0.2 m: ${near.length} skinned vertices within 0.25 m moved ${mean.toFixed(3)} m on average`);
    // Measured: 0.192 m.
    expect(mean).toBeGreaterThan(0.18);
    expect(mean).toBeLessThan(0.2);
    // Back to rest: the skin returns to where it was.
    rig.resetPose();
    poser.apply(rig.boneRotations(), rig.positions());
    const back = near.map(({ mesh, i, rest }) => mesh.getVertexPosition(i, new Vector3()).applyMatrix4(mesh.matrixWorld).distanceTo(rest));
    expect(Math.max(...back)).toBeLessThan(2e-7); // measured 6.4e-8 m
    rig.dispose();
  });
});

describe('the file\'s own clips, read back as Skeg poses', () => {
  it.each([['RobotExpressive.glb', 'Walking'], ['RobotExpressive.glb', 'Dance'], ['Fox.glb', 'Run']])('%s %s: at every sampled time, Skeg\'s joints below the pose root land on the animated nodes', async (file, clipName) => {
    const imported = await loadAsset(file);
    const root = poseRoot(imported.rig.skeleton, mapHumanoid(imported.rig.skeleton));
    expect(root).toBe(file === 'Fox.glb' ? 'b_Hip_01' : 'Hips');
    const rig = Rig.fromJSON({ ...imported.rig.skeleton, root });
    const poser = new SkinPoser(imported.rig);
    const clip = imported.gltf.animations.find((a) => a.name === clipName)!;
    const mixer = new AnimationMixer(imported.gltf.scene);
    mixer.clipAction(clip).play();
    const rotations = new Float32Array(4 * rig.boneCount);
    const rootPosition = new Float32Array(3);
    // Clips translate the pose root's parent (the robot's Body) or the pose root (the fox's hips):
    // every node from that parent down is placed by rotations alone, which Skeg's pose reproduces.
    const parentName = imported.rig.skeleton.bones.find(([, c]) => c === root)![0];
    const top = imported.rig.joints.find((j) => j.name === parentName)!.nodes[0]!;
    const below = (o: Object3D) => { for (let p: Object3D | null = o; p; p = p.parent) if (p === top) return true; return false; };
    const size = Math.max(...imported.rig.skeleton.joints.map((j) => j.position[1]));
    let worst = 0;
    let checked = 0;
    for (let k = 0; k < 10; k++) {
      mixer.setTime((k / 10) * clip.duration);
      poser.read(rotations, rig.jointIndex(root), rootPosition);
      rig.setPose(rotations, [rootPosition[0]!, rootPosition[1]!, rootPosition[2]!]);
      const p = rig.positions();
      for (const [j, joint] of imported.rig.joints.entries()) {
        const node = joint.nodes.find(below);
        if (!node || (node === top && file === 'Fox.glb')) continue;
        node.getWorldPosition(w);
        worst = Math.max(worst, Math.hypot(w.x - p[3 * j]!, w.y - p[3 * j + 1]!, w.z - p[3 * j + 2]!));
        checked++;
      }
    }
    console.log(`${file} ${clipName}: ${checked / 10} of ${imported.rig.joints.length} joints from '${parentName}' down, largest distance to their animated nodes ${(worst / size).toExponential(2)} × height`);
    expect(checked / 10).toBe(file === 'Fox.glb' ? 22 : 45);
    // Measured: 3.6e-6 (Walking), 1.6e-6 (Dance), 8.8e-8 (Run) × height (README: within 0.1 mm, 8.3e-5 × 1.2 m).
    expect(worst).toBeLessThan({ Walking: 1e-5, Dance: 4e-6, Run: 2.5e-7 }[clipName]! * size);
    rig.dispose();
  });
});
