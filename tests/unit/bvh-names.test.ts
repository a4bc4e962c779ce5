// BVH joint names that readers accept. three.js' BVHLoader names each track `joint.quaternion`
// and binds it by parsing that name, where `:` separates a path: the BVH of a Mixamo rig
// (`mixamorig:Hips`) bound none of its tracks ("No target node found"). A Mixamo-style rig is
// made here from RobotExpressive.glb, its joint and chain-end nodes renamed `mixamorig:<name>`
// with glTF-Transform (so `mixamorig:Foot.L` has both), read as the app reads it, walked and
// written as BVH by the command line's path (exportImported); BVHLoader + AnimationMixer play
// it back against Skeg's joints within bvh.test.ts' bound.
import { WebIO } from '@gltf-transform/core';
import { AnimationMixer, Group, LoopOnce, PropertyBinding, Vector3 } from 'three';
import { BVHLoader } from 'three/addons/loaders/BVHLoader.js';
import { beforeAll, describe, expect, it } from 'vitest';
import { documentRoot } from '../../web/src/anim/clips.js';
import { exportImported, readImported } from '../../web/src/gltf/imported-export.js';
import { bvhJointNames } from '../../web/src/io/bvh.js';
import { KHRMeshQuantization } from '../../web/src/io/compact-gltf.js';
import { Rig } from '../../web/src/rig.js';
import { assetBytes } from '../support/gltf-assets.js';
import { loadSkeg } from '../support/wasm-node.js';

const FPS = 30;
// bvh.test.ts' bound: every joint within 0.05 mm at every frame.
const JOINT_ERROR = 5e-5;

beforeAll(loadSkeg);

describe('bvhJointNames', () => {
  it('writes [A-Za-z0-9_] only and keeps names unique, a name already so keeping its own', () => {
    expect(bvhJointNames(['mixamorig:Hips', 'Foot.L', 'Foot_L', 'Spine>UpperLeg.L', 'upper arm', '', 'Foot:L', 'hip'])).toEqual([
      'mixamorig_Hips', 'Foot_L_2', 'Foot_L', 'Spine_UpperLeg_L', 'upper_arm', 'joint', 'Foot_L_3', 'hip',
    ]);
  });
});

/** RobotExpressive.glb with its skins' joints and their bare chain ends named `mixamorig:<name>`, and how many were renamed. */
async function mixamoRobot(): Promise<{ bytes: Uint8Array; renamed: number }> {
  const io = new WebIO().registerExtensions([KHRMeshQuantization]);
  const doc = await io.readBinary(new Uint8Array(assetBytes('RobotExpressive.glb')));
  const joints = new Set(doc.getRoot().listSkins().flatMap((s) => s.listJoints()));
  let renamed = 0;
  for (const node of doc.getRoot().listNodes()) {
    const parent = node.getParentNode();
    const chainEnd = parent !== null && joints.has(parent) && !node.getMesh() && node.listChildren().length === 0;
    if (!joints.has(node) && !chainEnd) continue;
    node.setName(`mixamorig:${node.getName()}`);
    renamed++;
  }
  return { bytes: await io.writeBinary(doc), renamed };
}

describe('the BVH of a Mixamo-named rig', () => {
  it('a walk of 2 steps: BVHLoader binds every track, every joint within 0.05 mm of Skeg\'s', async () => {
    const { bytes, renamed } = await mixamoRobot();
    // The robot's 43 skin joints and its 15 bare `_end` nodes.
    expect(renamed).toBe(58);
    const source = await readImported(bytes.slice().buffer, 'MixamoRobot.glb');
    const rig = Rig.fromJSON(source.document.skeleton);
    try {
      const names = [...rig.jointNames];
      expect(names.every((n) => n.startsWith('mixamorig:'))).toBe(true);
      const { data, skeleton, clip } = await exportImported(source, { kind: 'walk', steps: 2 }, { format: 'bvh', fps: FPS });
      const text = data as string;
      expect(text).toMatch(/^HIERARCHY\nROOT mixamorig_\w+\n/);
      expect(text).not.toMatch(/(ROOT|JOINT) \S*[^\w\s]/);

      const bvh = new BVHLoader().parse(text);
      const root = new Group();
      root.add(bvh.skeleton.bones[0]!);
      // Bound as AnimationMixer binds them (PropertyBinding), counted before playing: an unbound
      // track would make the mixer write console.error.
      const bound = bvh.clip.tracks.filter((t) => {
        try {
          const parsed = PropertyBinding.parseTrackName(t.name);
          return PropertyBinding.findNode(root, parsed.nodeName) != null;
        } catch {
          return false;
        }
      }).length;
      console.log(`MixamoRobot.glb BVH: ${bvh.skeleton.bones.length} bones (end sites included), ${bvh.clip.tracks.length} tracks, ${bound} bound`);
      expect(bound).toBe(bvh.clip.tracks.length);
      // A position and a quaternion track for each joint and branch node (the end sites have none).
      const nodes = (text.match(/^\s*(ROOT|JOINT) /gm) ?? []).length;
      expect(bvh.clip.tracks.length).toBe(2 * nodes);

      // Skeg's joints at each frame of the clip, and each joint's bone by its BVH name.
      const bvhNames = bvhJointNames(names);
      expect(bvhNames).toEqual(names.map((n) => n.replace(/[:.]/g, '_')));
      const bones = bvhNames.map((n) => bvh.skeleton.getBoneByName(n)!);
      expect(bones.every((b) => b !== undefined)).toBe(true);
      const mixer = new AnimationMixer(root);
      mixer.clipAction(bvh.clip).setLoop(LoopOnce, 1).play().clampWhenFinished = true;
      const w = new Vector3();
      let worst = 0;
      const frames = clip.roots.length / 3;
      const boneCount = skeleton.bones.length / 2;
      rig.setRoot(rig.jointNames[documentRoot(rig, source.document.skeleton)]!);
      for (let f = 0; f < frames; f++) {
        rig.setPose(clip.rotations.subarray(4 * boneCount * f, 4 * boneCount * (f + 1)), [clip.roots[3 * f]!, clip.roots[3 * f + 1]!, clip.roots[3 * f + 2]!]);
        const p = rig.positions();
        mixer.setTime(f / FPS);
        root.updateMatrixWorld(true);
        for (const [j, bone] of bones.entries()) {
          bone.getWorldPosition(w);
          worst = Math.max(worst, Math.hypot(w.x - p[3 * j]!, w.y - p[3 * j + 1]!, w.z - p[3 * j + 2]!));
        }
      }
      console.log(`MixamoRobot.glb BVH: ${frames} frames, ${names.length} joints, largest joint error ${(worst * 1000).toPrecision(3)} mm`);
      expect(worst).toBeLessThan(JOINT_ERROR);
    } finally {
      rig.dispose();
    }
  });
});
