// Bad input at the WASM boundary, through the test build (rust/pkg-test from `npm run
// build:wasm:test`: the release build plus the `test-hooks` feature, so bad input and traps take
// the shipped paths; build-flavour.test.ts checks that the release module has no hook): every
// exported method of RawRig / RawBody / RawGait, called through the TS wrappers (Rig, Body, Gait, Character) and
// directly on the raw classes, with NaN, ±Infinity, negative / fractional / huge indices and
// wrong lengths. Each call must throw an Error (never a trap) with a message that names the
// problem, and leave the object as it was (positions bit-identical before and after).
// Then the trap path: a deliberate Rust panic (the test hook debugPanic) surfaces as a clear
// Error, and what stays usable afterwards is measured.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it, vi } from 'vitest';
import { debugPanic, type RawRig as HookedRawRig } from '../../rust/pkg-test/skeg.js';
import { RawBody, RawGait, RawRig } from '../../rust/pkg/skeg.js';
import { Body } from '../../web/src/body.js';
import { Character } from '../../web/src/character.js';
import { Gait } from '../../web/src/gait.js';
import { Rig, rawRigOf } from '../../web/src/rig.js';
import { initFromBytes, wasmMemory } from '../../web/src/wasm.js';

// The release glue (imported by the library's wrappers and above) is the test build's here.
vi.mock('../../rust/pkg/skeg.js', () => import('../../rust/pkg-test/skeg.js'));
beforeAll(() => initFromBytes(readFileSync(new URL('../../rust/pkg-test/skeg_bg.wasm', import.meta.url))));

const read = (name: string) => readFileSync(new URL(`../../public/characters/${name}.json`, import.meta.url), 'utf8');
const PENGUIN = JSON.parse(read('penguin'));
const NON_FINITE = [NaN, Infinity, -Infinity];
const BAD_INDICES = [NaN, Infinity, -Infinity, -1, 1.5, 2 ** 32, 1e20];

/** A number as the module's messages print it (Rust's Display: inf, -inf, NaN; 1e20 in full). */
const shown = (v: number) => (Number.isNaN(v) ? 'NaN' : v === Infinity ? 'inf' : v === -Infinity ? '-inf' : String(v));
const escape = (s: string) => s.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');
/** The whole message "`name` must be … got `v`": it names the field and the value given. */
const refused = (name: string, v: number | string) => new RegExp(`^${escape(name)} must be .*, got ${escape(typeof v === 'number' ? shown(v) : v)}$`);
/** What a non-finite target, translation or root position gets (it names neither the field nor the value). */
const TARGET = /^target coordinates must be finite numbers within 1e5 m of the origin$/;
const snake = (key: string) => key.replace(/[A-Z]/g, (c) => `_${c.toLowerCase()}`);

/** Runs `f`, which must throw an Error (not a trap) whose message matches `pattern`. */
function rejects(f: () => unknown, pattern: RegExp, what: string): string {
  let caught: unknown = null;
  try {
    f();
  } catch (e) {
    caught = e;
  }
  if (caught === null) throw new Error(`${what}: did not throw`);
  expect(caught, what).toBeInstanceOf(Error);
  expect(caught, what).not.toBeInstanceOf(WebAssembly.RuntimeError);
  const message = (caught as Error).message;
  expect(message, what).toMatch(pattern);
  return message;
}

interface RigState {
  positions: number[];
  rotations: number[];
  goals: number;
  root: string;
  settings: string;
}

function rigState(rig: Rig): RigState {
  return { positions: Array.from(rig.positions()), rotations: Array.from(rig.boneRotations()), goals: rig.goalCount, root: rig.root, settings: JSON.stringify(rig.settings) };
}

/** A rig posed away from rest, with one goal (id returned), so that "unchanged" means something. */
function posedRig(): { rig: Rig; goal: number } {
  const rig = Rig.fromJSON(PENGUIN.skeleton);
  const goal = rig.setGoal('flipperL', [0.35, 0.6, 0.1]);
  rig.solve({ maxSteps: 5 });
  return { rig, goal };
}

describe('Rig and RawRig reject bad numbers and indices, and change nothing', () => {
  it('through the Rig wrapper', () => {
    const { rig, goal } = posedRig();
    const before = rigState(rig);
    let calls = 0;
    const no = (f: () => unknown, pattern: RegExp, what: string) => {
      rejects(f, pattern, what);
      expect(rigState(rig), what).toEqual(before);
      calls++;
    };
    for (const v of NON_FINITE) {
      no(() => rig.setGoal('head', [v, 0.8, 0]), TARGET, `setGoal target ${v}`);
      no(() => rig.setGoal('head', [0, 0.8, 0], { weight: v }), refused('goal weight', v), `setGoal weight ${v}`);
      no(() => rig.setGoalTarget(goal, [0, v, 0]), TARGET, `setGoalTarget ${v}`);
      no(() => rig.solve({ tolerance: v }), refused('tolerance', v), `solve tolerance ${v}`);
      no(() => rig.solve({ stepAngle: v }), refused('step_angle', v), `solve stepAngle ${v}`);
      no(() => rig.translate([0, 0, v]), TARGET, `translate ${v}`);
      no(() => rig.setPose(rig.boneRotations().slice(), [v, 0, 0]), TARGET, `setPose root ${v}`);
      const rotations = Array.from(rig.boneRotations());
      rotations[5] = v;
      no(() => rig.setPose(rotations, [0.11, 0, 0.03]), /^invalid pose: bone 1 has a zero or non-finite quaternion$/, `setPose rotation ${v}`);
      for (const key of ['stepAngle', 'targetStep', 'dampingGain', 'dampingMin', 'restGain'] as const) {
        no(() => rig.setSettings({ [key]: v }), refused(snake(key), v), `setSettings ${key} ${v}`);
      }
    }
    for (const id of BAD_INDICES) {
      no(() => rig.setGoalTarget(id, [0, 0.5, 0]), refused('goal id', id), `setGoalTarget id ${id}`);
      no(() => rig.removeGoal(id), refused('goal id', id), `removeGoal id ${id}`);
    }
    for (const steps of [NaN, -1, 1.5, -Infinity, 2 ** 33]) no(() => rig.solve({ maxSteps: steps }), refused('maxSteps', steps), `solve maxSteps ${steps}`);
    no(() => rig.removeGoal(goal + 1), new RegExp(`^there is no goal with id ${goal + 1}$`), 'removeGoal of an unknown id');
    no(() => rig.setGoal('nope', [0, 0, 0]), /^there is no joint named 'nope'$/, 'setGoal unknown joint');
    no(() => rig.setGoal('head', [0, 0, 0], { weight: 0 }), refused('goal weight', 0), 'setGoal weight 0');
    no(() => rig.setGoal('head', [0, 0, 0], { weight: -1 }), refused('goal weight', -1), 'setGoal weight -1');
    no(() => rig.setGoal('head', [0, 0, 0], { axes: '' }), /^axes must name at least one of x, y, z$/, 'setGoal no axes');
    no(() => rig.setGoal('head', [0, 0, 0], { axes: 'w' }), refused('axes', "'w'"), 'setGoal axis w');
    no(() => rig.setGoal('head', [0, 0, 0], { kind: 'sideways' as never }), refused('goal kind', "'sideways'"), 'setGoal kind');
    no(() => rig.setGoal('head', [0, 0] as never), /^target must be \[x, y, z\] or \{x, y, z\}$/, 'setGoal 2-vector');
    no(() => rig.setRoot('nope'), /^there is no joint named 'nope'$/, 'setRoot unknown');
    const poseLength = (n: number) => new RegExp(`^invalid pose: expected ${4 * rig.boneCount} numbers \\(x, y, z, w per bone\\), got ${n}$`);
    no(() => rig.setPose([0, 0, 0, 1], [0, 0, 0]), poseLength(4), 'setPose too short');
    no(() => rig.setPose(new Array(4 * rig.boneCount + 4).fill(0), [0, 0, 0]), poseLength(4 * rig.boneCount + 4), 'setPose too long');
    no(() => rig.jointPosition('nope'), /^there is no joint named 'nope'$/, 'jointPosition unknown');
    expect(calls).toBe(3 * 13 + 7 * 2 + 5 + 12);
    rig.dispose();
    rejects(() => rig.positions(), /^this Rig was disposed$/, 'positions after dispose');
    rejects(() => rig.step(), /^this Rig was disposed$/, 'step after dispose');
  });

  it('on the raw class directly (numbers wasm-bindgen would otherwise coerce)', () => {
    const { rig, goal } = posedRig();
    const raw = rawRigOf(rig);
    const before = rigState(rig);
    const no = (f: () => unknown, pattern: RegExp, what: string) => {
      rejects(f, pattern, what);
      expect(rigState(rig), what).toEqual(before);
    };
    for (const v of BAD_INDICES) {
      // NaN would have become goal 0 (and 1.5 goal 1) through a u32 parameter: removed silently.
      no(() => raw.removeGoal(v), refused('goal id', v), `removeGoal(${v})`);
      no(() => raw.setGoalTarget(v, 0, 0.5, 0), refused('goal id', v), `setGoalTarget(${v})`);
      no(() => raw.setGoal('head', 0, 0.8, 0, v, 1, 0, 0), refused('axes', v), `setGoal axes ${v}`);
      no(() => raw.setGoal('head', 0, 0.8, 0, 7, 1, v, 0), refused('goal kind', v), `setGoal kind ${v}`);
      no(() => raw.setGoal('head', 0, 0.8, 0, 7, 1, 0, v), refused('chain', v), `setGoal chain ${v}`);
    }
    for (const v of [0, 8, 255]) no(() => raw.setGoal('head', 0, 0.8, 0, v, 1, 0, 0), new RegExp(`^axes must be a non-empty subset of x, y, z \\(bits 1\\.\\.7\\), got ${v}$`), `setGoal axes ${v}`);
    no(() => raw.setGoal('head', 0, 0.8, 0, 7, 1, 3, 0), /^goal kind must be 0 \(equality\), 1 \(atLeast\) or 2 \(atMost\), got 3$/, 'setGoal kind 3');
    no(() => raw.setMobility(new Float64Array(3)), new RegExp(`^mobility needs one value per bone \\(${rig.boneCount}\\), got 3$`), 'setMobility count');
    for (const v of NON_FINITE) {
      no(() => raw.setGoal('head', v, 0.8, 0, 7, 1, 0, 0), TARGET, `raw setGoal x ${v}`);
      no(() => raw.setGoalTarget(goal, 0, 0, v), TARGET, `raw setGoalTarget z ${v}`);
      no(() => raw.solve(10, v, 0.5), refused('tolerance', v), `raw solve tolerance ${v}`);
      // (Infinity steps are allowed: NaN stands for it here.)
      no(() => raw.solve(v === Infinity ? NaN : v, 1e-3, 0.5), refused('maxSteps', v === Infinity ? NaN : v), `raw solve maxSteps ${v}`);
      no(() => raw.setSettings(v, 0.4, 0.3, 1e-3, 0.05), refused('step_angle', v), `raw setSettings ${v}`);
      no(() => raw.translate(v, 0, 0), TARGET, `raw translate ${v}`);
      no(() => raw.setPose(new Float32Array(raw.boneRotationsLen()).fill(v), 0, 0, 0), /^invalid pose: bone 0 has a zero or non-finite quaternion$/, `raw setPose rotations ${v}`);
    }
    no(() => raw.setPose(new Float32Array(3), 0, 0, 0), new RegExp(`^invalid pose: expected ${raw.boneRotationsLen()} numbers \\(x, y, z, w per bone\\), got 3$`), 'raw setPose wrong length');
    no(() => raw.setRoot(''), /^there is no joint named ''$/, 'raw setRoot empty name');
    rejects(() => RawRig.fromJSON('{'), /^invalid skeleton document: EOF while parsing an object at line 1 column 1$/, 'fromJSON truncated');
    rejects(() => RawRig.fromJSON('{"joints": [{"name": "a", "position": [0, 0, 1e999]}], "bones": []}'), /^invalid skeleton document: number out of range at line 1 column 50$/, 'fromJSON 1e999');
    rejects(() => RawRig.fromAdjacency(new Uint8Array(5), new Float32Array(6)), /^the adjacency matrix must have 2 × 2 = 4 entries for 2 joints, got 5$/, 'fromAdjacency wrong matrix size');
    rejects(() => RawRig.fromAdjacency(new Uint8Array([0, 1, 1, 0]), new Float32Array([0, 0, 0, NaN, 1, 0])), /^joint 'j1' has a NaN or infinite coordinate$/, 'fromAdjacency NaN');
    rejects(() => Rig.fromAdjacency([[0, 1], [1, 0]], [[0, 0, 0], [0, 1]]), /^position 1 must have 3 coordinates, got 2$/, 'fromAdjacency short position');
    rig.dispose();
  });
});

describe('Body and RawBody reject bad numbers and indices, and change nothing', () => {
  function boundBody(): { rig: Rig; body: Body } {
    const rig = Rig.fromJSON(PENGUIN.skeleton);
    const body = Body.forRig(rig, PENGUIN.body, { maxVertices: 1 << 15, maxTriangles: 1 << 16 });
    body.polygonize({ resolution: 24 });
    return { rig, body };
  }

  function bodyState(body: Body) {
    const v = body.vertexCount;
    return { sources: body.sourceCount, vertices: v, triangles: body.triangleCount, positions: Array.from(body.positions().subarray(0, 3 * v)) };
  }

  it('through the Body wrapper and the raw class', () => {
    const { rig, body } = boundBody();
    const before = bodyState(body);
    const raw = (body as unknown as { raw: RawBody }).raw;
    const no = (f: () => unknown, pattern: RegExp, what: string) => {
      rejects(f, pattern, what);
      expect(bodyState(body), what).toEqual(before);
    };
    for (const v of NON_FINITE) {
      const SOURCE = /^source position must be finite numbers \(metres\)$/;
      no(() => body.addBall(v, 0, 0, 1, { radius: 0.1 }), SOURCE, `addBall x ${v}`);
      no(() => body.addBall(0, 0, 0, v, { radius: 0.1 }), refused('strength', v), `addBall strength ${v}`);
      no(() => body.addBall(0, 0, 0, 1, { radius: v }), refused('radius', v), `addBall radius ${v}`);
      no(() => body.addCapsule([0, 0, 0], [0, v, 0], 1, { radius: 0.1 }), SOURCE, `addCapsule ${v}`);
      no(() => body.addGroup('g' + String(v), { color: [v, 0, 0] }), /^colour components must be finite$/, `addGroup colour ${v}`);
      no(() => body.setBounds([v, 0, 0], [1, 1, 1]), new RegExp(`^box min \\[${escape(shown(v))}, 0, 0\\] must be below max \\[1, 1, 1\\], finite$`), `setBounds ${v}`);
      no(() => body.polygonize({ iso: v, resolution: 24 }), Number.isNaN(v) ? /^iso and cell size must be numbers \(0: the body's\), got NaN and 0$/ : refused('iso', v), `polygonize iso ${v}`);
      no(() => body.polygonize({ cellSize: v }), Number.isNaN(v) ? /^iso and cell size must be numbers \(0: the body's\), got 0 and NaN$/ : refused('cell size', v), `polygonize cellSize ${v}`);
      const p = Array.from(rig.positions());
      p[4] = v;
      no(() => body.place(p, rig.boneRotations()), /^pose contains NaN or infinite numbers$/, `place position ${v}`);
    }
    for (const v of BAD_INDICES) {
      no(() => body.addBall(0, 0, 0, 1, { radius: 0.1, group: v }), refused('group', v), `addBall group ${v}`);
      no(() => raw.addBall(0, 0, 0, 1, 0.1, 0, 0, v, -1, 0, 0), refused('kernel code', v), `raw addBall kernel ${v}`);
      no(() => raw.addCapsule(0, 0, 0, 0, 1, 0, 1, 0.1, 0, v, 0, -1, 0, 0), refused('group', v), `raw addCapsule group ${v}`);
      no(() => body.setBlend(v, 0), refused('group', v), `setBlend ${v}`);
      no(() => raw.polygonize(0.5, 0, v), refused('resolution', v), `raw polygonize resolution ${v}`);
      rejects(() => new Body({ maxVertices: v }), refused('maxVertices', v), `new Body maxVertices ${v}`);
      rejects(() => new RawBody(1024, v), refused('maxTriangles', v), `new RawBody maxTriangles ${v}`);
    }
    no(() => body.addBall(0, 0, 0, 0, { radius: 0.1 }), refused('strength', 0), 'addBall strength 0');
    no(() => body.addBall(0, 0, 0, 1, { radius: 0.1, group: 'nope' }), /^group 'nope' does not exist$/, 'addBall unknown group');
    no(() => body.addBall(0, 0, 0, 1, { radius: 0.1, kernel: 'cubic' as never }), /^unknown kernel code 99 \(0 polynomial, 1 inverseSquare, 2 three\)$/, 'addBall unknown kernel');
    no(() => body.addBall(0, 0, 0, 1, { radius: 0.1, color: 'red' }), /^colour 'red' must be #rgb or #rrggbb$/, 'addBall colour name');
    no(() => body.addGroup('body'), /^group 'body' is declared twice$/, 'addGroup repeated name');
    no(() => body.setBounds([1, 1, 1], [0, 0, 0]), /^box min \[1, 1, 1\] must be below max \[0, 0, 0\], finite$/, 'setBounds min > max');
    no(() => body.polygonize({ resolution: 1e6 }), /^resolution must be between 1 and 1024 cells, got 1000000$/, 'polygonize resolution 1e6');
    no(() => body.polygonize({ cellSize: -0.01 }), refused('cell size', -0.01), 'polygonize cellSize < 0');
    const joints = rig.jointCount;
    no(() => body.place(rig.positions().subarray(0, 6), rig.boneRotations()), new RegExp(`^pose has 6 position numbers, expected ${3 * joints}$`), 'place short positions');
    no(() => raw.place(new Float32Array(3), new Float32Array(4)), new RegExp(`^pose has 3 position numbers, expected 3 per joint \\(${3 * joints}\\)$`), 'raw place wrong lengths');
    rejects(() => RawBody.fromDoc('{"sources": []}', ['a', 'b'], new Uint32Array([0, 5]), new Float32Array(6), 0, 0), /^bone list refers to joint 5, but the rig has 2 joints$/, 'fromDoc bone index out of range');
    rejects(() => RawBody.fromDoc('{"sources": []}', ['a'], new Uint32Array(), new Float32Array(2), 0, 0), /^rest positions hold 2 numbers, expected 3 per joint \(3\)$/, 'fromDoc short rest positions');
    rejects(() => RawBody.fromDoc('{"sources": [], "iso": -1}', ['a'], new Uint32Array(), new Float32Array(3), 0, 0), /^body document: iso must be a positive finite number, got -1$/, 'fromDoc iso -1');
    rejects(() => new Body({ maxVertices: 2 ** 25 }), refused('maxVertices', 2 ** 25), 'new Body above the capacity limit');
    // A grid too large is found while meshing: refused, and (as documented) the mesh is then empty.
    rejects(() => body.polygonize({ cellSize: 1e-6 }), /^the grid would need 880002 cells along x \(at most 1024\); use a larger cell size or a smaller resolution$/, 'polygonize cellSize 1e-6');
    expect(body.vertexCount).toBe(0);
    expect(body.polygonize({ resolution: 24 }).vertices).toBe(before.vertices);
    body.dispose();
    rig.dispose();
  });
});

describe('Gait, RawGait and Character reject bad input, and change nothing', () => {
  it('through the wrappers and the raw class', () => {
    const c = Character.fromJSON(read('penguin'));
    c.walk();
    c.tick(0.2);
    const gait = c.gait!;
    const raw = (gait as unknown as { raw: RawGait }).raw;
    const state = () => ({ rig: rigState(c.rig), gait: gait.state(), stride: gait.stride });
    const before = state();
    const no = (f: () => unknown, pattern: RegExp, what: string) => {
      rejects(f, pattern, what);
      expect(state(), what).toEqual(before);
    };
    for (const v of NON_FINITE) {
      no(() => c.turn(v), refused('gait: turn angle', v), `turn ${v}`);
      no(() => (gait.stride = v), refused('gait: stride', v), `stride ${v}`);
      no(() => gait.setStepSeconds(v), refused('gait: stepSeconds', v), `setStepSeconds ${v}`);
      // (The document's numbers are printed as JavaScript prints them.)
      rejects(() => new Gait(Rig.fromJSON(PENGUIN.skeleton), { ...PENGUIN.gait, lift: v }), refused('gait: lift', String(v)), `new Gait lift ${v}`);
    }
    no(() => c.turn(100), refused('gait: turn angle', 100), 'turn 100 rad');
    no(() => (gait.stride = -1), refused('gait: stride', -1), 'stride -1');
    no(() => gait.setStepSeconds(0), refused('gait: stepSeconds', 0), 'setStepSeconds 0');
    // tick(dt) takes the loop's dt: NaN, ±Infinity and negative are documented as no time.
    for (const dt of [NaN, -Infinity, -1, 0]) {
      c.tick(dt);
      expect(state(), `tick(${dt})`).toEqual(before);
    }
    const other = Rig.fromJSON({ joints: [{ name: 'a', position: [0, 0, 0] }, { name: 'b', position: [0, 1, 0] }], bones: [['a', 'b']] });
    no(() => raw.walk(rawRigOf(other)), /^this gait was built for a rig of 14 joints, not 2$/, 'raw walk on another rig');
    no(() => raw.tick(rawRigOf(other), 0.1), /^this gait was built for a rig of 14 joints, not 2$/, 'raw tick on another rig');
    no(() => raw.turn(rawRigOf(c.rig), NaN), refused('gait: turn angle', NaN), 'raw turn NaN');
    rejects(() => new RawGait(rawRigOf(other), '{"leftFoot": "a", "rightFoot": "b", "head": "c"}'), /^gait: the head joint 'c' is not in the skeleton$/, 'raw gait unknown head');
    rejects(() => new RawGait(rawRigOf(other), '{"leftFoot": "a", "rightFoot": "a", "head": "b"}'), /^gait: joint 'a' is named for two roles \(feet, head and front must differ\)$/, 'raw gait same joint twice');
    rejects(() => new RawGait(rawRigOf(other), '{"leftFoot": "a"'), /^gait: EOF while parsing an object at line 1 column 16$/, 'raw gait truncated JSON');
    // JSON.parse reads 1e999 as Infinity: the gait names the stride.
    rejects(() => Character.fromJSON(read('penguin').replace('"stride": 0.14', '"stride": 1e999')), /^gait: stride must be a finite number, got Infinity$/, 'character stride 1e999');
    rejects(() => Character.fromJSON('{"name": "x", "skeleton": {"joints": [], "bones": []}, "body": {"sources": []}}'), /^skeleton: a skeleton needs at least 2 joints and 1 bone$/, 'character empty skeleton');
    other.dispose();
    c.dispose();
  });
});

describe('a Rust panic (trap) inside WASM', () => {
  it('surfaces as an Error naming the call, and the module stays usable for new and untouched objects', () => {
    const control = Character.fromJSON(read('penguin'));
    const bystander = Rig.fromJSON(PENGUIN.skeleton); // exists during the traps, not involved
    const victim = Rig.fromJSON(PENGUIN.skeleton);
    const bytes = wasmMemory().buffer.byteLength;

    // Through a guarded method: the trap becomes an Error with a clear message.
    const message = rejects(() => (rawRigOf(victim) as unknown as HookedRawRig).debugPanic(), /^internal error in the Skeg WASM module \(RuntimeError: unreachable\) during RawRig\.debugPanic$/, 'trap in a method');
    expect(message).not.toContain('wasm-function');
    // The object whose method trapped stays borrowed by wasm-bindgen: every later call on it
    // is refused with an Error (never a second trap); it cannot even be freed.
    const ALIASING = /^recursive use of an object detected which would lead to unsafe aliasing in rust$/;
    rejects(() => victim.step(), ALIASING, 'the trapped object afterwards');
    rejects(() => victim.positions(), ALIASING, 'the trapped object afterwards');
    // The free test hook is not wrapped: it shows the bare trap.
    expect(() => debugPanic('bare')).toThrow(WebAssembly.RuntimeError);

    // Many traps in a row (each one leaves the frames of its panic on the shadow stack).
    for (let k = 0; k < 1000; k++) {
      try {
        debugPanic(`trap ${k}`);
      } catch (e) {
        if (!(e instanceof WebAssembly.RuntimeError)) throw e;
      }
    }

    // Objects made before the traps and untouched by them still work, and give the same numbers.
    bystander.setGoal('flipperL', [0.35, 0.6, 0.1]);
    const check = Rig.fromJSON(PENGUIN.skeleton);
    check.setGoal('flipperL', [0.35, 0.6, 0.1]);
    expect(bystander.solve({ maxSteps: 20 })).toEqual(check.solve({ maxSteps: 20 }));
    expect(Array.from(bystander.positions())).toEqual(Array.from(check.positions()));
    // New objects after the traps walk and mesh bit-identically to one made before them.
    const fresh = Character.fromJSON(read('penguin'));
    for (const c of [control, fresh]) {
      for (let k = 0; k < 3; k++) {
        c.walk();
        c.gait!.finish();
      }
    }
    expect(Array.from(fresh.rig.positions())).toEqual(Array.from(control.rig.positions()));
    const [a, b] = [fresh.polygonize(), control.polygonize()];
    expect(a).toEqual(b);
    expect(a.triangles).toBeGreaterThan(1000);
    expect(Array.from(fresh.body.positions().subarray(0, 3 * a.vertices))).toEqual(Array.from(control.body.positions().subarray(0, 3 * b.vertices)));
    console.log(`after 1 guarded + 1001 bare traps: new and untouched objects bit-identical; memory ${bytes} → ${wasmMemory().buffer.byteLength} bytes`);
    for (const o of [control, fresh, bystander, check]) o.dispose();
  });
});
