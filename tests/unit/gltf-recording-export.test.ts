// The viewer's recording of an imported file made by others (dragged by IK, then one of its own
// clips played), exported as the file itself with the recording added as a clip: it validates
// with nothing to report, keeps the file's meshes, materials, morph targets, skins and clips, and
// three.js plays the recording with every joint where Skeg put it at each recorded frame. The
// export leaves the pose on screen as it was.
import type { GLTF } from 'three/addons/loaders/GLTFLoader.js';
import { gltfLoader } from '../../web/src/gltf/load.js';
import { Vector3 } from 'three';
import { beforeAll, describe, expect, it } from 'vitest';
import { Character } from '../../web/src/character.js';
import { documentRoot } from '../../web/src/anim/clips.js';
import { PoseRecorder } from '../../web/src/anim/pose-recorder.js';
import { defaultChain, importedCharacter } from '../../web/src/gltf/imported-character.js';
import { animationGlb } from '../../web/src/viewer/animation-export.js';
import { DEFAULT_SETTINGS } from '../../web/src/viewer/settings.js';
import { SkinnedLook } from '../../web/src/viewer/skinned-look.js';
import { validateGltf } from '../support/gltf-check.js';
import { assetBytes, loadAsset } from '../support/gltf-assets.js';
import { carrierNodes, worstJointError } from '../support/gltf-playback.js';
import { loadSkeg } from '../support/wasm-node.js';

const FPS = 30;
const DRAG_FRAMES = 60;
const PLAY_FRAMES = 30;
// Measured (the log line): the Fox's joints within 0.00072 mm of Skeg's (README: 0.001 mm), the
// robot's 0.00036 mm. Compared: the joints placed by nodes that move the skin (carrierNodes); a
// bare chain end (the robot's LowerLeg.R_end, no skin joint) gets no channels, and Skeg's joint
// there lands 0.0039 mm from its still node, which nothing drawn follows.
const JOINT_ERROR = 2e-6;
/** What each file holds, as GLTFLoader reads it. */
const HOLDS: Record<string, Record<string, number>> = {
  'Fox.glb': { meshes: 1, primitives: 1, morphTargets: 0, skins: 1, materials: 1, textures: 1, animations: 3 },
  'RobotExpressive.glb': { meshes: 14, primitives: 19, morphTargets: 9, skins: 2, materials: 3, textures: 0, animations: 14 },
};

beforeAll(loadSkeg);

/** What a file holds, counted as GLTFLoader read it. */
function contents(gltf: GLTF): Record<string, number> {
  const json = gltf.parser.json as { meshes?: { primitives: { targets?: unknown[] }[] }[]; skins?: unknown[]; materials?: unknown[]; textures?: unknown[]; animations?: unknown[] };
  return {
    meshes: json.meshes?.length ?? 0,
    primitives: (json.meshes ?? []).reduce((n, m) => n + m.primitives.length, 0),
    morphTargets: (json.meshes ?? []).reduce((n, m) => n + m.primitives.reduce((k, p) => k + (p.targets?.length ?? 0), 0), 0),
    skins: json.skins?.length ?? 0,
    materials: json.materials?.length ?? 0,
    textures: json.textures?.length ?? 0,
    animations: json.animations?.length ?? 0,
  };
}

/** World positions of the file's joint nodes (where the display shows them). */
function shown(look: SkinnedLook): number[] {
  look.object.updateMatrixWorld(true);
  return look.imported.rig.joints.flatMap((j) => j.nodes.flatMap((n) => n.getWorldPosition(new Vector3()).toArray()));
}

describe.each([['Fox.glb', 'b_LeftHand_011', 'Walk'], ['RobotExpressive.glb', 'Palm2.L', 'Walking']])('%s: the recording exported', (file, dragged, clipName) => {
  it('validates with 0 errors and 0 warnings, keeps what the file holds, and three.js plays the recording on Skeg\'s joints within 0.002 mm', async () => {
    const imported = await loadAsset(file, { fitHeight: 1.2 });
    const c = Character.fromJSON(importedCharacter(imported).document);
    const look = new SkinnedLook(imported, {});
    const recorder = new PoseRecorder(10, FPS);
    recorder.reset(documentRoot(c.rig, c.document.skeleton));
    const settings = { ...DEFAULT_SETTINGS, showBody: true };
    const joints: Float32Array[] = [];
    const frame = () => {
      look.update(c, settings);
      recorder.record(c.rig, 1 / FPS);
      joints.push(Float32Array.from(c.rig.positions()));
    };
    try {
      // A drag as the pointer makes it: one goal on the hand with its default chain, moved each frame.
      const start = c.rig.jointPosition(dragged);
      const goal = c.rig.setGoal(dragged, start, { chain: defaultChain(c.document, dragged) });
      for (let f = 0; f < DRAG_FRAMES; f++) {
        const t = f / DRAG_FRAMES;
        c.rig.setGoalTarget(goal, [start[0] + 0.1 * Math.sin(2 * Math.PI * t), start[1] + 0.25 * t, start[2] + 0.15 * t]);
        c.rig.solve({ maxSteps: 20, tolerance: 1e-4 });
        frame();
      }
      c.rig.clearGoals();
      // Then one of the file's clips plays (the root travels with it); it is still playing at the export.
      look.play(clipName, c);
      for (let f = 0; f < PLAY_FRAMES; f++) {
        look.advance(c, 1 / FPS);
        frame();
      }
      expect(recorder.length).toBe(DRAG_FRAMES + PLAY_FRAMES);
      const dragMoved = Math.hypot(...[0, 1, 2].map((k) => joints[DRAG_FRAMES - 1]![3 * c.rig.jointIndex(dragged) + k]! - joints[0]![3 * c.rig.jointIndex(dragged) + k]!));
      expect(dragMoved).toBeGreaterThan(0.1);

      const before = shown(look);
      const { bytes, note } = await animationGlb(c, look, { recording: recorder.clip() });
      expect(shown(look)).toEqual(before);
      expect(note).toContain(`'last 10 s', ${DRAG_FRAMES + PLAY_FRAMES} frames`);

      const check = await validateGltf(bytes);
      expect(check.messages).toEqual([]);
      expect(check.errors + check.warnings).toBe(0);

      const out = await gltfLoader().parseAsync(bytes.slice().buffer, '');
      const source = await gltfLoader().parseAsync(assetBytes(file), '');
      const had = contents(source);
      expect(contents(out)).toEqual({ ...had, animations: had.animations + 1 });
      expect(had).toEqual(HOLDS[file]);
      expect(out.animations.map((a) => a.name)).toEqual([...source.animations.map((a) => a.name), 'last 10 s']);
      expect(out.animations.at(-1)!.duration).toBeCloseTo((DRAG_FRAMES + PLAY_FRAMES - 1) / FPS, 5);

      const carriers = carrierNodes(out);
      const compared = imported.rig.joints.filter((j) => carriers.has(j.identities[0]!.index)).length;
      const worst = worstJointError(out, 'last 10 s', imported.rig, joints, FPS, imported.displayScale, carriers);
      const bare = worstJointError(out, 'last 10 s', imported.rig, joints, FPS, imported.displayScale);
      console.log(`${file}: ${bytes.byteLength} bytes (source ${assetBytes(file).byteLength}), ${joints.length} frames, ${JSON.stringify(had)}; ${compared} of ${imported.rig.joints.length} joints on nodes that move the skin within ${(worst * 1000).toPrecision(2)} mm (1.2 m tall); all joints within ${(bare * 1000).toPrecision(2)} mm`);
      expect(compared).toBeGreaterThan(imported.rig.joints.length * 0.7);
      expect(bare).toBeLessThan(1e-5);
      expect(worst).toBeLessThan(JOINT_ERROR);
    } finally {
      look.dispose();
      c.dispose();
    }
  });
});

describe('a recording that does not fit', () => {
  it('made on another skeleton: a clear error, and the nodes stay as they were', async () => {
    const imported = await loadAsset('Fox.glb', { fitHeight: 1.2 });
    const c = Character.fromJSON(importedCharacter(imported).document);
    const look = new SkinnedLook(imported, {});
    try {
      const before = shown(look);
      const bad = { name: 'last 10 s', fps: FPS, rotations: new Float32Array(2 * 4 * 3), roots: new Float32Array(2 * 3) };
      expect(() => look.recordingClip(c, bad)).toThrow(/has 3 bones a frame; this character has \d+: it was made on another character/);
      expect(() => look.recordingClip(c, { ...bad, rotations: new Float32Array(0), roots: new Float32Array(0) })).toThrow(/has no frames/);
      expect(shown(look)).toEqual(before);
    } finally {
      look.dispose();
      c.dispose();
    }
  });
});
