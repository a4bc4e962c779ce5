// BVH export read back by another implementation (three.js BVHLoader + AnimationMixer): every
// joint at every frame within 0.05 mm of where Skeg put it, in metres and in centimetres (README:
// 0.03 mm; measured 0.016–0.022 mm, the log lines).
import { readFileSync } from 'node:fs';
import { AnimationMixer, Group, LoopOnce, Vector3 } from 'three';
import { BVHLoader } from 'three/addons/loaders/BVHLoader.js';
import { beforeAll, describe, expect, it } from 'vitest';
import { Character } from '../../web/src/character.js';
import { bvhText } from '../../web/src/io/bvh.js';
import { loadSkeg } from '../support/wasm-node.js';
import { FPS, record, skeletonOf } from '../support/recording.js';

const read = (name: string) => readFileSync(new URL(`../../public/characters/${name}.json`, import.meta.url), 'utf8');

beforeAll(loadSkeg);

describe.each(['penguin', 'barbapapa', 'noseguy'])('%s as BVH', (name) => {
  it.each([1, 100])('a walk of 2 steps and a drag, %i units per metre: BVHLoader plays every joint back within 0.05 mm', (unitsPerMetre) => {
    const c = Character.fromJSON(read(name));
    const head = c.rig.jointPosition(c.document.gait!.head);
    const rec = record(c, 'walk', 60, (f) => {
      if (f === 0 || f === 2) c.walk();
      if (f < 45) c.tick(1 / FPS);
      else {
        // Then a drag of the head to the side, a step of the solver per frame.
        c.rig.setGoal(c.document.gait!.head, [head[0] + 0.004 * (f - 44), head[1], head[2] + c.document.gait!.stride! ]);
        c.rig.step();
      }
    });
    const text = bvhText(skeletonOf(c), rec.clip, { unitsPerMetre });
    expect(text).toMatch(/^HIERARCHY\nROOT \S+\n\{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n/);
    expect(text).toContain(`Frames: ${rec.positions.length}\nFrame Time: 0.033333\n`);
    const { skeleton, clip } = new BVHLoader().parse(text);
    const scene = new Group();
    scene.add(skeleton.bones[0]!);
    const mixer = new AnimationMixer(scene);
    mixer.clipAction(clip).setLoop(LoopOnce, 1).play().clampWhenFinished = true;
    const bones = c.rig.jointNames.map((j) => skeleton.getBoneByName(j)!);
    const w = new Vector3();
    let worst = 0;
    for (const [f, p] of rec.positions.entries()) {
      mixer.setTime(f / FPS);
      scene.updateMatrixWorld(true);
      for (const [j, bone] of bones.entries()) {
        bone.getWorldPosition(w).divideScalar(unitsPerMetre);
        worst = Math.max(worst, Math.hypot(w.x - p[3 * j]!, w.y - p[3 * j + 1]!, w.z - p[3 * j + 2]!));
      }
    }
    console.log(`${name} BVH, ${unitsPerMetre} per metre: ${rec.positions.length} frames, ${text.length} bytes, largest joint error ${(worst * 1000).toPrecision(3)} mm`);
    expect(worst).toBeLessThan(5e-5);
    c.dispose();
  });
});
