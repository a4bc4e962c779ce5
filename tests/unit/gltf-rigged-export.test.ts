// Imported files made by others, posed in Skeg and written back with the pose as a clip: the
// result passes glTF-Validator with nothing to report (RobotExpressive.glb's own faults fixed),
// keeps the file's clips, and three.js plays the new clip with every joint where Skeg put it.
import type { Vector3 } from 'three';
import { beforeAll, describe, expect, it } from 'vitest';
import { Rig } from '../../web/src/rig.js';
import { gltfLoader, loadRiggedGltf } from '../../web/src/gltf/load.js';
import { SkinPoser } from '../../web/src/gltf/skin-pose.js';
import { mapHumanoid, poseRoot } from '../../web/src/gltf/humanoid.js';
import { riggedGlb, type RiggedExportReport } from '../../web/src/io/rigged-gltf.js';
import { validateGltf } from '../support/gltf-check.js';
import { loadSkeg } from '../support/wasm-node.js';
import { assetBytes } from '../support/gltf-assets.js';
import { skinnedWorld, worstJointError } from '../support/gltf-playback.js';

const FPS = 30;
const FRAMES = 12;
// Errors × the character's height, measured (the log line): joints 1.6e-7 (Fox), 2.9e-7 (robot); the
// compact file's int16 rotations 8.9e-5, 7.0e-5; the skin 1.1e-7, 2.6e-7. Asserted at 2–3×.
const JOINT_ERROR = 8e-7;
const COMPACT_JOINT_ERROR = 2e-4;
const SKIN_ERROR = 7e-7;

beforeAll(loadSkeg);

describe.each([['Fox.glb', 'b_LeftHand_011'], ['RobotExpressive.glb', 'Palm2.L']])('%s posed and written back', (file, dragged) => {
  it('validates with 0 errors and 0 warnings, keeps its clips, and three.js plays the pose clip on Skeg\'s joints', async () => {
    const bytes = new Uint8Array(assetBytes(file));
    const imported = await loadRiggedGltf(bytes.slice().buffer, file);
    const root = poseRoot(imported.rig.skeleton, mapHumanoid(imported.rig.skeleton));
    const rig = Rig.fromJSON({ ...imported.rig.skeleton, root });
    const poser = new SkinPoser(imported.rig);
    const size = Math.max(...imported.rig.skeleton.joints.map((j) => j.position[1]));
    const nodes = poser.fileNodes;
    const translations = new Float32Array(FRAMES * nodes.length * 3);
    const rotations = new Float32Array(FRAMES * nodes.length * 4);
    const joints: Float32Array[] = [];
    const start = rig.jointPosition(dragged);
    let firstSkin: Vector3[] = [];
    for (let f = 0; f < FRAMES; f++) {
      rig.setGoal(dragged, [start[0], start[1] + (0.15 * size * f) / FRAMES, start[2] + (0.05 * size * f) / FRAMES]);
      rig.solve({ maxSteps: 20, tolerance: 1e-4 * size });
      poser.apply(rig.boneRotations(), rig.positions());
      poser.capture(translations, rotations, f);
      joints.push(Float32Array.from(rig.positions()));
      if (f === FRAMES - 1) firstSkin = skinnedWorld(imported.gltf.scene);
    }
    const report: RiggedExportReport = { rootedMeshes: 0, normalisedVertices: 0 };
    const glb = await riggedGlb(bytes, [{ name: 'Skeg pose', fps: FPS, nodes, translations, rotations }], report);
    const check = await validateGltf(glb);
    expect(check.messages).toEqual([]);
    expect(check.errors + check.warnings).toBe(0);
    expect(report).toEqual(file === 'RobotExpressive.glb' ? { rootedMeshes: 2, normalisedVertices: 752 } : { rootedMeshes: 0, normalisedVertices: 0 });

    const out = await gltfLoader().parseAsync(glb.slice().buffer, '');
    expect(out.animations.map((a) => a.name)).toEqual([...imported.gltf.animations.map((a) => a.name), 'Skeg pose']);
    const worst = worstJointError(out, 'Skeg pose', imported.rig, joints, FPS);
    // Compact: the added clip's rotations in int16, the file's own meshes and clips as they were.
    const compact = await riggedGlb(bytes, [{ name: 'Skeg pose', fps: FPS, nodes, translations, rotations }], undefined, { compact: true });
    expect((await validateGltf(compact)).messages).toEqual([]);
    const compactOut = await gltfLoader().parseAsync(compact.slice().buffer, '');
    expect(compactOut.animations.map((a) => a.name)).toEqual([...imported.gltf.animations.map((a) => a.name), 'Skeg pose']);
    const compactWorst = worstJointError(compactOut, 'Skeg pose', imported.rig, joints, FPS);
    expect(compactWorst).toBeLessThan(COMPACT_JOINT_ERROR * size);
    expect(compact.byteLength).toBeLessThan(glb.byteLength);
    // The skin at the last frame, in the written file, where it was in the imported one.
    const skin = skinnedWorld(out.scene);
    expect(skin.length).toBe(firstSkin.length);
    const skinError = Math.max(...skin.map((v, i) => v.distanceTo(firstSkin[i]!)));
    console.log(`${file}: ${glb.byteLength} bytes (source ${bytes.byteLength}), ${nodes.length} nodes animated, joints within ${(worst / size).toExponential(1)} × height (compact: ${compact.byteLength} bytes, ${(compactWorst / size).toExponential(1)}), skin within ${(skinError / size).toExponential(1)} × height; ${JSON.stringify(report)}`);
    expect(worst).toBeLessThan(JOINT_ERROR * size);
    expect(skinError).toBeLessThan(SKIN_ERROR * size);
    rig.dispose();
  });
});
