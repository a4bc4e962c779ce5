// Skeg characters written as skinned, animated glTF and checked by others' implementations:
// Khronos' glTF-Validator (0 errors, 0 warnings) and three.js GLTFLoader + AnimationMixer,
// which must put every joint where Skeg put it at every sampled frame (README: within 0.0001 mm).
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { Character, parseCharacter } from '../../web/src/character.js';
import { exportCharacter } from '../../web/src/io/character-export.js';
import { PoseRecorder } from '../../web/src/anim/pose-recorder.js';
import { documentRoot } from '../../web/src/anim/clips.js';
import { skinnedGlb } from '../../web/src/io/skinned-gltf.js';
import { restBodyMesh } from '../../web/src/io/skinned-body.js';
import { planNodes } from '../../web/src/io/node-plan.js';
import { loadSkeg } from '../support/wasm-node.js';
import { validateGltf } from '../support/gltf-check.js';
import { FPS, recordWalk, skeletonOf } from '../support/recording.js';
import { nearestDistances, playbackError, skinnedBodyAt } from '../support/gltf-playback.js';

const read = (name: string) => readFileSync(new URL(`../../public/characters/${name}.json`, import.meta.url), 'utf8');

beforeAll(loadSkeg);

// Measured (the log lines): joints within 0.000069–0.000090 mm (walks and recordings); the skinned
// body's mean gap 0.21, 0.14, 0.03 of a cell (README: 0.6–4.7 mm, 0.03–0.21 of a cell). Bounds at 2–3×.
const JOINT_ERROR = 3e-7;
const BODY_GAP_CELLS: Record<string, number> = { penguin: 0.4, barbapapa: 0.3, noseguy: 0.08 };

describe.each(['penguin', 'barbapapa', 'noseguy'])('%s as a skinned, animated glTF', (name) => {
  it('a walk of 2 steps: glTF-Validator finds nothing, three.js plays every joint back within 0.0003 mm', async () => {
    const c = Character.fromJSON(read(name));
    (globalThis as { self?: unknown }).self ??= globalThis;
    const rec = recordWalk(c);
    const mesh = restBodyMesh(c.document)!;
    const glb = await skinnedGlb({ name, skeleton: skeletonOf(c), mesh, clips: [rec.clip] });
    const report = await validateGltf(glb);
    expect(report.messages).toEqual([]);
    expect(report.errors + report.warnings).toBe(0);
    const error = await playbackError(glb, rec, c.rig.jointNames);
    expect(error).toBeLessThan(JOINT_ERROR);
    // The skinned body at the last frame (three.js, on the GPU's formula) against Skeg's own
    // body polygonised at that pose: how far each skinned vertex is from Skeg's surface.
    const skinned = await skinnedBodyAt(glb, (rec.positions.length - 1) / FPS);
    const { vertices } = c.polygonize();
    const cell = c.body.gridStats().cellSize;
    const gap = nearestDistances(skinned, c.body.positions().subarray(0, 3 * vertices), cell);
    console.log(`${name}: ${rec.positions.length} frames, ${glb.byteLength} bytes, joints within ${(error * 1000).toPrecision(2)} mm in three.js; skinned body at the last frame: ${mesh.positions.length / 3} vertices, mean ${(gap.mean * 1000).toFixed(2)} mm (${(gap.mean / cell).toFixed(2)} cell), max ${(gap.max * 1000).toFixed(1)} mm from Skeg's body at that pose`);
    expect(gap.mean / cell).toBeLessThan(BODY_GAP_CELLS[name]!);
    c.dispose();
  });
});

describe.each(['penguin', 'barbapapa', 'noseguy'])('%s: every kind of clip validates', (name) => {
  it('still, walk on the spot, keyframes and a recording of the last seconds of a drag: 0 errors, 0 warnings; the recording plays back within 0.0003 mm', async () => {
    const doc = parseCharacter(read(name));
    const c = Character.fromJSON(doc);
    const first = Float32Array.from(c.rig.positions());
    const joint = doc.gait!.head;
    const start = c.rig.jointPosition(joint);
    // 12 s of dragging the head around at 60 Hz, one elementary move per frame; the recorder keeps the last 10 s at 30 fps.
    const recorder = new PoseRecorder(10, 30);
    recorder.reset(documentRoot(c.rig, doc.skeleton));
    const positions: Float32Array[] = [];
    const id = c.rig.setGoal(joint, start);
    for (let f = 0; f < 720; f++) {
      const t = f / 60;
      c.rig.setGoalTarget(id, [start[0] + 0.05 * Math.sin(t), start[1] - 0.03 * (1 - Math.cos(t)), start[2] + 0.04 * Math.sin(2 * t)]);
      c.rig.step();
      const before = recorder.taken;
      recorder.record(c.rig, 1 / 60);
      if (recorder.taken > before) positions.push(Float32Array.from(c.rig.positions()));
    }
    const last = Float32Array.from(c.rig.positions());
    c.dispose();
    const recording = recorder.clip();
    expect(recording.roots.length / 3).toBe(300);
    // 12 s at 30 fps, plus the frame sampled at once when recording starts.
    expect(recorder.taken).toBe(361);
    const kept = positions.slice(-300);
    for (const motion of [{ kind: 'pose' as const }, { kind: 'walk' as const, steps: 2, inPlace: true }, { kind: 'keyframes' as const, keyframes: [first, last] }, { kind: 'clip' as const, clip: recording }]) {
      const { data } = await exportCharacter(doc, motion);
      const report = await validateGltf(data as Uint8Array);
      expect(report.messages, `${name} ${motion.kind}`).toEqual([]);
      expect(report.errors + report.warnings).toBe(0);
      if (motion.kind === 'clip') {
        const error = await playbackError(data as Uint8Array, { clip: recording, positions: kept }, doc.skeleton.joints.map((j) => j.name));
        console.log(`${name}: the recording (${kept.length} frames) plays back with joints within ${(error * 1000).toPrecision(2)} mm in three.js`);
        expect(error).toBeLessThan(JOINT_ERROR);
      }
    }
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
