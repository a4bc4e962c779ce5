// IK: cold solves from the rest pose to 1 mm, our WASM damped least squares side by side with
// three.js CCDIKSolver and closed-chain-ik (both in this Node process, on the same targets).
// Chains of 8 and 20 bones with 3-DoF joints, 1 m long; a branched body with 4 goals at once.
// Targets come from random poses of the same skeleton, so they are reachable.
import { Bone, BufferGeometry, MeshBasicMaterial, Quaternion, Skeleton, SkinnedMesh, Vector3 } from 'three';
import { CCDIKSolver, type IK } from 'three/examples/jsm/animation/CCDIKSolver.js';
// The core entry: the package index also pulls in its WebWorker and three.js helpers.
import { Goal, Joint, Link, Solver } from 'closed-chain-ik/src/core/index.js';

/** closed-chain-ik's DOF values (its typings declare a const enum, unusable with isolatedModules). */
const DOF = { X: 0, Y: 1, Z: 2, EX: 3, EY: 4, EZ: 5 } as const;
import { Rig, type SkeletonDocument } from '../web/src/index.js';
import { loadSkeg } from '../tests/support/wasm-node.js';
import { rng, summarize, table } from './stats.js';
import type { BenchSection } from './run.js';

type V3 = [number, number, number];

/** A tree of joints: parent index (-1 for the root) and offset from the parent at rest. */
interface Tree {
  name: string;
  parents: number[];
  offsets: V3[];
  /** Joints that get a goal. */
  goals: number[];
}

const TOLERANCE = 1e-3;
const MAX_ITERATIONS = 100;
const TARGETS = 200;
const WARMUP = 20;

function chain(bones: number): Tree {
  return {
    name: `chain of ${bones} bones`,
    parents: Array.from({ length: bones + 1 }, (_, i) => i - 1),
    offsets: Array.from({ length: bones + 1 }, (_, i): V3 => (i === 0 ? [0, 0, 0] : [0, 1 / bones, 0])),
    goals: [bones],
  };
}

/** A body: a 3-bone spine from the hip, two 4-bone arms from the chest, two 4-bone legs. Goals on hands and feet. */
function body(): Tree {
  const parents = [-1];
  const offsets: V3[] = [[0, 1, 0]];
  const limb = (from: number, dir: V3, n: number): number => {
    let j = from;
    for (let i = 0; i < n; i++) {
      parents.push(j);
      offsets.push(dir);
      j = parents.length - 1;
    }
    return j;
  };
  const chest = limb(0, [0, 0.15, 0], 3);
  const lhand = limb(chest, [0.1, -0.02, 0], 4);
  const rhand = limb(chest, [-0.1, -0.02, 0], 4);
  const lfoot = limb(0, [0.03, -0.24, 0], 4);
  const rfoot = limb(0, [-0.03, -0.24, 0], 4);
  return { name: 'branched body (20 bones, 4 goals)', parents, offsets, goals: [lhand, rhand, lfoot, rfoot] };
}

/** Two legs from a fixed hip: pelvis, thigh, shin, foot each; goals on the ankles. Knees are joints 3 and 7. */
function legs(): Tree & { knees: number[] } {
  const parents = [-1];
  const offsets: V3[] = [[0, 1, 0]];
  const knees: number[] = [];
  const goals: number[] = [];
  for (const side of [1, -1]) {
    const chain: V3[] = [[0.1 * side, 0, 0], [0, -0.45, 0], [0, -0.45, 0], [0, -0.05, 0.12]];
    let j = 0;
    for (const [k, o] of chain.entries()) {
      parents.push(j);
      offsets.push(o);
      j = parents.length - 1;
      if (k === 1) knees.push(j);
      if (k === 2) goals.push(j);
    }
  }
  return { name: 'two legs, hinged knees (8 bones, 2 goals)', parents, offsets, goals, knees };
}

/** Targets for the legs: each hip joint turns ≤ 0.8 rad about a random axis, each knee bends 0.05 … 2.2 rad about x (its hinge), nothing else turns. */
function legTargets(tree: Tree & { knees: number[] }, count: number, seed: number): V3[][] {
  const rand = rng(seed);
  const out: V3[][] = [];
  const hips = tree.knees.map((k) => tree.parents[k]);
  for (let t = 0; t < count; t++) {
    const ax = axes(tree.parents.length, rand);
    const angles = tree.parents.map((_, j) => (hips.includes(j) ? 0.8 * rand() : tree.knees.includes(j) ? 0.05 + 2.15 * rand() : 0));
    out.push(pose(tree, (j) => (tree.knees.includes(j) ? new Vector3(1, 0, 0) : ax[j]), (j) => angles[j]));
  }
  return out;
}

/** Where the tree's goal joints are when joint j turns by `angle(j)` about `axis(j)` (each joint turns its children). */
function pose(tree: Tree, axis: (j: number) => Vector3, angle: (j: number) => number): V3[] {
  const n = tree.parents.length;
  const world = Array.from({ length: n }, () => new Quaternion());
  const pos = Array.from({ length: n }, () => new Vector3());
  const local = new Quaternion();
  for (let j = 0; j < n; j++) {
    local.setFromAxisAngle(axis(j), angle(j));
    const p = tree.parents[j];
    if (p < 0) {
      pos[j].set(...tree.offsets[j]);
      world[j].copy(local);
    } else {
      pos[j].set(...tree.offsets[j]).applyQuaternion(world[p]).add(pos[p]);
      world[j].copy(world[p]).multiply(local);
    }
  }
  return tree.goals.map((g): V3 => [pos[g].x, pos[g].y, pos[g].z]);
}

/** Random unit axes, one per joint. */
function axes(n: number, rand: () => number): Vector3[] {
  return Array.from({ length: n }, () => {
    const z = 2 * rand() - 1;
    const phi = 2 * Math.PI * rand();
    const r = Math.sqrt(1 - z * z);
    return new Vector3(r * Math.cos(phi), z, r * Math.sin(phi));
  });
}

/** Targets for the tree's goals from random poses: random axes, angles uniform in [0, maxAngle]. */
function targets(tree: Tree, count: number, seed: number, maxAngle: number): V3[][] {
  const rand = rng(seed);
  const out: V3[][] = [];
  for (let t = 0; t < count; t++) {
    const ax = axes(tree.parents.length, rand);
    const angles = ax.map(() => maxAngle * rand());
    out.push(pose(tree, (j) => ax[j], (j) => angles[j]));
  }
  return out;
}

interface Result {
  ok: number;
  times: number[];
  errors: number[];
}

function dist(a: ArrayLike<number>, b: V3): number {
  return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

/** Runs `solve` on every target set (after a warm-up), timing each call. */
function measure(sets: V3[][], solve: (t: V3[]) => number): Result {
  for (let i = 0; i < WARMUP; i++) solve(sets[i % sets.length]);
  const r: Result = { ok: 0, times: [], errors: [] };
  for (const t of sets) {
    const t0 = performance.now();
    const error = solve(t);
    r.times.push(performance.now() - t0);
    r.errors.push(error);
    if (error <= TOLERANCE) r.ok++;
  }
  return r;
}

/** Our rig; `steps` collects the iterations of each solve. */
/** The tree as a skeleton document (joints `j0`…). */
function docOf(tree: Tree, limits: Record<number, SkeletonDocument['joints'][number]['limit']> = {}): SkeletonDocument {
  const rest: V3[] = [];
  tree.parents.forEach((p, j) => {
    const o = tree.offsets[j];
    rest.push(p < 0 ? [...o] : [rest[p][0] + o[0], rest[p][1] + o[1], rest[p][2] + o[2]]);
  });
  return {
    joints: rest.map((position, j) => ({ name: `j${j}`, position, ...(limits[j] ? { limit: limits[j] } : {}) })),
    bones: tree.parents.flatMap((p, j) => (p < 0 ? [] : [[`j${p}`, `j${j}`] as const])),
  };
}

function ours(tree: Tree, steps: number[], doc = docOf(tree)): (t: V3[]) => number {
  const rig = Rig.fromJSON(doc);
  const names = tree.goals.map((g) => `j${g}`);
  const p = rig.positions();
  return (t) => {
    rig.resetPose();
    for (let g = 0; g < names.length; g++) rig.setGoal(names[g], t[g]);
    const r = rig.solve({ maxSteps: MAX_ITERATIONS, tolerance: TOLERANCE });
    steps.push(r.steps);
    let e = 0;
    for (let g = 0; g < names.length; g++) e = Math.max(e, dist(p.subarray(3 * tree.goals[g]), t[g]));
    return e;
  };
}

function ccd(tree: Tree): (t: V3[]) => number {
  const holder = new Bone();
  const bones = tree.offsets.map((o) => {
    const b = new Bone();
    b.position.set(...o);
    return b;
  });
  tree.parents.forEach((p, j) => (p < 0 ? holder : bones[p]).add(bones[j]));
  const goalBones = tree.goals.map(() => new Bone());
  for (const g of goalBones) holder.add(g);
  const all = [holder, ...bones, ...goalBones];
  const mesh = new SkinnedMesh(new BufferGeometry(), new MeshBasicMaterial());
  mesh.add(holder);
  mesh.bind(new Skeleton(all));
  const iks: IK[] = tree.goals.map((g, k) => {
    const links: { index: number }[] = [];
    for (let j = tree.parents[g]; j >= 0; j = tree.parents[j]) links.push({ index: 1 + j });
    return { target: 1 + bones.length + k, effector: 1 + g, links, iteration: 1 };
  });
  const solver = new CCDIKSolver(mesh, iks);
  const v = new Vector3();
  const error = (t: V3[]) => {
    let e = 0;
    for (let k = 0; k < t.length; k++) e = Math.max(e, dist(v.setFromMatrixPosition(bones[tree.goals[k]].matrixWorld).toArray(), t[k]));
    return e;
  };
  return (t) => {
    for (const b of bones) b.quaternion.identity();
    goalBones.forEach((b, k) => b.position.set(...t[k]));
    mesh.updateMatrixWorld(true);
    let e = error(t);
    for (let i = 0; i < MAX_ITERATIONS && e > TOLERANCE; i++) {
      solver.update();
      e = error(t);
    }
    return e;
  };
}

function closedChain(tree: Tree): (t: V3[]) => number {
  const links = tree.offsets.map(() => new Link());
  const joints: Joint[] = [];
  tree.parents.forEach((p, j) => {
    if (p < 0) {
      links[j].setPosition(...tree.offsets[j]);
      return;
    }
    // One 3-DoF joint per bone, at the parent joint, as in our rig.
    const joint = new Joint();
    joint.setDoF(DOF.EX, DOF.EY, DOF.EZ);
    links[p].addChild(joint);
    links[j].setPosition(...tree.offsets[j]);
    joint.addChild(links[j]);
    joints.push(joint);
  });
  const goals = tree.goals.map((g) => {
    const goal = new Goal();
    goal.setDoF(DOF.X, DOF.Y, DOF.Z);
    goal.makeClosure(links[g]);
    return goal;
  });
  const solver = new Solver([links[0], ...goals]);
  // Its default divergence test stops at once on a straight (singular) rest pose: disabled.
  Object.assign(solver, { maxIterations: MAX_ITERATIONS, translationConvergeThreshold: TOLERANCE, stallThreshold: 1e-7, divergeThreshold: 1e9 });
  const w = [0, 0, 0];
  return (t) => {
    for (const j of joints) j.setDoFValues(0, 0, 0);
    goals.forEach((g, k) => g.setPosition(...t[k]));
    solver.solve();
    let e = 0;
    for (let k = 0; k < t.length; k++) {
      links[tree.goals[k]].getWorldPosition(w);
      e = Math.max(e, dist(w, t[k]));
    }
    return e;
  };
}

const us = (ms: number) => (ms * 1000).toFixed(ms < 0.01 ? 2 : 1);

export default async function run(): Promise<BenchSection> {
  loadSkeg();
  const rows: (string | number)[][] = [];
  const notes: string[] = [];
  for (const [tree, seed, angle] of [[chain(8), 8, 0.8], [chain(20), 20, 0.5], [body(), 4, 0.6]] as const) {
    const sets = targets(tree, TARGETS, seed, angle);
    const steps: number[] = [];
    const solvers: [string, (t: V3[]) => number][] = [
      ['Skeg (WASM DLS)', ours(tree, steps)],
      ['three.js CCDIKSolver', ccd(tree)],
      ['closed-chain-ik', closedChain(tree)],
    ];
    let base = NaN;
    for (const [name, solve] of solvers) {
      const r = measure(sets, solve);
      const s = summarize(r.times);
      const err = summarize(r.errors);
      if (Number.isNaN(base)) base = s.median;
      rows.push([
        tree.name,
        name,
        `${((100 * r.ok) / sets.length).toFixed(1)} %`,
        us(s.median),
        us(s.p95),
        (err.median * 1000).toFixed(3),
        Number.isNaN(base) || name.startsWith('Skeg') ? '1' : `${(s.median / base).toFixed(0)}×`,
      ]);
      if (name.startsWith('Skeg')) {
        const st = summarize(steps.slice(WARMUP));
        notes.push(`Skeg on the ${tree.name}: median ${st.median} iterations per solve, p95 ${st.p95}, max ${Math.max(...steps)}.`);
      }
      console.log(`${tree.name} / ${name}: ${r.ok}/${sets.length}, median ${us(s.median)} µs, p95 ${us(s.p95)} µs`);
    }
  }
  notes.unshift(
    `${TARGETS} targets per skeleton from random poses (seeded), each solve from the rest pose until every goal is within ${TOLERANCE * 1000} mm or ${MAX_ITERATIONS} iterations (CCD: ${MAX_ITERATIONS} \`update()\` calls of 1 iteration; closed-chain-ik: \`maxIterations = ${MAX_ITERATIONS}\`, no SVD). Time per solve includes resetting the pose and setting the targets; ${WARMUP} warm-up solves first.`,
    'Skeg: default settings (damping 0.3·|e|, rest pull 0.05), `solve({ maxSteps: 100, tolerance: 1e-3 })`, step angle 0.5 rad. CCD turns each joint (all its children together); Skeg and closed-chain-ik have a 3-DoF joint per bone (the same for chains).',
  );
  // Interactive dragging: one elementary step per frame while the goals follow a smoothly
  // moving pose of the same skeleton (so they stay reachable together).
  const dragRows: (string | number)[][] = [];
  for (const tree of [chain(20), body()]) {
    const rand = rng(7);
    const ax = axes(tree.parents.length, rand);
    const phase = ax.map(() => 2 * Math.PI * rand());
    const rig = Rig.fromJSON(docOf(tree));
    const times: number[] = [];
    let worst = 0;
    const errors: number[] = [];
    const frames = 3000;
    for (let f = 0; f < frames + 100; f++) {
      const a = f * 0.01;
      const goalsNow = pose(tree, (j) => ax[j], (j) => 0.5 * Math.sin(a + phase[j]));
      for (let g = 0; g < tree.goals.length; g++) rig.setGoal(`j${tree.goals[g]}`, goalsNow[g]);
      if (f === 0) rig.solve({ maxSteps: Infinity }); // grab: start from a solved pose
      const t0 = performance.now();
      const r = rig.step();
      if (f >= 100) {
        times.push(performance.now() - t0);
        worst = Math.max(worst, r.maxRotation);
        errors.push(r.error);
      }
    }
    const s = summarize(times);
    const e = summarize(errors);
    dragRows.push([tree.name, frames, us(s.median), us(s.p95), worst.toFixed(3), (e.median * 1000).toFixed(2), (e.p95 * 1000).toFixed(2)]);
    rig.dispose();
  }
  // Hinged knees: the step turns a hinged bone only about its axis (its Jacobian columns), and
  // the pose update clamps the angle to the range (folding back at a straight bound). The legs
  // start straight, on the edge of it.
  const hingeRows: (string | number)[][] = [];
  const legTree = legs();
  const legSets = legTargets(legTree, TARGETS, 11);
  const hinge = { hinge: { axis: [1, 0, 0] as [number, number, number], min: 0, max: 2.6 } };
  for (const [name, doc] of [
    ['free knees (no limit)', docOf(legTree)],
    ['hinged knees, 0 … 2.6 rad', docOf(legTree, Object.fromEntries(legTree.knees.map((k) => [k, hinge])))],
  ] as const) {
    const steps: number[] = [];
    const r = measure(legSets, ours(legTree, steps, doc));
    const s = summarize(r.times);
    const st = summarize(steps.slice(WARMUP));
    hingeRows.push([legTree.name, name, `${((100 * r.ok) / legSets.length).toFixed(1)} %`, us(s.median), us(s.p95), st.median, st.p95, Math.max(...steps.slice(WARMUP))]);
    console.log(`${legTree.name} / ${name}: ${r.ok}/${legSets.length}, median ${us(s.median)} µs, iterations ${st.median} / ${st.p95}`);
  }
  const markdown =
    table(['skeleton', 'solver', 'success (≤ 1 mm)', 'median µs', 'p95 µs', 'median error mm', 'median vs Skeg'], rows) + '\n\n' + notes.join('\n\n') +
    '\n\nDragging: `step()` once per frame (default 0.1 rad step angle) while the goals follow a smoothly moving pose of the skeleton (joints swinging ±0.5 rad, 0.01 rad per frame); time per step, the largest joint rotation seen, and how far the goals lag behind their moving targets.\n\n' +
    table(['skeleton', 'frames', 'median µs per step', 'p95 µs', 'largest joint turn per step (rad)', 'median lag mm', 'p95 lag mm'], dragRows) +
    `\n\nHinge limits: the step knows the hinge (a hinged bone's columns of J and its rest pull lie along the hinge axis); the pose update clamps the angle to the range, except that a step asked past a bound where the limb is straight (both bones in line, where no small turn shortens it) folds back into the range. Measured on these targets on 2026-12-18: with a 3-DoF step projected onto the hinge after it, 84.5 % reached, median 14 iterations, p95 100, median 18.3 µs; with the hinge-aware step but no fold, 97.5 %, median 6, p95 10 (the misses: knees bent less than 0.3 rad, from straight). Two legs from a fixed hip, goals on both ankles, ${TARGETS} targets from poses with the hips turned ≤ 0.8 rad and the knees bent 0.05 … 2.2 rad about their hinge axis (reachable with the hinge); every solve starts from the straight rest pose, on the edge of the hinge's range. Same Skeg settings as above.\n\n` +
    table(['skeleton', 'knees', 'success (≤ 1 mm)', 'median µs', 'p95 µs', 'median iterations', 'p95 iterations', 'max iterations'], hingeRows);
  return { title: 'IK: cold solves to 1 mm', markdown };
}
