// The animated export of an imported file made by others follows the rule of a Skeg character:
// saved keyframes (two or more) played by IK, else a walk of N steps, as a clip added to the
// file itself. Through the real WASM build, glTF-Validator and three.js GLTFLoader +
// AnimationMixer: the file validates with nothing to report, keeps its own clips, and plays the
// new clip with every joint where Skeg put it at each sampled frame.
import type { GLTF } from 'three/addons/loaders/GLTFLoader.js';
import { beforeAll, describe, expect, it } from 'vitest';
import { Character } from '../../web/src/character.js';
import { documentRoot, keyframesClip } from '../../web/src/anim/clips.js';
import { Rig } from '../../web/src/rig.js';
import { defaultChain, importedCharacter } from '../../web/src/gltf/imported-character.js';
import { animationGlb } from '../../web/src/viewer/animation-export.js';
import { riggedGlb } from '../../web/src/io/rigged-gltf.js';
import { SkinnedLook } from '../../web/src/viewer/skinned-look.js';
import type { ExportClip } from '../../web/src/io/node-plan.js';
import { gltfLoader, type RiggedGltf } from '../../web/src/gltf/load.js';
import { validateGltf } from '../support/gltf-check.js';
import { assetBytes, loadAsset } from '../support/gltf-assets.js';
import { asGltfText } from '../support/gltf-text.js';
import { worstJointError } from '../support/gltf-playback.js';
import { loadSkeg } from '../support/wasm-node.js';

const FPS = 30;
const STEPS = 4;
// Measured (the log lines): joints in three.js within 0.00031–0.00039 mm of Skeg's for the walks,
// 0.00019 mm for the Fox's keyframes, 0.00012 mm for the .gltf's pose (README: within 0.001 mm; the
// robot's keyframes measure 0.023 mm, nodes left without channels: see rigged-gltf.ts atRest). The
// hand at the end of its keyframes: 0.023 mm (robot), 0.0047 mm (Fox) from keyframe 3; at the start 0, 0.000033 mm.
const JOINT_ERROR = 1e-6;
const HAND_FIRST = 1e-7;
const HAND_LAST: Record<string, number> = { 'RobotExpressive.glb': 6e-5, 'Fox.glb': 1.2e-5 };

beforeAll(loadSkeg);

/** The character of asset `file` shown 1.2 m tall, its look, and the file's own clip names. */
async function imported(file: string): Promise<{ gltf: RiggedGltf; c: Character; look: SkinnedLook; own: string[] }> {
  const gltf = await loadAsset(file, { fitHeight: 1.2 });
  const c = Character.fromJSON(importedCharacter(gltf).document);
  const look = new SkinnedLook(gltf, {});
  return { gltf, c, look, own: gltf.gltf.animations.map((a) => a.name) };
}

/** `bytes` checked by glTF-Validator (nothing to report) and read back by three.js. */
async function validAndLoaded(bytes: Uint8Array): Promise<GLTF> {
  const check = await validateGltf(bytes);
  expect(check.messages).toEqual([]);
  expect(check.errors + check.warnings).toBe(0);
  return gltfLoader().parseAsync(bytes.slice().buffer, '');
}

/** Skeg's joint positions at each frame of `clip` (sampled on `c`'s skeleton, its root the document's). */
function clipJoints(c: Character, clip: ExportClip): Float32Array[] {
  const rig = Rig.fromJSON(c.document.skeleton);
  try {
    rig.setRoot(rig.jointNames[documentRoot(rig, c.document.skeleton)]!);
    const bones = rig.boneCount;
    return Array.from({ length: clip.roots.length / 3 }, (_, f) => {
      rig.setPose(clip.rotations.subarray(4 * bones * f, 4 * bones * (f + 1)), [clip.roots[3 * f]!, clip.roots[3 * f + 1]!, clip.roots[3 * f + 2]!]);
      return Float32Array.from(rig.positions());
    });
  } finally {
    rig.dispose();
  }
}

/** The walk of `steps` steps on a fresh character, driven as the walk clip drives it: joint positions per frame until it stands after the last step. */
function walkedJoints(c: Character, steps: number): Float32Array[] {
  const w = Character.fromJSON(c.document);
  try {
    const joints = [Float32Array.from(w.rig.positions())];
    let pressed = 0;
    for (let f = 1; f < 30 * FPS; f++) {
      if (pressed < steps && w.state()!.pending === 0) {
        w.walk();
        pressed++;
      }
      w.tick(1 / FPS);
      joints.push(Float32Array.from(w.rig.positions()));
      const s = w.state()!;
      if (s.steps === steps && s.phase === 'standing') return joints;
    }
    throw new Error('the walk did not end');
  } finally {
    w.dispose();
  }
}

describe.each([['RobotExpressive.glb', 'Palm2.L'], ['Fox.glb', 'b_LeftHand_011']])('%s: the animated export', (file, hand) => {
  it(`without keyframes, a walk of ${STEPS} steps: validates, keeps the file's clips, three.js plays it on Skeg's joints within 0.001 mm, the root ahead by ${STEPS}/2 strides`, async () => {
    const { gltf, c, look, own } = await imported(file);
    try {
      const { bytes, note } = await animationGlb(c, look, { steps: STEPS, fps: FPS });
      const joints = walkedJoints(c, STEPS);
      expect(note).toBe(`${file} with a walk of ${STEPS} steps as the clip 'walk ${STEPS} steps', ${joints.length} frames`);
      const out = await validAndLoaded(bytes);
      expect(out.animations.map((a) => a.name)).toEqual([...own, `walk ${STEPS} steps`]);
      expect(own).toHaveLength(file === 'RobotExpressive.glb' ? 14 : 3);
      expect(out.animations.at(-1)!.duration).toBeCloseTo((joints.length - 1) / FPS, 5);
      const worst = worstJointError(out, `walk ${STEPS} steps`, gltf.rig, joints, FPS, gltf.displayScale);
      // The root (the hips) walked forward: each step moves it half a stride.
      const root = c.rig.jointIndex(c.document.skeleton.root!);
      const [a, b] = [joints[0]!, joints.at(-1)!];
      const travel = Math.hypot(b[3 * root]! - a[3 * root]!, b[3 * root + 2]! - a[3 * root + 2]!);
      const stride = c.document.gait!.stride!;
      console.log(`${file}: walk ${STEPS} steps, ${joints.length} frames, ${bytes.byteLength} bytes; joints within ${(worst * 1000).toPrecision(2)} mm; root travel ${travel.toFixed(3)} m (stride ${stride} m, off by ${(Math.abs(travel - (STEPS / 2) * stride) / stride).toFixed(4)} stride)`);
      expect(worst).toBeLessThan(JOINT_ERROR);
      expect(Math.abs(travel - (STEPS / 2) * stride)).toBeLessThan(0.04 * stride);
      // Only skin joints the walk moves get tracks (gltf-animated-nodes.test.ts names them).
      const animated = new Set(out.animations.at(-1)!.tracks.map((t) => t.name.replace(/\.(position|quaternion)$/, '')));
      const driven = look.poseClip('count').nodes.length;
      console.log(`${file}: ${animated.size} of ${driven} joint nodes animated by the walk`);
      // Of the nodes SkinPoser drives, none get channels that the walk leaves at rest to float32
      // precision (rigged-gltf atRest), nor the robot's 15 bare `_end` nodes, which move no skin
      // (rigged-gltf carrierNodes; they made Blender split the clip): the robot 38 of its 43
      // joints (was 53 nodes, those 15 included), the Fox 18 of 24 (it has no such nodes).
      expect([animated.size, driven]).toEqual(file === 'RobotExpressive.glb' ? [37, 58] : [19, 24]);
    } finally {
      look.dispose();
      c.dispose();
    }
  });

  it('with 3 keyframes (the hand raised, then forward): the keyframes clip instead, same checks, ending on the last keyframe', async () => {
    const { gltf, c, look, own } = await imported(file);
    try {
      // Three poses as J saves them: rest, the hand dragged up, then forward.
      const keyframes = [Float32Array.from(c.rig.positions())];
      const start = c.rig.jointPosition(hand);
      for (const [dy, dz] of [[0.2, 0], [0.2, 0.2]] as const) {
        const goal = c.rig.setGoal(hand, [start[0], start[1] + dy, start[2] + dz], { chain: defaultChain(c.document, hand) });
        c.rig.solve({ maxSteps: 200, tolerance: 1e-5 });
        c.rig.removeGoal(goal);
        keyframes.push(Float32Array.from(c.rig.positions()));
      }
      const { bytes, note } = await animationGlb(c, look, { keyframes, secondsPerKeyframe: 0.5, steps: STEPS, fps: FPS });
      const { clip } = keyframesClip(c.document, keyframes, { fps: FPS, secondsPerKeyframe: 0.5 });
      const joints = clipJoints(c, clip);
      expect(note).toBe(`${file} with 3 keyframes as the clip 'keyframes', ${joints.length} frames`);
      // 0.5 s from each keyframe to the next at 30 fps, and 3 frames more until the last is reached (clips.ts).
      expect(joints.length).toBe(2 * 0.5 * FPS + 3);
      const out = await validAndLoaded(bytes);
      expect(out.animations.map((a) => a.name)).toEqual([...own, 'keyframes']);
      const worst = worstJointError(out, 'keyframes', gltf.rig, joints, FPS, gltf.displayScale);
      const hi = c.rig.jointIndex(hand);
      const miss = (p: Float32Array, k: Float32Array) => Math.hypot(p[3 * hi]! - k[3 * hi]!, p[3 * hi + 1]! - k[3 * hi + 1]!, p[3 * hi + 2]! - k[3 * hi + 2]!);
      const [first, last] = [miss(joints[0]!, keyframes[0]!), miss(joints.at(-1)!, keyframes[2]!)];
      console.log(`${file}: 3 keyframes, ${joints.length} frames; joints within ${(worst * 1000).toPrecision(2)} mm; the hand ${(first * 1000).toPrecision(2)} mm from keyframe 1 at the start, ${(last * 1000).toPrecision(2)} mm from keyframe 3 at the end`);
      expect(worst).toBeLessThan(JOINT_ERROR);
      expect(first).toBeLessThan(HAND_FIRST);
      expect(last).toBeLessThan(HAND_LAST[file]!);
      expect(miss(keyframes[0]!, keyframes[2]!)).toBeGreaterThan(0.1);
    } finally {
      look.dispose();
      c.dispose();
    }
  });
});

describe('an imported file that cannot walk', () => {
  it('without keyframes or a walk, the current pose; at rest, no clip is added (nothing moved)', async () => {
    const gltf = await loadAsset('Fox.glb', { fitHeight: 1.2 });
    const { gait: _, ...document } = importedCharacter(gltf).document;
    const c = Character.fromJSON(document);
    const look = new SkinnedLook(gltf, {});
    try {
      expect(c.gait).toBeNull();
      const { bytes, note } = await animationGlb(c, look, { keyframes: [Float32Array.from(c.rig.positions())] });
      // Unposed, every node is at its rest transform: a clip would have no channels.
      expect(note).toBe('Fox.glb at rest: nothing moved, so no clip was added');
      const out = await validAndLoaded(bytes);
      expect(out.animations.map((a) => a.name)).toEqual(gltf.gltf.animations.map((a) => a.name));
    } finally {
      look.dispose();
      c.dispose();
    }
  });
});

describe('an imported .gltf (its buffers and images embedded)', () => {
  it('goes back out as a valid .glb with the clip added to its own', async () => {
    const { c, look, own } = await imported('Fox.glb');
    try {
      const text = new TextEncoder().encode(await asGltfText(assetBytes('Fox.glb')));
      expect(text[0]).toBe('{'.charCodeAt(0));
      // The pose clip with one node turned a little (any node moved makes a clip).
      const clip = look.poseClip('Skeg pose');
      const hips = clip.rotations.subarray(8, 12); // the third node's
      hips.set([hips[0]! + 0.01, hips[1]!, hips[2]!, hips[3]!]);
      const norm = Math.hypot(...hips);
      for (let i = 0; i < 4; i++) hips[i] = hips[i]! / norm;
      const out = await validAndLoaded(await riggedGlb(text, [clip]));
      expect(out.animations.map((a) => a.name)).toEqual([...own, 'Skeg pose']);
      expect(out.animations.at(-1)!.tracks.map((t) => t.name)).toHaveLength(2);
    } finally {
      look.dispose();
      c.dispose();
    }
  });
});
