// Forward comes from where an imported humanoid's toes point, not from an axis convention:
// RobotExpressive (made facing +z) turned half a turn, as if modelled facing −z, walks towards
// −z, where its toes point (before: +z, backwards); a quarter turn walks along +x; the mapping's
// `facing` flips it. The real WASM build walks the real file's skeleton.
import { beforeAll, describe, expect, it } from 'vitest';
import { Character } from '../../web/src/character.js';
import { facingOf, humanoidGait, mapHumanoid } from '../../web/src/gltf/humanoid.js';
import { importedCharacter, remapCharacter } from '../../web/src/gltf/imported-character.js';
import type { SkeletonDocument } from '../../web/src/rig.js';
import { loadAsset } from '../support/gltf-assets.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

/** `skeleton` turned by `angle` radians about +y (from +z towards +x). */
function turned(skeleton: SkeletonDocument, angle: number): SkeletonDocument {
  const [c, s] = [Math.cos(angle), Math.sin(angle)];
  return { ...skeleton, joints: skeleton.joints.map((j) => ({ ...j, position: [c * j.position[0] + s * j.position[2], j.position[1], -s * j.position[0] + c * j.position[2]] as [number, number, number] })) };
}

/** Walks `steps` steps; the head's horizontal travel and the direction the left toes point. */
function walk(skeleton: SkeletonDocument, steps: number) {
  const map = mapHumanoid(skeleton);
  const gait = humanoidGait(skeleton, map);
  const c = Character.fromJSON({ name: 'robot', skeleton, body: { sources: [] }, gait });
  const h0 = c.state()!.head;
  for (let n = 0; n < steps; n++) {
    c.walk();
    c.gait!.finish();
  }
  const h = c.state()!.head;
  const [toe, foot] = [c.rig.jointPosition('Foot.L_end'), c.rig.jointPosition('Foot.L')];
  const out = { facing: map.facing, heading: gait.heading, stride: gait.stride!, travel: [h[0] - h0[0], h[2] - h0[2]], toes: [toe[0] - foot[0], toe[2] - foot[2]], steps: c.state()!.steps };
  c.dispose();
  return out;
}

describe('an imported humanoid walks where its toes point', () => {
  it('RobotExpressive as made (facing +z): no facing saved, the walk goes +z', async () => {
    const { rig } = await loadAsset('RobotExpressive.glb');
    expect(facingOf(rig.skeleton, ['Foot.L', 'Foot.R'], 'Head')).toBe(0);
    const w = walk(rig.skeleton, 2);
    expect(w.facing).toBeUndefined();
    expect(w.heading).toBeUndefined();
    expect(w.travel[1]).toBeCloseTo(w.stride, 6); // 2 steps: the head goes one stride
    expect(Math.abs(w.travel[0])).toBeLessThan(1e-6);
  });

  it.each([
    ['half a turn (modelled facing −z)', Math.PI, [0, -1]],
    ['a quarter turn (facing +x)', Math.PI / 2, [1, 0]],
    ['a quarter turn the other way (facing −x)', -Math.PI / 2, [-1, 0]],
  ])('turned %s: it walks forwards, towards its toes', async (_, angle, [dx, dz]) => {
    const { rig } = await loadAsset('RobotExpressive.glb');
    const w = walk(turned(rig.skeleton, angle), 2);
    console.log(`RobotExpressive turned ${(angle * 180 / Math.PI).toFixed(0)}°: facing ${w.facing?.toFixed(4)}, head travelled (${w.travel.map((v) => v.toFixed(4)).join(', ')}) m in 2 steps, toes point (${w.toes.map((v) => v.toFixed(3)).join(', ')})`);
    expect(w.facing).toBeCloseTo(angle, 12);
    expect(w.steps).toBe(2);
    // One stride (0.5 m) the way it faces, to 1 µm; and its toes still point that way.
    expect(w.travel[0]).toBeCloseTo(dx! * w.stride, 6);
    expect(w.travel[1]).toBeCloseTo(dz! * w.stride, 6);
    expect(w.toes[0]! * dx! + w.toes[1]! * dz!).toBeGreaterThan(0.05);
  });

  it('the mapping\'s facing flips the walk and is saved; a bad facing is refused', async () => {
    const asset = await loadAsset('RobotExpressive.glb');
    const { document } = importedCharacter(asset);
    expect(document.gltf.mapping.facing).toBeUndefined();
    const { document: flipped, summary } = remapCharacter(document, { ...document.gltf.mapping, facing: Math.PI });
    expect(flipped.gltf.mapping.facing).toBe(Math.PI);
    expect(flipped.gait!.heading).toBe(Math.PI);
    expect(summary).toBe('RobotExpressive: mapping edited; walks on Space (feet Foot.L / Foot.R, head Head, facing −z)');
    expect(() => remapCharacter(document, { ...document.gltf.mapping, facing: Number.NaN })).toThrow('RobotExpressive: facing must be a heading in radians within ±2π, got NaN');
    const back = remapCharacter(flipped, { ...flipped.gltf.mapping, facing: undefined }).document;
    expect(back.gait!.heading).toBeUndefined();
  });
});
