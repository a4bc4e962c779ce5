// Export, import and keyframes in Node through the real WASM build: what a posed export holds,
// what each kind of file becomes on import, and a timeline that reaches every saved pose.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { Character, type CharacterDocument } from '../../web/src/character.js';
import { posedCharacter, posedSkeleton, toJsonText } from '../../web/src/io/export.js';
import { ImportError, planImport, sameSkeleton } from '../../web/src/io/import.js';
import { PoseTimeline } from '../../web/src/anim/keyframes.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

const penguinText = readFileSync(new URL('../../public/characters/penguin.json', import.meta.url), 'utf8');
const penguin = (): CharacterDocument => JSON.parse(penguinText);

/** A penguin posed by IK (flipper up, head turned), goals removed. */
function posedPenguin(): Character {
  const c = Character.fromJSON(penguin());
  c.rig.setGoal('flipperL', [0.36, 0.7, 0.12]);
  c.rig.setGoal('head', [0.06, 0.83, 0.05]);
  c.rig.solve({ maxSteps: 200, tolerance: 1e-5 });
  c.rig.clearGoals();
  return c;
}

const maxDiff = (a: ArrayLike<number>, b: ArrayLike<number>) => Array.from(a).reduce((m, x, i) => Math.max(m, Math.abs(x - b[i]!)), 0);

describe('export', () => {
  it('writes the posed skeleton with the same names, bones and limits and readable arrays', () => {
    const c = posedPenguin();
    const doc = posedSkeleton(c.rig, c.document.skeleton);
    expect(doc.joints.map((j) => j.name)).toEqual([...c.rig.jointNames]);
    expect(doc.bones).toEqual(c.document.skeleton.bones);
    expect(doc.joints.map((j) => j.limit ?? null)).toEqual(c.document.skeleton.joints.map((j) => j.limit ?? null));
    expect(maxDiff(doc.joints.flatMap((j) => [...j.position]), c.rig.positions())).toBeLessThan(1e-6);
    expect(doc.pose!.rotations.length).toBe(4 * c.rig.boneCount);
    const text = toJsonText(doc);
    expect(JSON.parse(text)).toEqual(doc);
    expect(text).toContain('"bones": [\n    ["footL", "kneeL"],');
    expect(text).toMatch(/"position": \[-?[\d.]+, -?[\d.]+, -?[\d.]+\]/);
    c.dispose();
  });

  it('re-bases the character on the pose: it loads in that pose with the same body', () => {
    const c = posedPenguin();
    const posed = c.polygonize();
    const doc = posedCharacter(c.rig, c.document);
    const back = Character.fromJSON(toJsonText(doc));
    // Measured: 4.8e-7 m, and the same triangles.
    expect(maxDiff(back.rig.positions(), c.rig.positions())).toBeLessThan(1.2e-6);
    const mesh = back.polygonize();
    expect(mesh.triangles).toBe(posed.triangles);
    // The flipper's sources went up with the flipper: the highest vertex is near its new tip.
    expect(doc.body.sources.filter((s) => s.bone?.[1] === 'flipperL').every((s) => (s.to ?? s.center)![1] > 0.55)).toBe(true);
    back.dispose();
    c.dispose();
  });
});

describe('import', () => {
  it('reads an exported skeleton as a pose of the current character, twist included', () => {
    const c = posedPenguin();
    const text = toJsonText(posedSkeleton(c.rig, c.document.skeleton));
    const plan = planImport('pose.json', text, penguin());
    expect(plan.kind).toBe('pose');
    expect(maxDiff(plan.pose!.rotations, c.rig.boneRotations())).toBeLessThan(1.5e-7); // measured 6.0e-8
    // Without the rotations, shortest arcs still give the joint positions.
    const bare = JSON.parse(text);
    delete bare.pose;
    const fitted = planImport('bare.json', JSON.stringify(bare), penguin());
    expect(fitted.kind).toBe('pose');
    const r = Character.fromJSON(penguin());
    r.rig.setRoot(fitted.pose!.root);
    r.rig.setPose(fitted.pose!.rotations, fitted.pose!.rootPosition);
    expect(maxDiff(r.rig.positions(), c.rig.positions())).toBeLessThan(1.5e-6); // measured 6.0e-7 m
    r.dispose();
    c.dispose();
  });

  it('keeps the current body for another skeleton with its bones, else shows the skeleton only', () => {
    const longer = penguin().skeleton;
    const moved = { ...longer, joints: longer.joints.map((j) => (j.name === 'beak' ? { ...j, position: [0, 0.83, 0.25] as [number, number, number] } : j)) };
    const kept = planImport('longer-beak.json', JSON.stringify(moved), penguin());
    expect(kept.kind).toBe('skeleton');
    expect(kept.document.body.sources.length).toBe(penguin().body.sources.length);
    expect(kept.document.gait).toEqual(penguin().gait);
    const chain = { joints: [{ name: 'a', position: [0, 0, 0] }, { name: 'b', position: [0, 1, 0] }], bones: [['a', 'b']] };
    const bare = planImport('chain.json', JSON.stringify(chain), penguin());
    expect(bare.document.body.sources).toEqual([]);
    expect(bare.note).toContain('skeleton only');
    expect(sameSkeleton(penguin().skeleton, moved)).toBe(false);
  });

  it('names the file and the fault', () => {
    const at = (text: string) => {
      try {
        planImport('f.json', text, penguin());
      } catch (e) {
        expect(e).toBeInstanceOf(ImportError);
        return (e as Error).message;
      }
      throw new Error('no error');
    };
    expect(at('[1, 2]')).toBe('f.json: expected a character file {name, skeleton, body} or a skeleton file {joints, bones}, got [1,2]');
    expect(at('{"joints": [{"name": "a", "position": [0, 0]}], "bones": []}')).toBe('f.json: skeleton: joint 0 (\'a\'): "position" must be [x, y, z], got [0,0]');
    expect(at('{"joints": [], "bones": [["a"]]}')).toBe('f.json: skeleton: bone 0 must be a pair of joint names ["a", "b"], got ["a"]');
    expect(at(penguinText.replace('"kind": "capsule", "bone": ["hip", "belly"]', '"kind": "capsule", "bone": ["hip", "bely"]'))).toMatch(/^f\.json: body: /);
    expect(at('{"joints": [1e999]}')).toMatch(/^f\.json: skeleton: "bones" must be an array/);
  });
});

describe('keyframes', () => {
  it('plays saved poses back by IK and reaches each within 0.12 mm', () => {
    const c = posedPenguin();
    const timeline = new PoseTimeline();
    timeline.save(c.rig);
    c.rig.setGoal('flipperR', [-0.35, 0.72, 0.1]);
    c.rig.setGoal('flipperL', [0.3, 0.45, -0.1]);
    c.rig.solve({ maxSteps: 200, tolerance: 1e-5 });
    c.rig.clearGoals();
    timeline.save(c.rig);
    const last = timeline.keyframe(1);
    c.rig.resetPose();
    timeline.play(c.rig, { secondsPerKeyframe: 0.5 });
    let frames = 0;
    while (timeline.update(1 / 30)) frames++;
    expect(frames).toBe(31);
    expect(timeline.reached.length).toBe(2);
    // Measured: 5.0e-5 and 1.7e-5 m; the last pose within 1.1e-5 m.
    for (const d of timeline.reached) expect(d).toBeLessThan(1.2e-4);
    expect(maxDiff(c.rig.positions(), last)).toBeLessThan(3e-5);
    expect(c.rig.goalCount).toBe(0);
    expect(() => timeline.save(Character.fromJSON(readFileSync(new URL('../../public/characters/barbapapa.json', import.meta.url), 'utf8')).rig)).toThrow(/differs/);
    c.dispose();
  });
});

describe('files saved with a byte-order mark (as some Windows editors do)', () => {
  it('a character file and an imported skeleton file starting with U+FEFF are read', () => {
    const text = readFileSync(new URL('../../public/characters/penguin.json', import.meta.url), 'utf8');
    const c = Character.fromJSON(`\uFEFF${text}`);
    expect(c.name).toBe('penguin');
    c.dispose();
    const plan = planImport('penguin-bom.json', `\uFEFF${text}`, null);
    expect(plan.kind).toBe('character');
    expect(plan.document.name).toBe('penguin');
  });
});
