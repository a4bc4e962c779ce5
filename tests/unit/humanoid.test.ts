// Joint roles from names in the schemes rigging tools use, and an imported humanoid made by
// others (RobotExpressive.glb) walking with Skeg's gait through the real WASM build.
import { beforeAll, describe, expect, it } from 'vitest';
import { Character } from '../../web/src/character.js';
import { humanoidGait, mapHumanoid, nameParts, roleOf } from '../../web/src/gltf/humanoid.js';
import { loadSkeg } from '../support/wasm-node.js';
import { loadAsset } from '../support/gltf-assets.js';
import { defaultChain, importedCharacter, remapCharacter } from '../../web/src/gltf/imported-character.js';


beforeAll(loadSkeg);

describe('names in every common scheme', () => {
  it.each([
    ['mixamorig:LeftFoot', 'left', 'foot', 'foot'],
    ['mixamorig:RightLeg', 'right', 'leg', 'knee'],
    ['mixamorig:LeftForeArm', 'left', 'forearm', 'elbow'],
    ['mixamorig:Head', 'center', 'head', 'head'],
    ['mixamorig:HeadTop_End', 'center', 'headtopend', null],
    ['Foot.L', 'left', 'foot', 'foot'],
    ['FootL', 'left', 'foot', 'foot'],
    ['Foot.L_end', 'center', 'footlend', null],
    ['DEF-shin.R', 'right', 'shin', 'knee'],
    ['foot_l', 'left', 'foot', 'foot'],
    ['calf_r', 'right', 'calf', 'knee'],
    ['lowerarm_l', 'left', 'lowerarm', 'elbow'],
    ['LeftFoot', 'left', 'foot', 'foot'],
    ['leftLowerLeg', 'left', 'lowerleg', 'knee'],
    ['rightToes', 'right', 'toes', 'toe'],
    ['Hips', 'center', 'hips', 'hips'],
    ['b_LeftFoot01_017', 'left', 'foot', 'foot'],
    ['Ball', 'center', 'ball', 'toe'],
    ['Spine1', 'center', 'spine', null],
  ])('%s → %s %s (%s)', (name, side, base, role) => {
    expect(nameParts(name)).toEqual({ side, base });
    expect(roleOf(name)).toBe(role);
  });

  it('a skeleton without feet says what is missing and how feet are named', () => {
    const map = mapHumanoid({ joints: [{ name: 'a', position: [0, 0, 0] }, { name: 'Head', position: [0, 1, 0] }], bones: [['a', 'Head']] });
    expect(map.problem).toBe('it cannot walk: no joint is named like a left foot (Foot.L, LeftFoot, foot_l, mixamorig:LeftFoot, leftFoot), nor like a right foot (Foot.R, RightFoot, foot_r, mixamorig:RightFoot, rightFoot); it can still be posed');
    expect(() => humanoidGait({ joints: [], bones: [] }, map)).toThrow(/no joint is named like a left foot/);
  });
});

describe('RobotExpressive.glb, a humanoid made with FBX2glTF', () => {
  it('maps its feet, head, hips, knees and elbows', async () => {
    const { rig } = await loadAsset('RobotExpressive.glb');
    const map = mapHumanoid(rig.skeleton);
    expect(map).toMatchObject({ leftFoot: 'Foot.L', rightFoot: 'Foot.R', head: 'Head', hips: 'Hips', problem: null });
    expect(map.hinges.map((h) => `${h.role} ${h.side} ${h.joint}`).sort()).toEqual(['elbow left LowerArm.L', 'elbow right LowerArm.R', 'knee left LowerLeg.L', 'knee right LowerLeg.R']);
  });

  it('walks 6 steps with Skeg\'s gait: the head advances half a stride per step, the feet stay on their rails, bones keep their lengths', async () => {
    const { rig } = await loadAsset('RobotExpressive.glb');
    const gait = humanoidGait(rig.skeleton, mapHumanoid(rig.skeleton));
    expect(gait.stride).toBe(0.5);
    const c = Character.fromJSON({ name: 'robot', skeleton: rig.skeleton, body: { sources: [] }, gait });
    const lengths = () => { const p = c.rig.positions(); const b = c.rig.bones(); const out: number[] = []; for (let k = 0; k < b.length; k += 2) out.push(Math.hypot(p[3 * b[k]!]! - p[3 * b[k + 1]!]!, p[3 * b[k]! + 1]! - p[3 * b[k + 1]! + 1]!, p[3 * b[k]! + 2]! - p[3 * b[k + 1]! + 2]!)); return out; };
    const rest = lengths();
    const z0 = c.state()!.head[2];
    for (let n = 1; n <= 6; n++) {
      c.walk();
      c.gait!.finish();
      const s = c.state()!;
      expect(s.steps).toBe(n);
      // Measured: the head within 3.0e-8 m of N/2 strides, the feet within 2.3e-8 m of their rails, bones within 4.5e-7.
      expect(Math.abs(s.head[2] - z0 - (n * gait.stride!) / 2)).toBeLessThan(8e-8);
      expect(s.maxRailError).toBeLessThan(6e-8);
    }
    lengths().forEach((l, i) => expect(Math.abs(l - rest[i]!)).toBeLessThan(1.2e-6 * Math.max(1, rest[i]!)));
    c.dispose();
  });
});

describe('the mapping saved with an imported character, edited', () => {
  it('RobotExpressive.glb: detected mapping and the limbs\' default chains are in the document', async () => {
    const { document } = importedCharacter(await loadAsset('RobotExpressive.glb'));
    expect(document.gltf.mapping).toEqual({ leftFoot: 'Foot.L', rightFoot: 'Foot.R', head: 'Head', hips: 'Hips' });
    const chains = document.gltf.chains;
    expect([chains['Palm2.L'], chains['Palm2.R'], chains['LowerArm.L'], chains['Foot.L'], chains['Foot.R']]).toEqual([3, 3, 2, 2, 2]);
    // The head, the spine and the hips turn every bone (0: no default).
    expect([chains['Head'], chains['Torso'], chains['Hips']]).toEqual([undefined, undefined, undefined]);
    expect(defaultChain(document, 'Palm2.L')).toBe(3);
    expect(defaultChain({ name: 'x', skeleton: { joints: [], bones: [] }, body: { sources: [] } }, 'Palm2.L')).toBe(0);
  });

  it('an edited mapping derives the walk again, and the character walks with it', async () => {
    const { document } = importedCharacter(await loadAsset('RobotExpressive.glb'));
    const swapped = remapCharacter(document, { leftFoot: 'Foot.R', rightFoot: 'Foot.L', head: 'Head', hips: 'Hips' });
    expect(swapped.document.gait).toMatchObject({ leftFoot: 'Foot.R', rightFoot: 'Foot.L', head: 'Head' });
    expect(swapped.document.gltf.mapping.leftFoot).toBe('Foot.R');
    expect(swapped.summary).toBe('RobotExpressive: mapping edited; walks on Space (feet Foot.R / Foot.L, head Head)');
    const c = Character.fromJSON(swapped.document);
    c.walk();
    c.gait!.finish();
    expect(c.state()!.steps).toBe(1);
    expect(c.state()!.maxRailError).toBeLessThan(6e-8); // measured 2.0e-8 m
    c.dispose();
    // Without a head it cannot walk, says why, and can still be posed.
    const headless = remapCharacter(document, { leftFoot: 'Foot.L', rightFoot: 'Foot.R', head: undefined, hips: 'Hips' });
    expect(headless.document.gait).toBeUndefined();
    expect(headless.summary).toBe('RobotExpressive: mapping edited; it cannot walk: no joint is named like a head (Head, head, mixamorig:Head); it can still be posed');
    const posed = Character.fromJSON(headless.document);
    expect(posed.gait).toBeNull();
    posed.dispose();
    expect(remapCharacter(document, { leftFoot: 'Foot.L', rightFoot: 'Foot.L', head: 'Head' }).summary).toContain("both feet are 'Foot.L'");
    expect(() => remapCharacter(document, { leftFoot: 'Toe.L', rightFoot: 'Foot.R', head: 'Head' })).toThrow("RobotExpressive has no joint 'Toe.L' to be its leftFoot");
  });
});
