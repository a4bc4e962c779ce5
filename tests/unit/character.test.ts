// Characters and the walk through the real WASM build: every character file loads through the
// public API and walks; steps are exact; rapid presses and turns stay on the rails.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { Character, wasmMemory } from '../../web/src/index.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

const FILES = ['penguin', 'barbapapa', 'noseguy'];
// Measured (6 steps each): feet within 1.6e-6 m of their rails, the head within 9.5e-7 m of N/2
// strides, bones within 2.9e-7 (relative); 100 presses: dip 1.0e-5 m. Asserted at 2.5–3×.
const RAIL = 4e-6;
const HEAD = 2.5e-6;
const BONE = 8e-7;
const read = (name: string) => readFileSync(new URL(`../../public/characters/${name}.json`, import.meta.url), 'utf8');

function boneLengths(c: Character): number[] {
  const p = c.rig.positions();
  const b = c.rig.bones();
  const out: number[] = [];
  for (let i = 0; i < b.length; i += 2) {
    const [u, v] = [b[i]!, b[i + 1]!];
    out.push(Math.hypot(p[3 * u]! - p[3 * v]!, p[3 * u + 1]! - p[3 * v + 1]!, p[3 * u + 2]! - p[3 * v + 2]!));
  }
  return out;
}

describe.each(FILES)('%s', (name) => {
  it('loads, polygonises and walks N steps to N/2 strides, feet on their rails', () => {
    const c = Character.fromJSON(read(name));
    const mesh = c.polygonize();
    expect(mesh.triangles).toBeGreaterThan(1000);
    expect(mesh.overflow).toBe(false);
    const rest = boneLengths(c);
    const z0 = c.state()!.head[2];
    const stride = c.gait!.stride;
    for (let n = 1; n <= 6; n++) {
      c.walk();
      c.gait!.finish();
      const s = c.state()!;
      expect(s.steps).toBe(n);
      expect(Math.abs(s.head[2] - z0 - (n * stride) / 2)).toBeLessThan(HEAD);
      expect(s.maxRailError).toBeLessThan(RAIL);
    }
    boneLengths(c).forEach((l, i) => expect(Math.abs(l - rest[i]!)).toBeLessThan(BONE * rest[i]!));
    expect(c.polygonize().triangles).toBeGreaterThan(1000);
    c.dispose();
  });
});

describe('the walk through WASM', () => {
  it('ends standing on both rails after 100 presses in one second', () => {
    const c = Character.fromJSON(read('penguin'));
    for (let frame = 0; frame < 60; frame++) {
      const presses = Math.floor(((frame + 1) * 100) / 60) - Math.floor((frame * 100) / 60);
      for (let k = 0; k < presses; k++) c.walk();
      c.tick(1 / 60);
    }
    for (let frame = 0; frame < 600; frame++) c.tick(1 / 60);
    const s = c.state()!;
    expect(s.phase).toBe('standing');
    expect(s.pending).toBe(0);
    // 100 presses in 1 s: 3 steps walked (one more queued at a time while the presses last), 97 dropped.
    expect([s.steps, s.dropped]).toEqual([3, 97]);
    expect(s.maxRailError).toBeLessThan(RAIL);
    expect(s.maxDip).toBeLessThan(3e-5);
    c.dispose();
  });

  it('comes back to the start heading after four quarter turns', () => {
    const c = Character.fromJSON(read('penguin'));
    for (let q = 0; q < 4; q++) {
      c.turn(Math.PI / 2);
      c.gait!.finish();
    }
    // Measured: heading −1.8e-15 rad.
    expect(Math.abs(Math.sin(c.state()!.heading))).toBeLessThan(5e-15);
    expect(Math.cos(c.state()!.heading)).toBe(1);
    c.dispose();
  });

  it('walks continuously while walking is on and keeps memory flat', () => {
    const c = Character.fromJSON(read('penguin'));
    c.setWalking(true);
    for (let f = 0; f < 30; f++) {
      c.tick(1 / 60);
      c.polygonize();
    }
    const bytes = wasmMemory().buffer.byteLength;
    for (let f = 0; f < 150; f++) {
      c.tick(1 / 60);
      c.polygonize();
    }
    // 3 s of walking at 0.7 s a step.
    expect(c.state()!.steps).toBe(4);
    expect(wasmMemory().buffer.byteLength).toBe(bytes);
    c.setWalking(false);
    c.dispose();
  });

  it('rejects bad character files with a message naming the part', () => {
    const doc = JSON.parse(read('penguin'));
    expect(() => Character.fromJSON('{"name": "x", ')).toThrow(/not valid JSON/);
    expect(() => Character.fromJSON({ ...doc, skeleton: { ...doc.skeleton, bones: [...doc.skeleton.bones, ['beak', 'hip']] } })).toThrow(/^skeleton: .*cycle/i);
    expect(() => Character.fromJSON({ ...doc, body: { ...doc.body, sources: [{ kind: 'ball', bone: ['hip', 'toe'], center: [0, 0, 0], radius: 0.1 }] } })).toThrow(/^body: .*toe/);
    expect(() => Character.fromJSON({ ...doc, gait: { ...doc.gait, head: 'noggin' } })).toThrow(/^gait: .*noggin/);
    expect(() => Character.fromJSON({ ...doc, gait: { ...doc.gait, stride: Number.NaN } })).toThrow(/gait/);
  });
});
