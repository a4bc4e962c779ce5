// Rigged glTF files made by others (tests/assets: Fox.glb, RobotExpressive.glb) read by
// three.js GLTFLoader in Node and turned into Skeg rigs that the real WASM solver accepts; bad
// files give a message naming the file and the fault.
import { Vector3 } from 'three';
import { beforeAll, describe, expect, it } from 'vitest';
import { Rig } from '../../web/src/rig.js';
import { loadSkeg } from '../support/wasm-node.js';
import { loadGltfBytes, assetBytes } from '../support/gltf-assets.js';

const TRIANGLE = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]);

/** A valid glTF 2.0 document of one triangle and no skin, with `extra` fields laid over it. */
function triangleDoc(extra: object = {}): object {
  return {
    asset: { version: '2.0' },
    scenes: [{ nodes: [0] }],
    nodes: [{ mesh: 0 }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }],
    accessors: [{ bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 0] }],
    bufferViews: [{ buffer: 0, byteLength: 36 }],
    buffers: [{ byteLength: 36 }],
    ...extra,
  };
}

/** The document as a .glb (JSON chunk, then the triangle as the binary chunk). */
function glb(doc: object): ArrayBuffer {
  const json = new TextEncoder().encode(JSON.stringify(doc));
  const jsonLength = (json.length + 3) & ~3;
  const out = new ArrayBuffer(12 + 8 + jsonLength + 8 + TRIANGLE.byteLength);
  const v = new DataView(out);
  v.setUint32(0, 0x46546c67, true);
  v.setUint32(4, 2, true);
  v.setUint32(8, out.byteLength, true);
  v.setUint32(12, jsonLength, true);
  v.setUint32(16, 0x4e4f534a, true);
  new Uint8Array(out, 20, jsonLength).fill(0x20).set(json);
  v.setUint32(20 + jsonLength, TRIANGLE.byteLength, true);
  v.setUint32(24 + jsonLength, 0x004e4942, true);
  new Uint8Array(out, 28 + jsonLength).set(new Uint8Array(TRIANGLE.buffer));
  return out;
}

const text = (doc: object) => new TextEncoder().encode(JSON.stringify(doc)).buffer as ArrayBuffer;

beforeAll(loadSkeg);

describe('rigged glTF files made by others', () => {
  it('Fox.glb: 24 joint nodes become 23 joints (the zero-length root merged), named as in the file', async () => {
    const { rig, gltf } = await loadGltfBytes(assetBytes('Fox.glb'), 'Fox.glb');
    expect(rig.skins).toBe(1);
    expect(rig.joints).toHaveLength(23);
    expect(rig.skeleton.bones).toHaveLength(22);
    const root = rig.joints.find((j) => j.nodes.length > 1)!;
    expect(root.identities.map((i) => i.name)).toEqual(['_rootJoint', 'b_Root_00']);
    expect(rig.notes).toContain("nodes '_rootJoint', 'b_Root_00' are at one place and move as joint '_rootJoint'");
    expect(rig.skeleton.root).toBe('_rootJoint');
    expect(rig.skeleton.bones).toContainEqual(['b_LeftLeg02_016', 'b_LeftFoot01_017']);
    expect(gltf.animations.map((a) => a.name)).toEqual(['Survey', 'Walk', 'Run']);
  });

  it('RobotExpressive.glb: two skins over 14 meshes give one rig in scene metres, file names kept, chain ends and control bones joined', async () => {
    const { rig, gltf } = await loadGltfBytes(assetBytes('RobotExpressive.glb'), 'RobotExpressive.glb');
    expect(rig.skins).toBe(2);
    // 43 skin joints, less 4 merged (three palms at one wrist on each side), plus 13 chain ends
    // (…_end nodes) that become joints; the legs' two ends merge with the feet's IK control bones.
    expect(rig.joints).toHaveLength(43 - 4 + 13);
    expect(rig.skeleton.bones).toHaveLength(rig.joints.length - 1);
    expect(rig.notes).toContain("nodes 'Foot.L', 'LowerLeg.L_end' are at one place and move as joint 'Foot.L'");
    expect(rig.notes).toContain("nodes 'Palm2.L', 'Palm1.L', 'Palm3.L' are at one place and move as joint 'Palm2.L'");
    // The leg is one chain down to the toe, so the foot can be walked.
    for (const bone of [['Body', 'UpperLeg.L'], ['UpperLeg.L', 'LowerLeg.L'], ['LowerLeg.L', 'Foot.L'], ['Foot.L', 'Foot.L_end']]) expect(rig.skeleton.bones).toContainEqual(bone);
    const names = rig.skeleton.joints.map((j) => j.name);
    // three.js sanitises node names (Foot.L → FootL); the rig keeps the file's.
    expect(names).toEqual(expect.arrayContaining(['Hips', 'Foot.L', 'LowerArm.R', 'UpperLeg.L', 'Head']));
    expect(new Set(names).size).toBe(names.length);
    // The armature is scaled ×100 over bones in centimetres: the hips stand 1.28 m up in the scene.
    const hips = rig.skeleton.joints.find((j) => j.name === 'Hips')!;
    expect(hips.position[1]).toBeCloseTo(1.276, 2);
    // Every joint is at its node's world position.
    gltf.scene.updateMatrixWorld(true);
    const w = new Vector3();
    for (const [i, j] of rig.joints.entries()) {
      const p = j.nodes[0]!.getWorldPosition(w);
      expect(Math.hypot(p.x - rig.skeleton.joints[i]!.position[0], p.y - rig.skeleton.joints[i]!.position[1], p.z - rig.skeleton.joints[i]!.position[2])).toBeLessThan(1e-6);
    }
  });

  it.each(['Fox.glb', 'RobotExpressive.glb'])('%s: the rig is accepted by the WASM solver and a joint reaches a goal with bone lengths kept', async (file) => {
    const { rig: imported } = await loadGltfBytes(assetBytes(file), file);
    const rig = Rig.fromJSON(imported.skeleton);
    try {
      expect(rig.jointCount).toBe(imported.joints.length);
      // The joint with the longest chain to the root: a finger or a foot, free to reach around.
      const depth = new Map<string, number>([[imported.skeleton.root!, 0]]);
      for (const [p, c] of imported.skeleton.bones) depth.set(c, depth.get(p)! + 1);
      const leaf = [...depth].reduce((a, b) => (b[1] > a[1] ? b : a))[0];
      const start = rig.jointPosition(leaf);
      const size = Math.max(...imported.skeleton.joints.map((j) => Math.abs(j.position[1])));
      const target: [number, number, number] = [start[0] + 0.02 * size, start[1] + 0.02 * size, start[2]];
      const lengths = () => { const p = rig.positions(); const b = rig.bones(); const out: number[] = []; for (let k = 0; k < b.length; k += 2) out.push(Math.hypot(p[3 * b[k]!]! - p[3 * b[k + 1]!]!, p[3 * b[k]! + 1]! - p[3 * b[k + 1]! + 1]!, p[3 * b[k]! + 2]! - p[3 * b[k + 1]! + 2]!)); return out; };
      const before = lengths();
      rig.setGoal(leaf, target);
      const result = rig.solve({ maxSteps: 100, tolerance: 1e-4 * size });
      expect(result.status).toBe('converged');
      const end = rig.jointPosition(leaf);
      expect(Math.hypot(end[0] - target[0], end[1] - target[1], end[2] - target[2])).toBeLessThan(1e-4 * size);
      const after = lengths();
      for (const [k, l] of before.entries()) expect(Math.abs(after[k]! - l)).toBeLessThan(1e-5 * size);
    } finally {
      rig.dispose();
    }
  });
});

describe('bad glTF files: a message naming the file and the fault', () => {
  it('a mesh without a skin', async () => {
    await expect(loadGltfBytes(glb(triangleDoc()), 'triangle.glb')).rejects.toThrow(/^triangle\.glb: it has no skinned mesh/);
  });

  it('a Draco-compressed file', async () => {
    await expect(loadGltfBytes(glb(triangleDoc({ extensionsUsed: ['KHR_draco_mesh_compression'], extensionsRequired: ['KHR_draco_mesh_compression'] })), 'draco.gltf'))
      .rejects.toThrow(/^draco\.gltf: it is Draco-compressed .* no decoder/);
  });

  it('a buffer in another file', async () => {
    await expect(loadGltfBytes(text(triangleDoc({ buffers: [{ byteLength: 36, uri: 'triangle.bin' }] })), 'external.gltf')).rejects.toThrow(/^external\.gltf: buffer 0 is in another file \('triangle\.bin'\)/);
  });

  it('a truncated .glb, a cut binary chunk, a buffer view outside its buffer', async () => {
    const fox = assetBytes('Fox.glb');
    await expect(loadGltfBytes(fox.slice(0, fox.byteLength - 1000), 'cut.glb')).rejects.toThrow(/^cut\.glb: the \.glb file is cut short: its header says \d+ bytes, the file has \d+/);
    // The header's length patched to the cut size: now the binary chunk runs past the end.
    const cut = fox.slice(0, fox.byteLength - 1000);
    new DataView(cut).setUint32(8, cut.byteLength, true);
    await expect(loadGltfBytes(cut, 'broken.glb')).rejects.toThrow(/^broken\.glb: the \.glb file is cut short: a chunk of \d+ bytes at byte \d+ runs past its end/);
    await expect(loadGltfBytes(glb(triangleDoc({ bufferViews: [{ buffer: 0, byteOffset: 24, byteLength: 36 }] })), 'view.glb')).rejects.toThrow(/^view\.glb: bufferView 0 lies outside its buffer/);
    await expect(loadGltfBytes(glb(triangleDoc({ buffers: [{ byteLength: 4096 }] })), 'short.glb')).rejects.toThrow(/^short\.glb: buffer 0 says 4096 bytes but the binary chunk holds 36/);
  });

  it('text that is not glTF, and glTF 1.0', async () => {
    await expect(loadGltfBytes(new TextEncoder().encode('{"joints": [').buffer as ArrayBuffer, 'notes.gltf')).rejects.toThrow(/^notes\.gltf: it is not a glTF file/);
    await expect(loadGltfBytes(new TextEncoder().encode('{"asset": {"version": "1.0"}}').buffer as ArrayBuffer, 'old.gltf')).rejects.toThrow(/^old\.gltf: it is glTF 1\.0; only glTF 2\.0 is read/);
  });
});
