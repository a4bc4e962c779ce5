// The compact .glb (`compact: true`: KHR_mesh_quantization mesh, int16 rotations) checked by
// others' implementations like the float one: Khronos' glTF-Validator finds nothing, three.js
// GLTFLoader + AnimationMixer put every joint within 0.2 mm of Skeg's, and the quantised body,
// skinned by three.js, stays on the float body.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { Character, parseCharacter, type CharacterDocument } from '../../web/src/character.js';
import { exportCharacter } from '../../web/src/io/character-export.js';
import { skinnedGlb } from '../../web/src/io/skinned-gltf.js';
import { restBodyMesh } from '../../web/src/io/skinned-body.js';
import { loadSkeg } from '../support/wasm-node.js';
import { validateGltf } from '../support/gltf-check.js';
import { FPS, recordWalk, skeletonOf } from '../support/recording.js';
import { playbackError, skinnedBodyAt } from '../support/gltf-playback.js';

const NAMES = ['penguin', 'barbapapa', 'noseguy'];
const read = (name: string) => readFileSync(new URL(`../../public/characters/${name}.json`, import.meta.url), 'utf8');

/** The JSON chunk of a .glb. */
function gltfJson(glb: Uint8Array): { extensionsRequired?: string[]; accessors: { componentType: number; normalized?: boolean }[]; meshes: { primitives: { attributes: Record<string, number> }[] }[]; animations: { samplers: { output: number }[] }[] } {
  const length = new DataView(glb.buffer, glb.byteOffset).getUint32(12, true);
  return JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + length)));
}

// Measured (2-step walk, the log lines): joints within 0.066–0.084 mm (README: 0.09 mm), body mean
// 0.016–0.018 mm, max 0.036–0.051 mm (README: 0.05 mm); size 0.441–0.444 of the float file
// (README: under half). Asserted at 2–3× (the size at the claim).
const JOINT_ERROR = 2e-4;
const MEAN_BODY_GAP = 5e-5;
const MAX_BODY_GAP = 1.2e-4;
const MAX_RATIO = 0.5;

/** Two keyframes: the rest pose, and the head moved 7 cm forward and down by IK. */
function headNod(doc: CharacterDocument): Float32Array[] {
  const c = Character.fromJSON(doc);
  const poses = [Float32Array.from(c.rig.positions())];
  const [x, y, z] = c.rig.jointPosition(doc.gait!.head);
  c.rig.setGoal(doc.gait!.head, [x + 0.05, y - 0.03, z + 0.04]);
  for (let i = 0; i < 30; i++) c.rig.step();
  poses.push(Float32Array.from(c.rig.positions()));
  c.dispose();
  return poses;
}

const SHORT = 5122;
const BYTE = 5120;
const UNSIGNED_BYTE = 5121;

beforeAll(loadSkeg);

describe.each(NAMES)('%s as a compact .glb', (name) => {
  it('a walk and a keyframes clip: glTF-Validator finds nothing; the mesh and the rotations are small integers', async () => {
    const doc = parseCharacter(read(name));
    for (const motion of [{ kind: 'walk' as const, steps: 2 }, { kind: 'keyframes' as const, keyframes: headNod(doc) }]) {
      const { data } = await exportCharacter(doc, motion, { compact: true });
      const glb = data as Uint8Array;
      const report = await validateGltf(glb);
      expect(report.messages, `${name} ${motion.kind}`).toEqual([]);
      expect(report.errors + report.warnings).toBe(0);
      const json = gltfJson(glb);
      expect(json.extensionsRequired).toEqual(['KHR_mesh_quantization']);
      const attributes = json.meshes[0]!.primitives[0]!.attributes;
      const type = (a: number) => [json.accessors[a]!.componentType, json.accessors[a]!.normalized === true];
      expect(type(attributes.POSITION!)).toEqual([SHORT, true]);
      expect(type(attributes.NORMAL!)).toEqual([BYTE, true]);
      expect(type(attributes.WEIGHTS_0!)).toEqual([UNSIGNED_BYTE, true]);
      expect(type(attributes.COLOR_0!)).toEqual([UNSIGNED_BYTE, true]);
      // Every rotation track (all but the root's translation) in int16.
      const outputs = json.animations[0]!.samplers.map((s) => type(s.output));
      expect(outputs.filter(([t, n]) => t === SHORT && n)).toHaveLength(outputs.length - 1);
    }
  });

  it('three.js plays the compact walk: every joint within 0.2 mm of Skeg, the skinned body on the float one, under half the size', async () => {
    const c = Character.fromJSON(read(name));
    const rec = recordWalk(c);
    const input = { name, skeleton: skeletonOf(c), mesh: restBodyMesh(c.document)!, clips: [rec.clip] };
    const float = await skinnedGlb(input);
    const compact = await skinnedGlb({ ...input, compact: true });
    const error = await playbackError(compact, rec, c.rig.jointNames);
    expect(error).toBeLessThan(JOINT_ERROR);
    // The same vertices in the same order: skinned by three.js at the last frame, one against the other.
    const time = (rec.positions.length - 1) / FPS;
    const [a, b] = [await skinnedBodyAt(float, time), await skinnedBodyAt(compact, time)];
    expect(b.length).toBe(a.length);
    let sum = 0;
    let max = 0;
    for (let i = 0; i < a.length; i += 3) {
      const d = Math.hypot(a[i]! - b[i]!, a[i + 1]! - b[i + 1]!, a[i + 2]! - b[i + 2]!);
      sum += d;
      max = Math.max(max, d);
    }
    const mean = sum / (a.length / 3);
    const ratio = compact.byteLength / float.byteLength;
    console.log(`${name} compact: ${compact.byteLength} bytes vs ${float.byteLength} (${ratio.toFixed(3)}), joints within ${(error * 1000).toFixed(4)} mm; skinned body at the last frame: mean ${(mean * 1000).toFixed(3)} mm, max ${(max * 1000).toFixed(3)} mm from the float file's`);
    expect(mean).toBeLessThan(MEAN_BODY_GAP);
    expect(max).toBeLessThan(MAX_BODY_GAP);
    expect(ratio).toBeLessThan(MAX_RATIO);
    c.dispose();
  });
});
