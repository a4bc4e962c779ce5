// The WASM boundary pattern, through the real release build: a Rust-owned buffer read as a
// Float32Array view over memory.buffer, rebuilt only when memory grows, copied into
// fixed-capacity three.js attributes, freed by dispose().
import { beforeAll, describe, expect, it, vi } from 'vitest';
import { DynamicLines, DynamicMesh, Swing, version, wasmMemory } from '../../web/src/index.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

function dist(p: Float32Array, i: number, j: number): number {
  return Math.hypot(p[3 * i] - p[3 * j], p[3 * i + 1] - p[3 * j + 1], p[3 * i + 2] - p[3 * j + 2]);
}

describe('WASM module', () => {
  it('reports the crate version', () => {
    expect(version()).toMatch(/^\d+\.\d+\.\d+$/);
  });
});

describe('Swing through WASM', () => {
  it('computes poses in Rust that keep bone lengths and the root fixed', () => {
    const swing = new Swing(10, 0.3);
    const tips: number[] = [];
    for (let f = 0; f < 60; f++) {
      swing.setTime(f / 30);
      const p = swing.positions();
      expect(p.length).toBe(30);
      expect([p[0], p[1], p[2]]).toEqual([0, 0, 0]);
      for (let i = 1; i < 10; i++) expect(dist(p, i, i - 1)).toBeCloseTo(0.3, 5);
      tips.push(p[27]);
    }
    // The chain really moves: the tip's x spans more than 1 m over two seconds (measured 2.78 m).
    expect(Math.max(...tips) - Math.min(...tips)).toBeGreaterThan(1);
    swing.dispose();
  });

  it('reuses one view across frames and rebuilds it only after memory growth', () => {
    const swing = new Swing(5, 1);
    const first = swing.positions();
    swing.setTime(0.5);
    expect(swing.positions()).toBe(first);
    expect(swing.viewRebuilds).toBe(1);
    const before = Array.from(first);

    const oldBuffer = wasmMemory().buffer;
    wasmMemory().grow(1); // detaches the old ArrayBuffer
    expect(oldBuffer.byteLength).toBe(0);
    expect(first.length).toBe(0); // the stale view is now empty

    const again = swing.positions();
    expect(again === first).toBe(false); // (not .toBe: printing a detached view throws)
    expect(swing.viewRebuilds).toBe(2);
    expect(Array.from(again)).toEqual(before);
    expect(swing.positions()).toBe(again);
    swing.dispose();
  });

  it('rejects bad sizes with the Rust message and frees on dispose', () => {
    expect(() => new Swing(1, 1)).toThrow(/between 2 and 4096 joints, got 1/);
    expect(() => new Swing(4, Number.NaN)).toThrow(/positive finite/);
    const swing = new Swing(3, 1);
    swing.dispose();
    expect(() => swing.positions()).toThrow(/disposed/);
    expect(() => swing.dispose()).not.toThrow();
  });
});

describe('fixed-capacity three.js buffers', () => {
  it('copy WASM views into the same attribute arrays every frame', () => {
    const swing = new Swing(6, 0.5);
    const lines = new DynamicLines(8, 8);
    const attr = lines.geometry.getAttribute('position');
    const array = attr.array;
    for (let f = 0; f < 3; f++) {
      swing.setTime(f);
      lines.update(swing.positions(), swing.bones());
      expect(attr.array).toBe(array);
      expect(Array.from(attr.array.slice(0, 18))).toEqual(Array.from(swing.positions()));
    }
    expect(lines.geometry.drawRange.count).toBe(10);
    expect(() => lines.update(new Float32Array(30), new Uint32Array(2))).toThrow(/exceed capacity/);
    lines.dispose();
    swing.dispose();
  });

  it('draws only what fits and flags mesh overflow', () => {
    const mesh = new DynamicMesh(4, 2);
    const p = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0]);
    mesh.update(p, p, new Uint32Array([0, 1, 2, 1, 3, 2]), 4, 2);
    expect(mesh.overflowed).toBe(false);
    expect(mesh.geometry.drawRange.count).toBe(6);
    const warn = vi.spyOn(console, 'warn').mockImplementation(() => {});
    mesh.update(p, p, new Uint32Array([0, 1, 2, 1, 3, 2, 0, 1, 3]), 4, 3);
    expect(warn.mock.calls).toEqual([['DynamicMesh: 4 vertices / 3 triangles exceed capacity 4 / 2; drawing part of the mesh']]);
    warn.mockRestore();
    expect(mesh.overflowed).toBe(true);
    expect(mesh.geometry.drawRange.count).toBe(6);
    mesh.dispose();
  });
});
