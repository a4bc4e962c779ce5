// An export never writes an empty clip: a still pose of a file whose nodes are all at rest (a
// two-joint rig, unposed) adds no animation, and the file validates with nothing to report.
// Before, the animation was written without channels (glTF-Validator: EMPTY_ENTITY).
import { Document, WebIO } from '@gltf-transform/core';
import { describe, expect, it } from 'vitest';
import { riggedGlb } from '../../web/src/io/rigged-gltf.js';
import { validateGltf } from '../support/gltf-check.js';

/** A two-joint skinned .glb: a root joint, a child 1 m above, a triangle weighted to both. */
async function twoJointGlb(): Promise<Uint8Array> {
  const doc = new Document();
  const buffer = doc.createBuffer();
  const root = doc.createNode('root');
  const tip = doc.createNode('tip').setTranslation([0, 1, 0]);
  root.addChild(tip);
  const inverseBinds = doc.createAccessor().setType('MAT4').setBuffer(buffer)
    .setArray(new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1]));
  const skin = doc.createSkin('skin').addJoint(root).addJoint(tip).setInverseBindMatrices(inverseBinds);
  const prim = doc.createPrimitive()
    .setAttribute('POSITION', doc.createAccessor().setType('VEC3').setBuffer(buffer).setArray(new Float32Array([0, 0, 0, 0.2, 0, 0, 0, 1, 0])))
    .setAttribute('JOINTS_0', doc.createAccessor().setType('VEC4').setBuffer(buffer).setArray(new Uint8Array([0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0])))
    .setAttribute('WEIGHTS_0', doc.createAccessor().setType('VEC4').setBuffer(buffer).setArray(new Float32Array([1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0])));
  const body = doc.createNode('body').setMesh(doc.createMesh('body').addPrimitive(prim)).setSkin(skin);
  doc.createScene('scene').addChild(root).addChild(body);
  return new WebIO().writeBinary(doc);
}

describe('an export of a still pose at rest', () => {
  it('adds no animation, and the file validates with 0 errors and 0 warnings', async () => {
    const source = await twoJointGlb();
    expect((await validateGltf(source)).messages).toEqual([]);
    // The pose clip as the app makes it: one frame, every node where it rests.
    const clip = { name: 'Skeg pose', fps: 30, nodes: [0, 1], translations: new Float32Array([0, 0, 0, 0, 1, 0]), rotations: new Float32Array([0, 0, 0, 1, 0, 0, 0, 1]) };
    const out = await riggedGlb(source, [clip]);
    const check = await validateGltf(out);
    expect(check.messages).toEqual([]);
    expect(check.errors + check.warnings).toBe(0);
    const written = await new WebIO().readBinary(out);
    expect(written.getRoot().listAnimations().map((a) => a.getName())).toEqual([]);
    // A pose that moves the tip is written, with its two channels (translation, rotation).
    const moved = await riggedGlb(source, [{ ...clip, rotations: new Float32Array([0, 0, Math.SQRT1_2, Math.SQRT1_2, 0, 0, 0, 1]) }]);
    expect((await validateGltf(moved)).messages).toEqual([]);
    const animations = (await new WebIO().readBinary(moved)).getRoot().listAnimations();
    expect(animations.map((a) => [a.getName(), a.listChannels().length])).toEqual([['Skeg pose', 2]]);
  });
});
