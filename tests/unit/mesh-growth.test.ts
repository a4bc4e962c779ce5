// Mesh buffers sized to need: a body's WASM buffers and the three.js attributes start small
// and double when a frame needs more. A small character keeps small buffers, a big mesh grows
// them, and the mesh is the same as in buffers grown beforehand to a large capacity.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it, vi } from 'vitest';
import { Body, Character } from '../../web/src/index.js';
import { DynamicMesh, grownCapacity } from '../../web/src/render/dynamic-buffers.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

const read = (name: string) => readFileSync(new URL(`../../public/characters/${name}.json`, import.meta.url), 'utf8');

/** FNV-1a over the valid vertices' position bits and the valid indices. */
function meshHash(body: Body): number {
  const pos = new Uint32Array(body.positions().buffer, body.positions().byteOffset, 3 * body.vertexCount);
  const idx = body.indices().subarray(0, 3 * body.triangleCount);
  let h = 0x811c9dc5;
  for (const a of [pos, idx]) for (let i = 0; i < a.length; i++) h = Math.imul(h ^ a[i]!, 0x01000193) >>> 0;
  return h;
}

/** Twelve balls in a row, a mesh of about 10⁵ triangles at cell size `h`. */
function manyBalls(body: Body, h: number): void {
  body.clear();
  for (let i = 0; i < 12; i++) body.addBall(0.2 * i - 1.1, 0.1 * Math.sin(i), 0, 1, { radius: 0.3 });
  body.polygonize({ cellSize: h });
}

describe('mesh buffers that grow', () => {
  it('a character keeps buffers near its mesh, far below the old 7.5 MB', () => {
    for (const name of ['penguin', 'barbapapa', 'noseguy']) {
      const c = Character.fromJSON(read(name));
      const r = c.polygonize();
      const b = c.body;
      expect(r.overflow).toBe(false);
      expect(b.maxVertices).toBeGreaterThanOrEqual(r.vertices);
      // Doubling from 4096: the capacity is the first power of two that fits (at most 2×).
      expect(b.maxVertices).toBe(grownCapacity(4096, r.vertices, b.limits.vertices));
      expect(b.bufferBytes).toBe(36 * b.maxVertices + 12 * b.maxTriangles);
      expect(b.bufferBytes).toBe(491_520); // 8192 vertices / 16384 triangles for each built-in (README: 0.49 MB)
      console.log(`${name}: ${r.vertices} vertices, ${r.triangles} triangles, buffers ${b.maxVertices} / ${b.maxTriangles} = ${(b.bufferBytes / 1e6).toFixed(2)} MB (was 7.5 MB)`);
      c.dispose();
    }
  });

  it('a big mesh grows the buffers and equals the mesh made in large buffers', () => {
    const small = new Body();
    expect([small.maxVertices, small.maxTriangles]).toEqual([4096, 8192]);
    manyBalls(small, 0.01);
    expect(small.overflow).toBe(false);
    expect(small.vertexCount).toBeGreaterThan(4 * 4096);
    expect(small.maxVertices).toBe(grownCapacity(4096, small.vertexCount, small.limits.vertices));

    // A body grown first by a finer mesh: large buffers, then the same frame.
    const large = new Body();
    manyBalls(large, 0.006);
    const capacity = large.maxVertices;
    expect(capacity).toBe(2 * small.maxVertices);
    manyBalls(large, 0.01);
    expect(large.maxVertices).toBe(capacity);
    expect([large.vertexCount, large.triangleCount]).toEqual([small.vertexCount, small.triangleCount]);
    expect(meshHash(large)).toBe(meshHash(small));

    // Steady frames neither grow nor move the buffers.
    const view = small.positions();
    for (let f = 0; f < 3; f++) manyBalls(small, 0.01);
    expect(small.positions()).toBe(view);
    small.dispose();
    large.dispose();
  });

  it('stops at the limit and reports the overflow', () => {
    const body = new Body({ maxVertices: 6000, maxTriangles: 12_000 });
    manyBalls(body, 0.01);
    expect(body.overflow).toBe(true);
    expect([body.maxVertices, body.maxTriangles]).toEqual([6000, 12_000]);
    expect(body.vertexCount).toBe(6000);
    body.dispose();
  });
});

describe('three.js attributes that grow', () => {
  const quad = (n: number) => {
    const p = new Float32Array(3 * n).fill(0.5);
    const idx = new Uint32Array(3 * n).map((_, i) => i % n);
    return { p, idx };
  };

  it('double when a frame needs more, up to the limit, and stay put in steady frames', () => {
    const mesh = new DynamicMesh(10_000, 20_000, 100, 200, true);
    expect([mesh.vertexCapacity, mesh.triangleCapacity]).toEqual([100, 200]);
    expect(mesh.geometry.getAttribute('color')).toBe(mesh.colorAttribute());
    const { p, idx } = quad(1000);
    mesh.update(p, p, idx, 150, 150, p);
    expect([mesh.vertexCapacity, mesh.triangleCapacity, mesh.growths]).toEqual([200, 200, 1]);
    mesh.update(p, p, idx, 1000, 900, p);
    expect([mesh.vertexCapacity, mesh.triangleCapacity, mesh.growths]).toEqual([1600, 1600, 2]);
    // The geometry holds the new attributes (colour too) and draws the whole mesh.
    expect(mesh.geometry.getAttribute('position').count).toBe(1600);
    expect(mesh.geometry.getAttribute('color')).toBe(mesh.colorAttribute());
    expect(mesh.geometry.getIndex()!.count).toBe(3 * 1600);
    expect(mesh.geometry.drawRange.count).toBe(3 * 900);
    const attribute = mesh.geometry.getAttribute('position');
    for (let f = 0; f < 5; f++) mesh.update(p, p, idx, 1000 - f, 900 - f, p);
    expect(mesh.growths).toBe(2);
    expect(mesh.geometry.getAttribute('position')).toBe(attribute);
    expect(mesh.bytes).toBe(1600 * 36 + 1600 * 12);
    mesh.dispose();
  });

  it('clamp at the limit with the overflow flagged', () => {
    const mesh = new DynamicMesh(300, 300, 100, 100);
    const { p, idx } = quad(1000);
    const warn = vi.spyOn(console, 'warn').mockImplementation(() => {});
    mesh.update(p, p, idx, 500, 200);
    expect(warn.mock.calls).toEqual([['DynamicMesh: 500 vertices / 200 triangles exceed capacity 300 / 300; drawing part of the mesh']]);
    warn.mockRestore();
    expect([mesh.vertexCapacity, mesh.overflowed]).toEqual([300, true]);
    expect(mesh.geometry.drawRange.count).toBe(0);
    mesh.dispose();
  });
});
