// The builder's model (web/src/build/): every edit returns a document that the real WASM build
// accepts as a character file, mirrors onto the twin, leaves its input untouched, and refuses
// bad edits with a message; templates load and walk.
import { beforeAll, describe, expect, it } from 'vitest';
import { Character, type CharacterDocument } from '../../web/src/index.js';
import { BuildError, MAX_JOINTS, ballsOf, capsuleOf, draft, hasCapsules, radiusOf } from '../../web/src/build/document.js';
import { addJoint, deleteJoint, moveJoint, setCapsules, setRadius } from '../../web/src/build/edit.js';
import { markFeet, markFront, markHead } from '../../web/src/build/gait-marks.js';
import { blendOf, colorOf, setBlend, setColor } from '../../web/src/build/parts.js';
import { TEMPLATE_NAMES, template } from '../../web/src/build/templates.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

/** Builds the document in WASM (throws its validation message) and returns its triangle count. */
function valid(doc: CharacterDocument): number {
  const c = Character.fromJSON(JSON.stringify(doc));
  try {
    return c.polygonize().triangles;
  } finally {
    c.dispose();
  }
}

const joint = (doc: CharacterDocument, name: string) => doc.skeleton.joints.find((j) => j.name === name);

describe('build edits', () => {
  it('grows a mirrored pair of children from a middle joint, named .L/.R, each a valid file', () => {
    const start = template('one bone');
    const before = JSON.stringify(start);
    const { doc, names } = addJoint(start, 'hip', [0.12, 0.25, 0.02]);
    expect(JSON.stringify(start)).toBe(before); // the input is untouched
    expect(names).toEqual(['joint1.L', 'joint1.R']);
    expect(joint(doc, 'joint1.R')!.position).toEqual([-0.12, 0.25, 0.02]);
    expect(doc.skeleton.bones).toContainEqual(['hip', 'joint1.R']);
    expect(valid(doc)).toBeGreaterThan(500);
    // A child of a sided joint stays on its side, and its twin goes under the parent's twin.
    const next = addJoint(doc, 'joint1.R', [-0.13, 0.04, 0.05]);
    expect(next.names).toEqual(['joint2.R', 'joint2.L']);
    expect(next.doc.skeleton.bones).toContainEqual(['joint1.L', 'joint2.L']);
    expect(valid(next.doc)).toBeGreaterThan(500);
  });

  it('snaps a child near the middle plane onto it (one joint), or makes one joint without mirror', () => {
    const start = template('one bone');
    const mid = addJoint(start, 'chest', [0.015, 1.0, 0]);
    expect(mid.names).toEqual(['joint1']);
    expect(joint(mid.doc, 'joint1')!.position).toEqual([0, 1, 0]);
    const single = addJoint(start, 'hip', [0.2, 0.3, 0], { mirror: false });
    expect(single.names).toEqual(['joint1']);
    expect(single.doc.skeleton.joints).toHaveLength(3);
  });

  it('moves a joint in the rest pose with its twin, carrying its ball and capsules', () => {
    const { doc } = addJoint(setCapsules(template('one bone'), true), 'hip', [0.12, 0.25, 0]);
    const moved = moveJoint(doc, 'joint1.L', [0.2, 0.1, 0.05]);
    expect(joint(moved, 'joint1.R')!.position).toEqual([-0.2, 0.1, 0.05]);
    const d = draft(moved);
    expect(ballsOf(d, 'joint1.R')).toHaveLength(1);
    expect(capsuleOf(d, 'hip', 'joint1.R')).toBeGreaterThanOrEqual(0);
    expect(hasCapsules(d)).toBe(true);
    // A middle joint stays on the middle plane while mirroring.
    expect(joint(moveJoint(moved, 'chest', [0.1, 0.8, 0]), 'chest')!.position).toEqual([0, 0.8, 0]);
    expect(valid(moved)).toBeGreaterThan(500);
  });

  it("carries a built-in character's other sources with the joints they hang on (the penguin's eyes)", () => {
    const penguin = template('penguin');
    const eye = (doc: CharacterDocument) => doc.body.sources.find((s) => s.group === 'eyes')!.center!;
    const belly = (doc: CharacterDocument) => doc.body.sources[2]!.center!; // on hip–belly, 55 % of the way up
    const moved = moveJoint(penguin, 'head', [0, 0.94, 0]);
    expect(eye(moved)[1]).toBeCloseTo(eye(penguin)[1] + 0.1, 6); // beyond the head along neck–head: carried fully
    expect(belly(moved)).toEqual(belly(penguin)); // on a bone the head is not on
    const hip = moveJoint(penguin, 'belly', [0, 0.6, 0]);
    expect(belly(hip)[1]).toBeCloseTo(0.4 + 0.5 * 0.1, 6); // half-way from hip to belly: half the move
    expect(valid(moved)).toBeGreaterThan(1000);
    expect(valid(hip)).toBeGreaterThan(1000);
  });

  it('sets a ball radius on both sides and refits the capsules', () => {
    const { doc } = addJoint(setCapsules(template('one bone'), true), 'hip', [0.12, 0.25, 0]);
    const big = setRadius(doc, 'joint1.R', 0.25);
    const d = draft(big);
    expect(radiusOf(d, 'joint1.L')).toBe(0.25);
    expect(d.body.sources[capsuleOf(d, 'hip', 'joint1.L')]!.radius).toBeCloseTo(0.75 * 0.25, 6);
    expect(valid(big)).toBeGreaterThan(valid(doc));
  });

  it('turns capsules along bones on and off', () => {
    const { doc } = addJoint(template('one bone'), 'hip', [0.12, 0.25, 0]);
    const on = setCapsules(doc, true);
    expect(on.body.sources.filter((s) => s.kind === 'capsule')).toHaveLength(3);
    const off = setCapsules(on, false);
    expect(off.body.sources.filter((s) => s.kind === 'capsule')).toHaveLength(0);
    expect(valid(on)).toBeGreaterThan(0);
  });

  it('deletes a joint, its subtree and its twin, keeping the root ball bound', () => {
    let doc = addJoint(template('one bone'), 'hip', [0.12, 0.25, 0]).doc;
    doc = addJoint(doc, 'joint1.L', [0.12, 0.05, 0]).doc;
    const cut = deleteJoint(doc, 'joint1.R');
    expect(cut.skeleton.joints.map((j) => j.name)).toEqual(['hip', 'chest']);
    expect(cut.body.sources.map((s) => s.kind)).toEqual(['ball', 'ball', 'capsule']); // one bone's balls and capsule
    expect(valid(cut)).toBeGreaterThan(0);
    // The root's ball was bound to its first child's bone: deleting that child rebinds it.
    const rootBall = addJoint(template('one bone'), 'hip', [0, 0.3, 0.2]).doc;
    const noChest = deleteJoint(rootBall, 'chest');
    expect(ballsOf(draft(noChest), 'hip')).toHaveLength(1);
    expect(valid(noChest)).toBeGreaterThan(0);
  });

  it('refuses bad edits with a message and changes nothing', () => {
    const start = template('one bone');
    const before = JSON.stringify(start);
    expect(() => addJoint(start, 'hip', [0, 0.51, 0])).toThrow(/bone 'hip'–'joint1' would be 10 mm long; bones need at least 30 mm/);
    expect(() => addJoint(start, 'elbow', [0, 1, 0])).toThrow("there is no joint named 'elbow'");
    expect(() => addJoint(start, 'hip', [NaN, 0, 0])).toThrow(/three finite numbers/);
    expect(() => deleteJoint(start, 'hip')).toThrow(/'hip' is the root: it cannot be deleted/);
    expect(() => deleteJoint(start, 'chest')).toThrow(/at least one bone/);
    expect(() => setRadius(start, 'hip', 0)).toThrow(/radius must be between 0.03 and 1.5 m/);
    expect(() => moveJoint(start, 'chest', [0, 0.51, 0])).toThrow(/would be 10 mm long/);
    expect(() => setColor(start, 'hip', 'orange')).toThrow(/must be #rgb or #rrggbb/);
    expect(() => markFeet(start, 'chest')).toThrow(/has no mirror twin/);
    expect(() => markHead(start, 'chest')).toThrow(/mark the feet first/);
    expect(JSON.stringify(start)).toBe(before);
    let doc = start;
    let parent = 'chest';
    for (let i = doc.skeleton.joints.length; i < MAX_JOINTS; i++) {
      const added = addJoint(doc, parent, [0, 0.8 + 0.05 * i, 0]);
      doc = added.doc;
      parent = added.names[0]!;
    }
    expect(() => addJoint(doc, parent, [0, 100 - 1, 0])).toThrow(new BuildError(`a built character has at most ${MAX_JOINTS} joints (this would make ${MAX_JOINTS + 1})`));
  });

  it('makes parts that blend with their parent or with nothing, and colours them', () => {
    let doc = addJoint(template('one bone'), 'chest', [0.1, 0.85, 0.15], { radius: 0.08 }).doc;
    doc = setBlend(doc, 'joint1.L', 'apart');
    expect(blendOf(doc, 'joint1.R')).toBe('apart');
    expect(doc.body.groups!.map((g) => [g.name, g.blendsWith])).toEqual([['body', undefined], ['part joint1.L', []], ['part joint1.R', []]]);
    doc = setColor(doc, 'joint1.L', '#ffffff');
    expect(colorOf(doc, 'joint1.R')).toBe('#ffffff');
    expect(valid(doc)).toBeGreaterThan(0);
    const joined = setBlend(doc, 'joint1.L', 'joined');
    expect(joined.body.groups!.map((g) => g.name)).toEqual(['body']);
    expect(valid(joined)).toBeGreaterThan(0);
  });
});

describe('marks for the walk', () => {
  it('marks feet (left = +x), head and front; the character walks 6 steps on its rails', () => {
    let doc = template('one bone');
    doc = addJoint(doc, 'hip', [0.11, 0.25, 0.02], { radius: 0.16 }).doc;
    doc = addJoint(doc, 'joint1.R', [-0.11, 0.04, 0.05], { radius: 0.16 }).doc;
    doc = addJoint(doc, 'chest', [0, 1, 0]).doc;
    doc = markFeet(doc, 'joint2.R');
    expect(doc.gait).toMatchObject({ leftFoot: 'joint2.L', rightFoot: 'joint2.R', head: 'joint3' });
    expect(blendOf(doc, 'joint2.L')).toBe('own');
    doc = markFront(markHead(doc, 'chest'), 'joint3');
    expect(doc.gait).toMatchObject({ head: 'chest', front: 'joint3' });
    const c = Character.fromJSON(doc);
    try {
      const z0 = c.state()!.head[2];
      for (let n = 1; n <= 6; n++) {
        c.walk();
        c.gait!.finish();
        expect(c.state()!.steps).toBe(n);
        // Measured: 1.1e-5 m.
        expect(c.state()!.maxRailError).toBeLessThan(3e-5);
      }
      // Measured: 2.2e-8 m short.
      expect(Math.abs(c.state()!.head[2] - z0 - (6 * c.gait!.stride) / 2)).toBeLessThan(6e-8);
    } finally {
      c.dispose();
    }
  });

  it('drops the gait when a foot is deleted', () => {
    const doc = deleteJoint(template('biped'), 'knee1.L');
    expect(doc.gait).toBeUndefined();
    expect(valid(doc)).toBeGreaterThan(0);
  });
});

describe('templates', () => {
  it('one bone starts with capsules on: its bone has one, and every bone grown from it gets its own', () => {
    const start = draft(template('one bone'));
    expect(hasCapsules(start)).toBe(true);
    expect(start.body.sources.filter((s) => s.kind === 'capsule')).toHaveLength(1);
    expect(capsuleOf(start, 'hip', 'chest')).toBeGreaterThanOrEqual(0);
    const { doc } = addJoint(template('one bone'), 'hip', [0.12, 0.25, 0]);
    const grown = draft(doc);
    expect(capsuleOf(grown, 'hip', 'joint1.L')).toBeGreaterThanOrEqual(0);
    expect(capsuleOf(grown, 'hip', 'joint1.R')).toBeGreaterThanOrEqual(0);
    expect(grown.body.sources.filter((s) => s.kind === 'capsule')).toHaveLength(3);
    expect(TEMPLATE_NAMES.filter((n) => ['one bone', 'biped', 'quadruped'].includes(n)).every((n) => hasCapsules(draft(template(n))))).toBe(true);
  });

  it.each(TEMPLATE_NAMES)('%s is a valid character file', (name) => {
    const doc = template(name);
    expect(valid(doc)).toBeGreaterThan(500);
    if (name !== 'one bone') expect(doc.gait).toMatchObject({ leftFoot: expect.any(String), rightFoot: expect.any(String), head: expect.any(String) });
  });

  it.each(['biped', 'quadruped'] as const)('%s walks 6 steps with its feet on the rails', (name) => {
    const c = Character.fromJSON(template(name));
    try {
      for (let n = 1; n <= 6; n++) {
        c.walk();
        c.gait!.finish();
      }
      expect(c.state()!.steps).toBe(6);
      // Measured: 8.7e-6 m (biped), 1.2e-6 m (quadruped).
      expect(c.state()!.maxRailError).toBeLessThan({ biped: 2.5e-5, quadruped: 3e-6 }[name]);
    } finally {
      c.dispose();
    }
  });
});
