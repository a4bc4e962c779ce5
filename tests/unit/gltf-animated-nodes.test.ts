// What an exported clip of an imported rigged glTF animates: only nodes that move something drawn
// (skin joints, and nodes with a mesh or a joint below them). A chain's bare `_end` node (no joint
// of any skin, nothing below it) gets no channels even when SkinPoser turned it: Blender 3.4's
// importer makes each animated node that is not a bone an empty with an action of its own, so
// four such nodes made the robot's one walk five actions. Read back with glTF-Transform (the
// channels' target nodes) from the real WASM build's walk; three.js' playback of the same walk
// is held to Skeg's joints in gltf-clips-export.test.ts.
import { WebIO, type Document } from '@gltf-transform/core';
import { beforeAll, describe, expect, it } from 'vitest';
import { Character } from '../../web/src/character.js';
import { importedCharacter } from '../../web/src/gltf/imported-character.js';
import { KHRMeshQuantization } from '../../web/src/io/compact-gltf.js';
import { riggedGlb, type RiggedExportReport } from '../../web/src/io/rigged-gltf.js';
import { animationGlb } from '../../web/src/viewer/animation-export.js';
import { SkinnedLook } from '../../web/src/viewer/skinned-look.js';
import { assetBytes, loadAsset } from '../support/gltf-assets.js';
import { loadSkeg } from '../support/wasm-node.js';

const STEPS = 4;
const CLIP = `walk ${STEPS} steps`;

beforeAll(loadSkeg);

const read = (bytes: Uint8Array): Promise<Document> => new WebIO().registerExtensions([KHRMeshQuantization]).readBinary(bytes);

/** The names of `clip`'s channels' target nodes in `doc`, and of every skin joint. */
function targets(doc: Document, clip: string): { animated: Set<string>; joints: Set<string> } {
  const animation = doc.getRoot().listAnimations().find((a) => a.getName() === clip);
  if (!animation) throw new Error(`no clip '${clip}'`);
  const animated = new Set(animation.listChannels().map((c) => c.getTargetNode()!.getName()));
  const joints = new Set(doc.getRoot().listSkins().flatMap((s) => s.listJoints().map((j) => j.getName())));
  return { animated, joints };
}

// Skin joints without channels (measured): the walk leaves their local transforms at rest to
// float32 precision (rigged-gltf atRest), so they only turn with their parents: the robot's knee
// pole targets (IK control bones under its root `Bone`, which the walk never moves), its left
// palms and thumb; the Fox's hands, its right toe tip (a leaf, riding on the bone that arrives
// at it) and its forearms. Since the joints below the feet keep the foot's rest shape (gait
// toes), the Fox's left toe tip turns and the arms the IK leaves still differ (were: both toe
// tips, the right upper arm and the left forearm; the robot's thumb moved).
const STILL: Record<string, string[]> = {
  'RobotExpressive.glb': ['Palm1.L', 'Palm2.L', 'Palm3.L', 'PoleTarget.L', 'PoleTarget.R', 'Thumb.L'],
  'Fox.glb': ['b_LeftForeArm_010', 'b_LeftHand_011', 'b_RightFoot02_022', 'b_RightForeArm_07', 'b_RightHand_08'],
};
// Before, the robot's walk animated 53 nodes: these joints (38 then) and all 15 of its bare `_end`
// nodes (LowerLeg.L_end, Head_end, Middle2.R_end…), which SkinPoser turns as Skeg joints; the
// Fox has none, its 18 are unchanged.
const COUNTS: Record<string, { animated: number; joints: number }> = {
  'RobotExpressive.glb': { animated: 37, joints: 43 },
  'Fox.glb': { animated: 19, joints: 24 },
};

describe.each(['RobotExpressive.glb', 'Fox.glb'])('%s: the nodes an exported walk animates', (file) => {
  it(`a walk of ${STEPS} steps: channels on skin joints only, every joint but the still ones`, async () => {
    const gltf = await loadAsset(file, { fitHeight: 1.2 });
    const c = Character.fromJSON(importedCharacter(gltf).document);
    const look = new SkinnedLook(gltf, {});
    try {
      const { bytes } = await animationGlb(c, look, { steps: STEPS, fps: 30 });
      const { animated, joints } = targets(await read(bytes), CLIP);
      const strays = [...animated].filter((n) => !joints.has(n));
      const still = [...joints].filter((n) => !animated.has(n));
      console.log(`${file}: '${CLIP}' animates ${animated.size} nodes, ${joints.size} skin joints; not joints: [${strays.join(', ')}]; joints left at rest: [${still.join(', ')}]`);
      expect(strays).toEqual([]);
      expect(still.sort()).toEqual([...STILL[file]!].sort());
      expect({ animated: animated.size, joints: joints.size }).toEqual(COUNTS[file]);
    } finally {
      look.dispose();
      c.dispose();
    }
  });
});

describe('RobotExpressive.glb: which nodes of a clip get channels', () => {
  it('a bare `_end` node turned gets none (the clip is then empty); a non-joint ancestor of the joints turned gets its two', async () => {
    const gltf = await loadAsset('RobotExpressive.glb', { fitHeight: 1.2 });
    const look = new SkinnedLook(gltf, {});
    const source = new Uint8Array(assetBytes('RobotExpressive.glb'));
    try {
      const index = (name: string) => (gltf.gltf.parser.json as { nodes: { name?: string }[] }).nodes.findIndex((n) => n.name === name);
      const turned = (name: string) => {
        const k = index(name);
        expect(k).toBeGreaterThanOrEqual(0);
        const rest = (gltf.gltf.parser.json as { nodes: { translation?: number[]; rotation?: number[] }[] }).nodes[k]!;
        const [x, y, z, w] = rest.rotation ?? [0, 0, 0, 1];
        // A quarter turn about y after its rest rotation.
        const s = Math.SQRT1_2;
        const q = [s * (x! - z!), s * (y! + w!), s * (z! + x!), s * (w! - y!)];
        return { name: `turn ${name}`, fps: 30, nodes: [k], translations: Float32Array.from(rest.translation ?? [0, 0, 0]), rotations: Float32Array.from(q) };
      };
      // LowerLeg.L_end: a chain end SkinPoser drives (a Skeg joint), no skin joint, nothing below it.
      expect(look.poseClip('p').nodes).toContain(index('LowerLeg.L_end'));
      const report: RiggedExportReport = { rootedMeshes: 0, normalisedVertices: 0 };
      const glb = await riggedGlb(source, [turned('LowerLeg.L_end'), turned('RobotArmature')], report);
      expect(report.omitted).toEqual(['turn LowerLeg.L_end']);
      const doc = await read(glb);
      const added = doc.getRoot().listAnimations().filter((a) => a.getName().startsWith('turn '));
      expect(added.map((a) => [a.getName(), a.listChannels().map((ch) => `${ch.getTargetNode()!.getName()}.${ch.getTargetPath()}`)])).toEqual([
        ['turn RobotArmature', ['RobotArmature.translation', 'RobotArmature.rotation']],
      ]);
    } finally {
      look.dispose();
    }
  });
});
