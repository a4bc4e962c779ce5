// The layouts of the arrays that cross the WASM boundary, through the real release build: the
// lengths the module reports equal the generated TypeScript constants (web/src/generated/
// layout.ts, which `cargo test` checks against rust/src/wasm/layout.rs), the values land under
// their names, and `Gait.readState` fills a caller's object in place.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { RawBody } from '../../rust/pkg/skeg.js';
import { Body } from '../../web/src/body.js';
import { Character, MAX_CHARACTER_BYTES, parseCharacter } from '../../web/src/character.js';
import { type GaitState } from '../../web/src/gait.js';
import { GAIT_JOINTS, GAIT_STATE, GRID_STATS, LIMITS, PART_RANGE, SOLVER_SETTINGS } from '../../web/src/generated/layout.js';
import { rawRigOf } from '../../web/src/rig.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

const read = (name: string) => readFileSync(new URL(`../../public/characters/${name}.json`, import.meta.url), 'utf8');

describe('the module reports the layouts TypeScript reads', () => {
  it('gait state and joints', () => {
    const c = Character.fromJSON(read('penguin'));
    const raw = (c.gait as unknown as { raw: { stateLen(): number; joints(): Uint32Array } }).raw;
    expect(raw.stateLen()).toBe(GAIT_STATE.LEN);
    expect(GAIT_STATE.LEN).toBe(22);
    expect(raw.joints().length).toBe(GAIT_JOINTS.LEN);
    const [left, right, head] = c.gait!.joints();
    expect([c.rig.jointNames[left], c.rig.jointNames[right], c.rig.jointNames[head]]).toEqual(['footL', 'footR', 'head']);
    c.dispose();
  });

  it('solver settings, by name', () => {
    const c = Character.fromJSON(read('penguin'));
    const s = rawRigOf(c.rig).settings();
    expect(s.length).toBe(SOLVER_SETTINGS.LEN);
    c.rig.setSettings({ stepAngle: 0.125, targetStep: 0.25, dampingGain: 0.375, dampingMin: 0.0625, restGain: 0.5 });
    const t = rawRigOf(c.rig).settings();
    expect([t[SOLVER_SETTINGS.STEP_ANGLE], t[SOLVER_SETTINGS.TARGET_STEP], t[SOLVER_SETTINGS.DAMPING_GAIN], t[SOLVER_SETTINGS.DAMPING_MIN], t[SOLVER_SETTINGS.REST_GAIN]]).toEqual([0.125, 0.25, 0.375, 0.0625, 0.5]);
    expect(c.rig.settings).toEqual({ stepAngle: 0.125, targetStep: 0.25, dampingGain: 0.375, dampingMin: 0.0625, restGain: 0.5 });
    c.dispose();
  });

  it('grid stats and part ranges', () => {
    const body = new Body({ maxVertices: 1 << 14, maxTriangles: 1 << 15 });
    body.addBall(0, 0, 0, 1, { radius: 0.5 });
    const mesh = body.polygonize({ resolution: 20 });
    const raw = (body as unknown as { raw: RawBody }).raw;
    const g = raw.gridStats();
    expect(g.length).toBe(GRID_STATS.LEN);
    const stats = body.gridStats();
    expect(stats.cells).toEqual([g[GRID_STATS.CELLS], g[GRID_STATS.CELLS + 1], g[GRID_STATS.CELLS + 2]]);
    // A ball of support radius 0.5 at resolution 20: a cubic box of 22 cells of 5 cm (1 m and a
    // cell of margin each side); 64 bricks, all touched, 10 evaluated.
    expect(stats.cells).toEqual([22, 22, 22]);
    expect(stats.cellSize).toBeCloseTo(0.05, 7);
    expect([stats.bricks, stats.touched, stats.evaluated]).toEqual([64, 64, 10]);
    const r = raw.partRange(0);
    expect(r.length).toBe(PART_RANGE.LEN);
    expect([r[PART_RANGE.FIRST_VERTEX], r[PART_RANGE.VERTICES], r[PART_RANGE.FIRST_TRIANGLE], r[PART_RANGE.TRIANGLES]]).toEqual([0, mesh.vertices, 0, mesh.triangles]);
    body.dispose();
  });

  it('the shared limits: default capacities and the file size', () => {
    const raw = new RawBody(0, 0); // 0: the Rust side's defaults, the limits the buffers grow to
    expect([raw.vertexLimit, raw.triangleLimit]).toEqual([LIMITS.DEFAULT_MAX_VERTICES, LIMITS.DEFAULT_MAX_TRIANGLES]);
    expect([raw.maxVertices, raw.maxTriangles]).toEqual([4096, 8192]); // they start small
    raw.free();
    const body = new Body();
    expect(body.limits).toEqual({ vertices: 131_072, triangles: 262_144 });
    body.dispose();
    expect(MAX_CHARACTER_BYTES).toBe(8 << 20);
    const big = `{"name": "x", "pad": "${' '.repeat(LIMITS.MAX_CHARACTER_BYTES)}"}`;
    expect(() => parseCharacter(big)).toThrow(`the limit is ${LIMITS.MAX_CHARACTER_BYTES}`);
  });
});

describe('Gait.readState', () => {
  it('fills the caller-owned object in place with what state() decodes', () => {
    const c = Character.fromJSON(read('penguin'));
    const gait = c.gait!;
    const out: GaitState = gait.state();
    const arrays = [out.head, out.rails.left, out.rails.right, out.rails.direction, out.rails];
    expect(out.phase).toBe('standing');
    expect(out.support).toBe('left');
    expect(out.walking).toBe(false);
    gait.setWalking(true);
    for (let frame = 0; frame < 30; frame++) c.tick(1 / 60);
    expect(gait.readState(out)).toBe(out);
    [out.head, out.rails.left, out.rails.right, out.rails.direction, out.rails].forEach((a, i) => expect(a).toBe(arrays[i]));
    expect(out).toEqual(gait.state());
    expect(out.walking).toBe(true);
    expect(out.phase).toBe('shift');
    // 0.5 s into the walk (measured: the shift phase, 3/7 of the way).
    expect(out.progress).toBeCloseTo(3 / 7, 12);
    // The head in the state is the rig's head joint (f64 in the state, f32 in the positions).
    const h = c.rig.jointPosition('head');
    out.head.forEach((v, k) => expect(v).toBeCloseTo(h[k]!, 6));
    expect(Math.hypot(...out.rails.direction)).toBeCloseTo(1, 9);
    gait.setWalking(false);
    gait.finish();
    gait.readState(out);
    expect(out.head).toBe(arrays[0]);
    expect(out.phase).toBe('standing');
    expect(out.steps).toBe(1);
    expect(out).toEqual(gait.state());
    c.dispose();
  });
});
