// Soak through the real WASM build in Node: 10 000 walk steps of a character (back and forth,
// so it stays near the origin where f32 views keep 1e-7 m) and 100 000 drag frames of a rig (a
// goal moved along a path that leaves the skeleton's reach, one solve step per frame).
// Bone lengths, rails, the fixed root and WASM memory (memory.buffer.byteLength constant
// after warm-up) are checked along the way. SKEG_SOAK_SCALE multiplies the counts (long run).
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { Character } from '../../web/src/character.js';
import { Rig } from '../../web/src/rig.js';
import { wasmMemory } from '../../web/src/wasm.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

const SCALE = Number(process.env.SKEG_SOAK_SCALE ?? 1);
const WALK_STEPS = 10_000 * SCALE;
const DRAG_FRAMES = 100_000 * SCALE;
const read = (name: string) => readFileSync(new URL(`../../public/characters/${name}.json`, import.meta.url), 'utf8');

function boneLengths(positions: Float32Array, bones: Uint32Array): number[] {
  const out: number[] = [];
  for (let i = 0; i < bones.length; i += 2) {
    const [a, b] = [bones[i]!, bones[i + 1]!];
    out.push(Math.hypot(positions[3 * a]! - positions[3 * b]!, positions[3 * a + 1]! - positions[3 * b + 1]!, positions[3 * a + 2]! - positions[3 * b + 2]!));
  }
  return out;
}

/** Largest relative change of a bone length. */
function worstBone(rest: number[], positions: Float32Array, bones: Uint32Array): number {
  return boneLengths(positions, bones).reduce((m, l, i) => Math.max(m, Math.abs(l - rest[i]!) / rest[i]!), 0);
}

describe('soak through WASM', () => {
  it(`walks ${WALK_STEPS} steps back and forth: bones rigid to 3e-6, feet on their rails to 2.5e-5 m, no sinking, memory flat`, () => {
    const c = Character.fromJSON(read('penguin'));
    const gait = c.gait!;
    const [footL, footR] = gait.joints();
    const rest = boneLengths(c.rig.positions(), c.rig.bones());
    let worst = 0;
    let worstRail = 0;
    let bytesAfterWarmUp = 0;
    let headBand = [Infinity, -Infinity];
    const legHeights: number[] = [];
    let maxRadius = 0;
    let n = 0;
    // 50 steps ahead, turn about (π, in 30° turning steps on the spot), 50 steps back, ...:
    // it stays within metres of the origin, where f32 views keep 1e-7 m. (Turns mixed with
    // queued presses are covered by rust/tests/walk_turns.rs.)
    const walk = gait.state();
    while (gait.readState(walk).steps < WALK_STEPS) {
      n++;
      const straight = n % 50 >= 25; // the turning steps, and the steps that bring the feet back onto the new rails, are not
      if (n % 50 === 0) c.turn(Math.PI);
      c.walk();
      gait.finish();
      const p = c.rig.positions();
      gait.readState(walk);
      const { rails, head } = walk;
      if (straight) {
        // Distance of each foot from its rail (a point and the common direction), horizontally.
        for (const [foot, rail] of [[footL, rails.left], [footR, rails.right]] as const) {
          const [dx, dz] = [p[3 * foot]! - rail[0], p[3 * foot + 2]! - rail[2]];
          worstRail = Math.max(worstRail, Math.abs(dx * rails.direction[2] - dz * rails.direction[0]));
        }
      }
      if (n % 20 === 0) {
        worst = Math.max(worst, worstBone(rest, p, c.rig.bones()));
        if (n > 100) headBand = [Math.min(headBand[0]!, head[1]), Math.max(headBand[1]!, head[1])];
        // The head's height whenever the feet stand level (the same stance every time).
        const along = (p[3 * footL]! - p[3 * footR]!) * rails.direction[0] + (p[3 * footL + 2]! - p[3 * footR + 2]!) * rails.direction[2];
        if (straight && Math.abs(along) < 1e-3) legHeights.push(head[1]);
        maxRadius = Math.max(maxRadius, Math.hypot(head[0], head[2]));
        if (!p.every(Number.isFinite)) throw new Error(`press ${n}: a joint position is not finite`);
      }
      // Meshed from the first press: the mesh buffers grow to the body's size then, as in a viewer.
      if (n % 1000 === 0 || n === 1) c.polygonize();
      if (n === 200) bytesAfterWarmUp = wasmMemory().buffer.byteLength;
    }
    const s = c.state()!;
    const mesh = c.polygonize();
    console.log(`walk soak: ${s.steps} steps (${n} presses), worst bone ${worst.toExponential(2)} (relative), worst straight-step rail distance ${worstRail.toExponential(2)} m, head height ${headBand[0]!.toFixed(4)} … ${headBand[1]!.toFixed(4)} m after the first turn, within ${maxRadius.toFixed(2)} m of the origin, memory ${bytesAfterWarmUp} → ${wasmMemory().buffer.byteLength} bytes, ${mesh.triangles} triangles`);
    // Measured (README): worst bone 1.2e-6, rails 1.0e-5 m, 182 level stances, drift 1.0e-5 m, the
    // head never below 0.8425 m, within 2.8 m of the origin. Asserted at 2–3×.
    expect(s.steps).toBe(WALK_STEPS);
    expect(s.phase).toBe('standing');
    expect(worst).toBeLessThan(3e-6);
    expect(worstRail).toBeLessThan(2.5e-5);
    // No drift: stance after stance, the head comes back to the same heights (1 mm), and never low.
    // The level stances come in a few kinds (which foot, which way), each with its own head
    // height within a few mm; drift would move that band over time. Compare the band of the
    // second quarter of the walk with the last quarter's.
    const q = Math.floor(legHeights.length / 4);
    const band = (xs: number[]) => [Math.min(...xs), Math.max(...xs)];
    const [early, late] = [band(legHeights.slice(q, 2 * q)), band(legHeights.slice(3 * q))];
    const drift = Math.max(Math.abs(late[0]! - early[0]!), Math.abs(late[1]! - early[1]!));
    console.log(`walk soak: head height in ${legHeights.length} level stances: ${early[0]!.toFixed(4)} … ${early[1]!.toFixed(4)} m in the second quarter, ${late[0]!.toFixed(4)} … ${late[1]!.toFixed(4)} m in the last: drift ${drift.toExponential(2)} m`);
    if (SCALE === 1) expect(legHeights).toHaveLength(182);
    else expect(legHeights.length).toBeGreaterThan(0.9 * 182 * SCALE);
    expect(drift).toBeLessThan(3e-5);
    expect(headBand[0]!).toBeGreaterThan(0.842);
    expect(maxRadius).toBeLessThan(6);
    expect(mesh.triangles).toBeGreaterThan(1000);
    expect(wasmMemory().buffer.byteLength).toBe(bytesAfterWarmUp);
    c.dispose();
  });

  it(`drags a joint for ${DRAG_FRAMES} frames, in and out of reach: bones rigid to 1.2e-6, root fixed, memory flat`, () => {
    const character = JSON.parse(read('penguin'));
    const rig = Rig.fromJSON(character.skeleton);
    const bones = rig.bones().slice();
    const rest = boneLengths(rig.positions(), bones);
    const root = rig.jointIndex(rig.root);
    const rootAt = Array.from(rig.positions().subarray(3 * root, 3 * root + 3));
    const pin = rig.setGoal('footR', rig.jointPosition('footR'), { weight: 4 });
    const id = rig.setGoal('flipperL', rig.jointPosition('flipperL'));
    let worst = 0;
    let bytesAfterWarmUp = 0;
    let minError = Infinity;
    let maxError = 0;
    for (let f = 1; f <= DRAG_FRAMES; f++) {
      // A loop of 10 s at 60 Hz whose far side is 1.6 m from the hip: beyond the arm's reach.
      const t = (f / 600) * 2 * Math.PI;
      rig.setGoalTarget(id, [0.3 + 0.9 * Math.sin(t), 0.6 + 0.7 * Math.sin(2 * t), 0.6 * Math.cos(t)]);
      const { error } = rig.step();
      if (f % 200 === 0) {
        const p = rig.positions();
        worst = Math.max(worst, worstBone(rest, p, bones));
        if (!p.every(Number.isFinite)) throw new Error(`frame ${f}: a joint position is not finite`);
        for (let k = 0; k < 3; k++) if (p[3 * root + k] !== rootAt[k]) throw new Error(`frame ${f}: the root moved`);
        minError = Math.min(minError, error);
        maxError = Math.max(maxError, error);
      }
      if (f === 1000) bytesAfterWarmUp = wasmMemory().buffer.byteLength;
    }
    console.log(`drag soak: ${DRAG_FRAMES} frames, worst bone ${worst.toExponential(2)} (relative), goal error ${minError.toExponential(2)} … ${maxError.toFixed(3)} m, memory ${bytesAfterWarmUp} → ${wasmMemory().buffer.byteLength} bytes`);
    expect(worst).toBeLessThan(1.2e-6); // measured 4.5e-7 (README)
    // It follows when it can (cm, one step per frame) and stretches towards the target when it cannot (≫ cm).
    expect(minError).toBeLessThan(0.02);
    expect(maxError).toBeGreaterThan(0.3);
    expect(wasmMemory().buffer.byteLength).toBe(bytesAfterWarmUp);
    // Back to a reachable target: it converges again after the long run.
    rig.setGoalTarget(id, rig.jointPosition('flipperL'));
    rig.removeGoal(pin);
    rig.setGoalTarget(id, [0.3, 0.45, 0.1]);
    expect(rig.solve({ maxSteps: 200 }).status).toBe('converged');
    rig.dispose();
  });

  it('builds, meshes and frees 600 characters in turn: WASM memory reaches a plateau', () => {
    const files = ['penguin', 'barbapapa', 'noseguy'].map(read);
    let c: Character | null = null;
    const bytes: number[] = [];
    for (let k = 0; k < 600; k++) {
      const next = Character.fromJSON(files[k % 3]!);
      next.polygonize();
      c?.dispose();
      c = next;
      if (k % 100 === 99) bytes.push(wasmMemory().buffer.byteLength);
    }
    c?.dispose();
    console.log(`character switches: WASM memory after 100, 200, … 600: ${bytes.join(', ')} bytes`);
    // The allocator settles within a few hundred builds (fragmentation around each
    // character's mesh buffers, which grow from 4096 vertices as it meshes; measured flat from
    // 300 to 1 500 builds with the old fixed 7.5 MB), then no growth.
    expect(bytes.slice(2)).toEqual([bytes[2], bytes[2], bytes[2], bytes[2]]);
  });
});
