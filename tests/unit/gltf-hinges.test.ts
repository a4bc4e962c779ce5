// Default hinge limits of imported characters made by others, through the real WASM build: the
// knees and elbows that names reveal get a hinge from the rest pose, and a drag that would bend
// a free knee or elbow backwards leaves it on its allowed side.
import { beforeAll, describe, expect, it } from 'vitest';
import { Character } from '../../web/src/character.js';
import { defaultHinges, MAX_HINGE_BEND } from '../../web/src/gltf/hinge-limits.js';
import { mapHumanoid } from '../../web/src/gltf/humanoid.js';
import { importedCharacter } from '../../web/src/gltf/imported-character.js';
import type { Rig } from '../../web/src/rig.js';
import { loadAsset } from '../support/gltf-assets.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

type V3 = [number, number, number];
const sub = (a: V3, b: V3): V3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a: V3, b: V3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a: V3, b: V3): V3 => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const unit = (a: V3): V3 => { const l = Math.hypot(...a); return [a[0] / l, a[1] / l, a[2] / l]; };

/** Rotates `v` by the quaternion of bone `b` in the rig's rotation view. */
function rotate(rig: Rig, b: number, v: V3): V3 {
  const q = rig.boneRotations().subarray(4 * b, 4 * b + 4);
  const [x, y, z, w] = [q[0]!, q[1]!, q[2]!, q[3]!];
  const t = cross([x, y, z], v).map((c) => 2 * c) as V3;
  const u = cross([x, y, z], t);
  return [v[0] + w * t[0] + u[0], v[1] + w * t[1] + u[1], v[2] + w * t[2] + u[2]];
}

/** The bend at `joint` between the bone from `upper` and the one to `lower`, radians: the signed angle about the hinge `axis` as the upper bone carries it (0 straight, negative = bent backwards). */
function bend(rig: Rig, upper: string, joint: string, lower: string, axis: V3): number {
  const bones = rig.bones();
  const [iu, ij] = [rig.jointIndex(upper), rig.jointIndex(joint)];
  let b = 0;
  while (!(bones[2 * b] === iu && bones[2 * b + 1] === ij)) b++;
  const a = rotate(rig, b, axis);
  const d1 = unit(sub(rig.jointPosition(joint), rig.jointPosition(upper)));
  const d2 = unit(sub(rig.jointPosition(lower), rig.jointPosition(joint)));
  return Math.atan2(dot(cross(d1, d2), a), dot(d1, d2));
}

/** `v` turned by `angle` radians about unit `axis` (Rodrigues). */
function turn(v: V3, axis: V3, angle: number): V3 {
  const [c, s] = [Math.cos(angle), Math.sin(angle)];
  const k = cross(axis, v);
  const d = dot(axis, v) * (1 - c);
  return [v[0] * c + k[0] * s + axis[0] * d, v[1] * c + k[1] * s + axis[1] * d, v[2] * c + k[2] * s + axis[2] * d];
}

/** Drags `joint` to `target` like the viewer (one elementary move per frame, 120 frames), turning at most `chain` bones (0: all). */
function drag(rig: Rig, joint: string, target: V3, chain: number): void {
  rig.setGoal(joint, target, { chain });
  for (let f = 0; f < 120; f++) rig.step();
}

describe('default hinges from the rest pose', () => {
  it('RobotExpressive.glb: both knees and both elbows, bending about the side axis, straight to 150°', async () => {
    const { rig } = await loadAsset('RobotExpressive.glb');
    const hinges = defaultHinges(rig.skeleton, mapHumanoid(rig.skeleton));
    expect(hinges.map((h) => `${h.role} ${h.joint}`).sort()).toEqual(['elbow LowerArm.L', 'elbow LowerArm.R', 'knee LowerLeg.L', 'knee LowerLeg.R']);
    for (const { joint, role, hinge } of hinges) {
      expect(hinge.min).toBeLessThanOrEqual(0);
      expect(hinge.max).toBeGreaterThan(0);
      expect(hinge.max - hinge.min).toBeCloseTo(MAX_HINGE_BEND, 5);
      // The robot faces +z: a knee's axis points to its left (+x), so a positive bend sends the
      // shin back; an elbow's forearm goes forward (its axis is mostly along ∓x too).
      if (role === 'knee') expect(hinge.axis[0], joint).toBeGreaterThan(0.9);
      else expect(Math.abs(hinge.axis[1]), joint).toBeLessThan(0.9);
    }
  });

  it('Fox.glb: the lower leg and forearm joints, not the tops of the legs named like knees', async () => {
    const { rig } = await loadAsset('Fox.glb');
    const hinges = defaultHinges(rig.skeleton, mapHumanoid(rig.skeleton));
    expect(hinges.map((h) => h.joint).sort()).toEqual(['b_LeftForeArm_010', 'b_LeftLeg02_016', 'b_RightForeArm_07', 'b_RightLeg02_020']);
  });
});

describe('a drag that would bend a free joint backwards or too far', () => {
  // The foot or hand dragged to where its bone would be with the joint bent `to` radians from
  // straight (negative: backwards), only that bone free to turn (chain 1). The left foot is the
  // root (the walk's support foot), so the right foot is the one dragged.
  const knee = { what: 'knee', upper: 'UpperLeg.R', pivot: 'LowerLeg.R', lower: 'Foot.R' };
  const elbowL = { what: 'elbow', upper: 'UpperArm.L', pivot: 'LowerArm.L', lower: 'Palm2.L' };
  const elbowR = { what: 'elbow', upper: 'UpperArm.R', pivot: 'LowerArm.R', lower: 'Palm2.R' };
  const cases = [{ ...knee, to: -0.6 }, { ...elbowL, to: -0.6 }, { ...elbowR, to: -0.6 }, { ...knee, to: 2.9 }, { ...elbowL, to: 2.9 }];
  it.each(cases)('RobotExpressive.glb: the $what $pivot dragged to a bend of $to rad stays within straight..150°', async ({ upper, pivot, lower, to }) => {
    const imported = await loadAsset('RobotExpressive.glb');
    const { document, hinges } = importedCharacter(imported);
    const hinge = hinges.find((h) => h.joint === pivot)!.hinge;
    const axis = hinge.axis as V3;
    const free = { ...document, skeleton: { ...document.skeleton, joints: document.skeleton.joints.map(({ limit: _, ...j }) => j) } };
    const run = (doc: typeof document) => {
      const c = Character.fromJSON(doc);
      try {
        const [top, mid, end] = [c.rig.jointPosition(upper), c.rig.jointPosition(pivot), c.rig.jointPosition(lower)];
        const length = Math.hypot(...sub(end, mid));
        const along = turn(unit(sub(mid, top)), axis, to).map((v) => v * length);
        const target: V3 = [mid[0] + along[0], mid[1] + along[1], mid[2] + along[2]];
        const rest = bend(c.rig, upper, pivot, lower, axis);
        drag(c.rig, lower, target, 1);
        return { rest, after: bend(c.rig, upper, pivot, lower, axis), miss: Math.hypot(...sub(c.rig.jointPosition(lower), target)) };
      } finally {
        c.dispose();
      }
    };
    const unlimited = run(free);
    const limited = run(document);
    console.log(`RobotExpressive ${pivot}: rest bend ${unlimited.rest.toFixed(3)} rad; dragged to a bend of ${to} rad: ${unlimited.after.toFixed(3)} rad free (${(unlimited.miss * 1000).toFixed(0)} mm off), ${limited.after.toFixed(3)} rad with the default hinge (${(limited.miss * 1000).toFixed(0)} mm off)`);
    // Measured: the free joint within 3.6e-7 rad of the bend asked; the limited one within
    // 1.4e-7 below straight, 3.7e-7 above 150°, and 1.9e-4 rad of the end nearest the goal.
    expect(Math.abs(unlimited.after - to), 'the free joint goes there (else the test proves nothing)').toBeLessThan(1e-6);
    expect(limited.after).toBeGreaterThanOrEqual(-5e-7);
    expect(limited.after).toBeLessThanOrEqual(MAX_HINGE_BEND + 1e-6);
    // It stops at the end of its range nearest the goal.
    expect(Math.abs(limited.after - Math.min(MAX_HINGE_BEND, Math.max(0, to)))).toBeLessThan(5e-4);
  });
});

describe('the walk with the default hinges', () => {
  it('RobotExpressive.glb walks 6 steps on its rails with its knees on their allowed side', async () => {
    const imported = await loadAsset('RobotExpressive.glb');
    const { document, hinges } = importedCharacter(imported);
    const c = Character.fromJSON(document);
    try {
      const gait = document.gait!;
      const z0 = c.state()!.head[2];
      let least = Infinity;
      for (let n = 1; n <= 6; n++) {
        c.walk();
        for (let t = 0; t < 600 && c.state()!.phase !== 'standing'; t++) {
          c.tick(1 / 60);
          for (const side of ['L', 'R']) {
            const axis = hinges.find((h) => h.joint === `LowerLeg.${side}`)!.hinge.axis as V3;
            least = Math.min(least, bend(c.rig, `UpperLeg.${side}`, `LowerLeg.${side}`, `Foot.${side}`, axis));
          }
        }
        const s = c.state()!;
        expect(s.steps).toBe(n);
        // Measured: the head within 3.0e-8 m of N/2 strides, the feet within 3.5e-8 m of their rails.
        expect(Math.abs(s.head[2] - z0 - (n * gait.stride!) / 2)).toBeLessThan(8e-8);
        expect(s.maxRailError).toBeLessThan(1e-7);
      }
      console.log(`RobotExpressive with hinges, 6 steps: least knee bend ${least.toFixed(3)} rad`);
      // Never backwards; measured: 0.671 rad at the least.
      expect(least).toBeGreaterThan(0.3);
    } finally {
      c.dispose();
    }
  });
});
