// Skeg characters written as skinned, animated glTF and checked by others' implementations:
// Khronos' glTF-Validator (0 errors, 0 warnings) and three.js GLTFLoader + AnimationMixer,
// which must put every joint where Skeg put it at every sampled frame (within 1 mm).
import { readFileSync } from 'node:fs';
import { AnimationMixer, LoopOnce, Vector3, type Object3D, type SkinnedMesh } from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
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

/** Mean and largest distance from each point of `a` to the nearest vertex of `b` (a grid hash of b, cells of `h`). */
function nearestDistances(a: ArrayLike<number>, b: ArrayLike<number>, h: number): { mean: number; max: number } {
  const cells = new Map<string, number[]>();
  const key = (x: number, y: number, z: number) => `${Math.floor(x / h)},${Math.floor(y / h)},${Math.floor(z / h)}`;
  for (let i = 0; i < b.length; i += 3) {
    const k = key(b[i]!, b[i + 1]!, b[i + 2]!);
    (cells.get(k) ?? cells.set(k, []).get(k)!).push(i);
  }
  let sum = 0;
  let max = 0;
  for (let i = 0; i < a.length; i += 3) {
    let best = Infinity;
    for (let r = 1; best === Infinity && r < 50; r++) {
      const [cx, cy, cz] = [Math.floor(a[i]! / h), Math.floor(a[i + 1]! / h), Math.floor(a[i + 2]! / h)];
      for (let dx = -r; dx <= r; dx++) for (let dy = -r; dy <= r; dy++) for (let dz = -r; dz <= r; dz++) {
        for (const j of cells.get(`${cx + dx},${cy + dy},${cz + dz}`) ?? []) best = Math.min(best, Math.hypot(a[i]! - b[j]!, a[i + 1]! - b[j + 1]!, a[i + 2]! - b[j + 2]!));
      }
    }
    sum += best;
    max = Math.max(max, best);
  }
  return { mean: sum / (a.length / 3), max };
}

/** Skinned vertex positions of every SkinnedMesh under `root` (world space, as three.js draws them). */
function skinnedPositions(root: Object3D): Float32Array {
  const out: number[] = [];
  const v = new Vector3();
  root.updateMatrixWorld(true);
  root.traverse((o) => {
    const mesh = o as SkinnedMesh;
    if (!mesh.isSkinnedMesh) return;
    for (let i = 0; i < mesh.geometry.getAttribute('position').count; i++) out.push(...mesh.getVertexPosition(i, v).applyMatrix4(mesh.matrixWorld).toArray());
  });
  return Float32Array.from(out);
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
    const mesh = restBodyMesh(c.document)!;
    const glb = await skinnedGlb({ name, skeleton: skeletonOf(c), mesh, clips: [rec.clip] });
    const report = await validateGltf(glb);
    expect(report.messages).toEqual([]);
    expect(report.errors + report.warnings).toBe(0);
    const error = await playbackError(glb, rec, c.rig.jointNames);
    expect(error).toBeLessThan(1e-3);
    // The skinned body at the last frame (three.js, on the GPU's formula) against Skeg's own
    // body polygonised at that pose: how far each skinned vertex is from Skeg's surface.
    const gltf = await new GLTFLoader().parseAsync(glb.slice().buffer, '');
    const mixer = new AnimationMixer(gltf.scene);
    mixer.clipAction(gltf.animations[0]!).setLoop(LoopOnce, 1).play().clampWhenFinished = true;
    mixer.setTime((rec.positions.length - 1) / FPS);
    const skinned = skinnedPositions(gltf.scene);
    const { vertices } = c.polygonize();
    const cell = c.body.gridStats().cellSize;
    const gap = nearestDistances(skinned, c.body.positions().subarray(0, 3 * vertices), cell);
    console.log(`${name}: ${rec.positions.length} frames, ${glb.byteLength} bytes, joints within ${(error * 1000).toFixed(4)} mm in three.js; skinned body at the last frame: ${mesh.positions.length / 3} vertices, mean ${(gap.mean * 1000).toFixed(2)} mm (${(gap.mean / cell).toFixed(2)} cell), max ${(gap.max * 1000).toFixed(1)} mm from Skeg's body at that pose`);
    expect(gap.mean).toBeLessThan(cell);
    c.dispose();
  });
});

describe.each(['penguin', 'barbapapa', 'noseguy'])('%s: every kind of clip validates', (name) => {
  it('still, walk on the spot, keyframes and a recording of the last seconds of a drag: 0 errors, 0 warnings; the recording plays back within 1 mm', async () => {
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
        expect(error).toBeLessThan(1e-3);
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
