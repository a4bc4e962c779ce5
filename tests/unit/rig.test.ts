// The IK Rig through the real release WASM build: values computed in Rust, read through views.
import { beforeAll, describe, expect, it } from 'vitest';
import { Rig, type SkeletonDocument } from '../../web/src/index.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

/** A straight chain of `bones` bones along +y, 1 m in total. */
function chainDoc(bones: number): SkeletonDocument {
  return {
    name: `chain${bones}`,
    joints: Array.from({ length: bones + 1 }, (_, i) => ({ name: `j${i}`, position: [0, i / bones, 0] as const })),
    bones: Array.from({ length: bones }, (_, i) => [`j${i}`, `j${i + 1}`] as const),
  };
}

const BODY: SkeletonDocument = {
  name: 'body',
  joints: [
    { name: 'hip', position: [0, 1, 0] },
    { name: 'neck', position: [0, 1.5, 0] },
    { name: 'head', position: [0, 1.7, 0] },
    { name: 'lfoot', position: [0.15, 0, 0] },
    { name: 'rfoot', position: [-0.15, 0, 0] },
  ],
  bones: [['hip', 'neck'], ['neck', 'head'], ['lfoot', 'hip'], ['hip', 'rfoot']],
  root: 'hip',
};

function joint(p: Float32Array, i: number): [number, number, number] {
  return [p[3 * i], p[3 * i + 1], p[3 * i + 2]];
}

function dist(a: readonly number[], b: readonly number[]): number {
  return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

/** Rotates v by the unit quaternion q = (x, y, z, w). */
function rotate(q: ArrayLike<number>, v: readonly number[]): [number, number, number] {
  const [x, y, z, w] = [q[0], q[1], q[2], q[3]];
  const tx = 2 * (y * v[2] - z * v[1]);
  const ty = 2 * (z * v[0] - x * v[2]);
  const tz = 2 * (x * v[1] - y * v[0]);
  return [v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz), v[2] + w * tz + (x * ty - y * tx)];
}

/** Every bone keeps its length and its rotation explains its direction (what the body relies on). */
function expectRigid(rig: Rig): void {
  const p = rig.positions();
  const rest = rig.restPositions();
  const bones = rig.bones();
  const rot = rig.boneRotations();
  for (let b = 0; b < rig.boneCount; b++) {
    const [a, c] = [bones[2 * b], bones[2 * b + 1]];
    const restVec = [rest[3 * c] - rest[3 * a], rest[3 * c + 1] - rest[3 * a + 1], rest[3 * c + 2] - rest[3 * a + 2]];
    const now = [p[3 * c] - p[3 * a], p[3 * c + 1] - p[3 * a + 1], p[3 * c + 2] - p[3 * a + 2]];
    expect(Math.hypot(...now)).toBeCloseTo(Math.hypot(...restVec), 5);
    expect(dist(rotate(rot.subarray(4 * b, 4 * b + 4), restVec), now)).toBeLessThan(1e-5);
  }
}

describe('Rig', () => {
  it('builds from a document object or JSON text, with names and document-order bones', () => {
    const rig = Rig.fromJSON(BODY);
    const again = Rig.fromJSON(JSON.stringify(BODY));
    expect(rig.jointNames).toEqual(['hip', 'neck', 'head', 'lfoot', 'rfoot']);
    expect(again.jointNames).toEqual(rig.jointNames);
    expect(rig.name).toBe('body');
    expect([rig.jointCount, rig.boneCount]).toEqual([5, 4]);
    expect(Array.from(rig.bones())).toEqual([0, 1, 1, 2, 3, 0, 0, 4]);
    expect(rig.root).toBe('hip');
    expect(rig.jointIndex('head')).toBe(2);
    expect(rig.jointIndex('tail')).toBe(-1);
    expect(Array.from(rig.positions())).toEqual(Array.from(rig.restPositions()));
    expect(Array.from(rig.boneRotations())).toEqual([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]);
    rig.dispose();
    again.dispose();
  });

  it('solves a reachable target on a 20-bone chain to 1 mm, keeping the root and bone lengths', () => {
    const rig = Rig.fromJSON(chainDoc(20));
    const view = rig.positions();
    rig.setGoal('j20', [0.35, 0.4, -0.5]);
    const r = rig.solve({ maxSteps: 50, tolerance: 1e-3 });
    expect(r.status).toBe('converged');
    expect(r.error).toBeLessThanOrEqual(1e-3);
    expect(r.steps).toBe(5);
    expect(rig.positions()).toBe(view); // the same view, no copy
    expect(dist(joint(view, 20), [0.35, 0.4, -0.5])).toBeLessThanOrEqual(1e-3);
    expect(joint(view, 0)).toEqual([0, 0, 0]);
    expect(rig.jointPosition('j20')).toEqual(joint(view, 20));
    expectRigid(rig);
    rig.dispose();
  });

  it('takes elementary steps of at most 0.1 rad, approaching the goal every time', () => {
    const rig = Rig.fromJSON(chainDoc(8));
    rig.setGoal('j8', { x: -0.5, y: 0.2, z: 0.4 });
    let last = Infinity;
    for (let i = 0; i < 40; i++) {
      const s = rig.step();
      expect(s.maxRotation).toBeLessThanOrEqual(0.1 + 1e-9);
      expect(s.error).toBeLessThanOrEqual(last);
      last = s.error;
    }
    expect(last).toBeLessThan(6e-15); // measured 2.1e-15 m: converged to double precision
    expectRigid(rig);
    rig.dispose();
  });

  it('honours axis masks and inequality goals', () => {
    const rig = Rig.fromJSON(chainDoc(6));
    rig.setGoal('j6', [123, 456, 0.4], { axes: 'z' });
    const floor = 0.95;
    rig.setGoal('j6', [0, floor, 0], { axes: ['y'], kind: 'atLeast', weight: 100 });
    expect(rig.goalCount).toBe(2);
    const r = rig.solve({ maxSteps: Infinity, tolerance: 1e-4 });
    // A 1 m chain cannot reach z = 0.4 with y ≥ 0.95 (0.4² + 0.95² > 1): it stalls at the
    // weighted compromise, the heavy floor nearly kept, the light z goal given up on.
    expect(r.status).toBe('stalled');
    const p = rig.positions();
    expect(p[3 * 6 + 1]).toBeGreaterThanOrEqual(floor - 0.005);
    expect(p[3 * 6 + 2]).toBeLessThan(0.4 - 0.05);
    rig.clearGoals();
    rig.setGoal('j6', [0, 0.8, 0], { axes: 'y', kind: 'atMost' });
    rig.setGoal('j6', [0, 0, 0.3], { axes: 'z' });
    const ok = rig.solve({ maxSteps: Infinity, tolerance: 1e-4 });
    expect(ok.status).toBe('converged');
    expect(p[3 * 6 + 1]).toBeLessThanOrEqual(0.8 + 1e-4);
    expect(Math.abs(p[3 * 6 + 2] - 0.3)).toBeLessThanOrEqual(1.5e-7); // measured 4.8e-8 m
    rig.dispose();
  });

  it('re-roots at run time: the new root stays put while another joint moves', () => {
    const rig = Rig.fromJSON(BODY);
    rig.setRoot('lfoot');
    expect(rig.root).toBe('lfoot');
    const foot = rig.jointPosition('lfoot');
    const target: [number, number, number] = [-0.1, 0.1, 0.3];
    rig.setGoal('rfoot', target);
    const r = rig.solve({ maxSteps: Infinity });
    expect(r.status).toBe('converged');
    expect(rig.jointPosition('lfoot')).toEqual(foot);
    expect(dist(rig.jointPosition('rfoot'), target)).toBeLessThanOrEqual(4e-5); // measured 1.4e-5 m
    expect(Array.from(rig.bones())).toEqual([0, 1, 1, 2, 3, 0, 0, 4]);
    expectRigid(rig);
    rig.dispose();
  });

  it('reports an unreachable goal and settles stretched towards it', () => {
    const rig = Rig.fromJSON(chainDoc(8));
    rig.setGoal('j8', [0, 3, 0.5]);
    const r = rig.solve({ maxSteps: Infinity, tolerance: 1e-4 });
    expect(r.status).toBe('unreachable');
    expect(Math.abs(r.error - (Math.hypot(3, 0.5) - 1))).toBeLessThan(6e-7); // measured 2.2e-7 m
    rig.dispose();
  });

  it('builds from an adjacency matrix, with bones right in every octant', () => {
    const positions: [number, number, number][] = [[0, 0, 0]];
    const n = 9;
    const adjacency = Array.from({ length: n }, () => Array.from({ length: n }, () => false));
    for (let k = 0; k < 8; k++) {
      positions.push([k & 1 ? -0.3 : 0.3, k & 2 ? -0.5 : 0.5, k & 4 ? -0.2 : 0.2]);
      adjacency[0][k + 1] = true;
    }
    const rig = Rig.fromAdjacency(adjacency, positions);
    expect(rig.jointNames[8]).toBe('j8');
    expect(rig.root).toBe('j0');
    expect(Array.from(rig.bones())).toEqual([0, 1, 0, 2, 0, 3, 0, 4, 0, 5, 0, 6, 0, 7, 0, 8]);
    // Move each octant's tip a little; every bone's rotation must still explain its direction.
    // (turned 0.3 rad about y: single bones can turn, not stretch)
    const [c, s] = [Math.cos(0.3), Math.sin(0.3)];
    for (let k = 1; k <= 8; k++) {
      const [x, y, z] = positions[k];
      rig.setGoal(`j${k}`, [x * c + z * s, y, z * c - x * s]);
    }
    expect(rig.solve({ maxSteps: 100, tolerance: 1e-5 }).status).toBe('converged');
    expectRigid(rig);
    const flat = Rig.fromAdjacency([0, 1, 1, 0], [0, 0, 0, 0, 1, 0]);
    expect(Array.from(flat.bones())).toEqual([0, 1]);
    rig.dispose();
    flat.dispose();
  });

  it('rejects bad documents with precise messages', () => {
    expect(() => Rig.fromJSON('{"joints": [')).toThrow(/invalid skeleton document/);
    const cyclic = { ...BODY, bones: [...BODY.bones, ['head', 'lfoot'] as const] };
    expect(() => Rig.fromJSON(cyclic)).toThrow(/cycle through/);
    const zero = { joints: [{ name: 'a', position: [0, 0, 0] as const }, { name: 'b', position: [0, 0, 0] as const }], bones: [['a', 'b'] as const] };
    expect(() => Rig.fromJSON(zero)).toThrow("bone 'a'–'b' has zero length");
    expect(() => Rig.fromJSON({ ...BODY, root: 'tail' })).toThrow("the root names joint 'tail', which does not exist");
    expect(() => Rig.fromAdjacency([[0, 1], [0, 0]], [[0, 0, 0]])).toThrow(/adjacency row 0 has 2 entries, expected 1/);
    expect(() => Rig.fromAdjacency([0, 1, 0, 0], [0, 0, 0, 0, Number.NaN, 0])).toThrow(/NaN or infinite/);
  });

  it('rejects bad inputs and leaves the rig unchanged', () => {
    const rig = Rig.fromJSON(chainDoc(4));
    const id = rig.setGoal('j4', [0.2, 0.8, 0]);
    rig.solve();
    const before = Array.from(rig.positions());
    expect(() => rig.setGoal('nope', [0, 0, 0])).toThrow("there is no joint named 'nope'");
    expect(() => rig.setGoal('j4', [Number.NaN, 0, 0])).toThrow(/finite numbers/);
    expect(() => rig.setGoal('j4', [Infinity, 0, 0])).toThrow(/finite numbers/);
    expect(() => rig.setGoal('j4', [0, 0, 0], { weight: 0 })).toThrow(/weight must be/);
    expect(() => rig.setGoal('j4', [0, 0, 0], { axes: 'w' })).toThrow(/axes must be/);
    expect(() => rig.setGoal('j4', [0, 0, 0], { axes: '' })).toThrow(/at least one/);
    expect(() => rig.setGoal('j4', [0, 0, 0], { kind: 'sometimes' as never })).toThrow(/goal kind/);
    expect(() => rig.setGoal('j4', [0, 0] as never)).toThrow(TypeError);
    expect(() => rig.setGoalTarget(999, [0, 0, 0])).toThrow('there is no goal with id 999');
    expect(() => rig.solve({ maxSteps: -1 })).toThrow(/maxSteps must be/);
    expect(() => rig.solve({ maxSteps: Number.NaN })).toThrow(/maxSteps must be/);
    expect(() => rig.solve({ tolerance: 0 })).toThrow(/tolerance must be/);
    expect(() => rig.setSettings({ stepAngle: 5 })).toThrow(/step_angle must be/);
    expect(() => rig.setRoot('nope')).toThrow("there is no joint named 'nope'");
    expect(() => rig.translate([Number.NaN, 0, 0])).toThrow(/finite/);
    expect(() => rig.setPose([0, 0, 0], [0, 0, 0])).toThrow(/expected 16 numbers/);
    expect(rig.goalCount).toBe(1);
    expect(rig.settings.stepAngle).toBe(0.1);
    expect(rig.root).toBe('j0');
    expect(Array.from(rig.positions())).toEqual(before);
    rig.removeGoal(id);
    expect(() => rig.removeGoal(id)).toThrow(`there is no goal with id ${id}`);
    rig.dispose();
    expect(() => rig.step()).toThrow('this Rig was disposed');
    rig.dispose();
  });

  it('gives bit-identical results for identical inputs', () => {
    const run = () => {
      const rig = Rig.fromJSON(BODY);
      rig.setGoal('head', [0.2, 1.5, 0.3]);
      rig.setGoal('rfoot', [-0.1, 0, 0.2]);
      rig.solve({ maxSteps: 30 });
      for (let i = 0; i < 5; i++) rig.step();
      const out = [Array.from(rig.positions()), Array.from(rig.boneRotations())];
      rig.dispose();
      return out;
    };
    expect(run()).toEqual(run());
  });
});
