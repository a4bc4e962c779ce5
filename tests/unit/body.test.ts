// The metaball body through the real release WASM build: counts, closed meshes read from
// views, placement along a rig's bones, separate feet, overflow, and precise errors.
import { beforeAll, describe, expect, it } from 'vitest';
// Imported from its module: the public entry also loads the custom element, which needs a DOM.
import { Body, type BodyDocument, type RigLike } from '../../web/src/body.js';
import { loadSkeg } from '../support/wasm-node.js';

beforeAll(loadSkeg);

/** Every undirected edge shared by exactly 2 triangles, in opposite directions; V − E + F per component. */
function topology(body: Body): { badEdges: number; euler: number[] } {
  const idx = body.indices().subarray(0, body.triangleCount * 3);
  const directed = new Map<number, number>();
  const n = body.vertexCount;
  const key = (a: number, b: number) => a * n + b;
  const parent = Int32Array.from({ length: n }, (_, i) => i);
  const find = (x: number): number => {
    while (parent[x] !== x) x = parent[x] = parent[parent[x]!]!;
    return x;
  };
  for (let t = 0; t < idx.length; t += 3) {
    const tri = [idx[t]!, idx[t + 1]!, idx[t + 2]!];
    for (let k = 0; k < 3; k++) {
      const a = tri[k]!;
      const b = tri[(k + 1) % 3]!;
      directed.set(key(a, b), (directed.get(key(a, b)) ?? 0) + 1);
      parent[find(a)] = find(b);
    }
  }
  let badEdges = 0;
  const comps = new Map<number, { v: number; e: number; f: number }>();
  const comp = (r: number) => comps.get(r) ?? (comps.set(r, { v: 0, e: 0, f: 0 }), comps.get(r)!);
  for (const [k, count] of directed) {
    const a = Math.floor(k / n);
    const b = k % n;
    if (count !== 1 || directed.get(key(b, a)) !== 1) badEdges++;
    if (a < b) comp(find(a)).e++;
  }
  for (let v = 0; v < n; v++) comp(find(v)).v++;
  for (let t = 0; t < idx.length; t += 3) comp(find(idx[t]!)).f++;
  return { badEdges, euler: [...comps.values()].map((c) => c.v - c.e + c.f) };
}

const FEET_DOC: BodyDocument = {
  groups: [{ name: 'torso', blendsWith: ['footL', 'footR'] }, { name: 'footL', color: '#f80' }, { name: 'footR', color: '#f80' }],
  sources: [
    { kind: 'capsule', bone: ['hip', 'neck'], from: [0, 0.55, 0], to: [0, 0.9, 0], radius: 0.3, group: 'torso', color: '#222' },
    { kind: 'capsule', bone: ['hip', 'footL'], from: [-0.12, 0, -0.05], to: [-0.12, 0, 0.15], radius: 0.25, group: 'footL' },
    { kind: 'capsule', bone: ['hip', 'footR'], from: [0.12, 0, -0.05], to: [0.12, 0, 0.15], radius: 0.25, group: 'footR' },
  ],
  iso: 0.5,
  cellSize: 0.015,
};

function fakeRig(): RigLike & { pos: Float32Array; rot: Float32Array } {
  const pos = Float32Array.from([0, 0.5, 0, 0, 1, 0, -0.12, 0, 0.05, 0.12, 0, 0.05]);
  const rot = Float32Array.from([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]);
  return {
    jointNames: ['hip', 'neck', 'footL', 'footR'],
    bones: () => Uint32Array.from([0, 1, 0, 2, 0, 3]),
    positions: () => pos,
    boneRotations: () => rot,
    restPositions: Float32Array.from(pos),
    pos,
    rot,
  };
}

describe('Body through WASM', () => {
  it('polygonises a single ball into a closed sphere of the analytic size', () => {
    const body = new Body();
    body.addBall(0.1, 0.2, -0.3, 1, { radius: 1 });
    const r = Math.sqrt(1 - 0.5 ** (1 / 3));
    const res = body.polygonize({ cellSize: r / 25, iso: 0.5 });
    expect(res.overflow).toBe(false);
    expect(res.triangles).toBe(body.triangleCount);
    expect(res.vertices).toBe(body.vertexCount);
    expect(res.triangles).toBeGreaterThan(5000);
    expect(topology(body)).toEqual({ badEdges: 0, euler: [2] });
    const p = body.positions();
    const nrm = body.normals();
    let worst = 0;
    let leastCos = 1;
    for (let v = 0; v < body.vertexCount; v++) {
      const d = [p[3 * v]! - 0.1, p[3 * v + 1]! - 0.2, p[3 * v + 2]! + 0.3];
      const len = Math.hypot(d[0]!, d[1]!, d[2]!);
      worst = Math.max(worst, Math.abs(len - r) / r);
      leastCos = Math.min(leastCos, (d[0]! * nrm[3 * v]! + d[1]! * nrm[3 * v + 1]! + d[2]! * nrm[3 * v + 2]!) / len);
    }
    console.log(`sphere of ${res.triangles} triangles: radius within ${worst.toExponential(2)} (relative), normals within ${Math.acos(Math.min(1, leastCos)).toExponential(2)} rad of the radial direction`);
    // Measured: the radius within 2.0e-4 (relative), the normals within 4.7e-4 rad; asserted at 2.5×.
    expect(worst).toBeLessThan(5e-4);
    expect(Math.acos(Math.min(1, leastCos))).toBeLessThan(1.2e-3);
    body.dispose();
  });

  it('returns full-capacity views that are reused across frames', () => {
    const body = new Body({ maxVertices: 20_000, maxTriangles: 40_000 });
    // The buffers start at 4096 vertices and 8192 triangles: the views are that long.
    expect(body.positions().length).toBe(3 * 4096);
    expect(body.indices().length).toBe(3 * 8192);
    const frames = (check: boolean) => {
      for (let f = 0; f < 5; f++) {
        body.clear();
        body.addBall(Math.sin(f), 0, 0, 1, { radius: 0.5 });
        body.addBall(0, 0.3, 0, 1, { radius: 0.4, kernel: 'inverseSquare' });
        body.polygonize({ resolution: 48 });
        if (check) expect(topology(body).badEdges).toBe(0);
      }
    };
    frames(false);
    // Grown to fit the largest of these frames (doubled once): the views follow the buffers' capacity.
    expect([body.maxVertices, body.maxTriangles]).toEqual([8192, 16_384]);
    expect(body.positions().length).toBe(3 * body.maxVertices);
    expect(body.indices().length).toBe(3 * body.maxTriangles);
    const first = body.positions();
    frames(true);
    expect(body.positions()).toBe(first);
    body.dispose();
  });

  it('matches three.js MarchingCubes triangle counts with the three kernel', async () => {
    const { MarchingCubes } = await import('three/examples/jsm/objects/MarchingCubes.js');
    const { MeshBasicMaterial } = await import('three');
    const size = 40;
    const three = new MarchingCubes(size, new MeshBasicMaterial(), false, false, 50_000);
    three.isolation = 80;
    three.reset();
    const body = new Body();
    body.setBounds([1 / size, 1 / size, 1 / size], [(size - 2) / size, (size - 2) / size, (size - 2) / size]);
    const balls = [[0.5, 0.5, 0.5], [0.62, 0.45, 0.5], [0.35, 0.6, 0.42]];
    for (const [x, y, z] of balls) {
      three.addBall(x!, y!, z!, 0.5, 12);
      body.addBall(x!, y!, z!, 0.5, { kernel: 'three', subtract: 12 });
    }
    three.update();
    const res = body.polygonize({ resolution: size - 3, iso: 80 });
    const threeTris = three.count / 3;
    expect(Math.abs(res.triangles - threeTris) / threeTris).toBeLessThan(0.01);
    // Two blobs: the first two balls merge, the third stands apart.
    expect(topology(body)).toEqual({ badEdges: 0, euler: [2, 2] });
    body.dispose();
  });

  it('follows a rig and keeps feet in separate groups apart', () => {
    const rig = fakeRig();
    const body = Body.forRig(rig, FEET_DOC);
    body.polygonize();
    const t = topology(body);
    expect(t.badEdges).toBe(0);
    // Torso and the two feet: three closed components.
    expect(t.euler).toEqual([2, 2, 2]);
    // Move the whole rig up by 1 m: the mesh follows.
    const minY = () => {
      let m = Infinity;
      for (let v = 0; v < body.vertexCount; v++) m = Math.min(m, body.positions()[3 * v + 1]!);
      return m;
    };
    const before = minY();
    for (let j = 0; j < 4; j++) rig.pos[3 * j + 1]! += 1;
    body.place();
    body.polygonize();
    // Measured 1 + 1.0e-5 m (the grid's cells are where they were, the surface moves with it).
    expect(Math.abs(minY() - before - 1)).toBeLessThan(3e-5);
    // Every vertex has its part's colour, linear: the torso's #222 or the feet's #f80 (sRGB).
    const colors = body.colors();
    const lin = (c: number) => (c / 255 <= 0.04045 ? c / 255 / 12.92 : ((c / 255 + 0.055) / 1.055) ** 2.4);
    const seen = new Set<string>();
    for (let v = 0; v < body.vertexCount; v++) seen.add([0, 1, 2].map((k) => colors[3 * v + k]!.toFixed(4)).join(' '));
    expect([...seen].sort()).toEqual([[0x22, 0x22, 0x22], [0xff, 0x88, 0]].map((c) => c.map((k) => lin(k).toFixed(4)).join(' ')).sort());
    body.dispose();
  });

  it('keeps two touching feet as two components when nothing blends them', () => {
    const body = new Body();
    body.addGroup('footL');
    body.addGroup('footR');
    body.addCapsule([-0.12, 0, -0.1], [-0.12, 0, 0.15], 1, { radius: 0.25, group: 'footL' });
    body.addCapsule([0.12, 0, -0.1], [0.12, 0, 0.15], 1, { radius: 0.25, group: 'footR' });
    body.polygonize({ cellSize: 0.01 });
    expect(topology(body)).toEqual({ badEdges: 0, euler: [2, 2] });
    body.setBlend('footL', 'footR');
    body.polygonize({ cellSize: 0.01 });
    expect(topology(body).euler).toEqual([2]);
    body.dispose();
  });

  it('reports overflow and keeps indices in range', () => {
    const body = new Body({ maxVertices: 500, maxTriangles: 100_000 });
    body.addBall(0, 0, 0, 1, { radius: 1 });
    const res = body.polygonize({ resolution: 64 });
    expect(res.overflow).toBe(true);
    expect(res.vertices).toBe(500);
    const idx = body.indices().subarray(0, res.triangles * 3);
    expect(Math.max(...idx)).toBeLessThan(res.vertices);
    body.dispose();
  });

  it('rejects bad input with messages', () => {
    const body = new Body();
    expect(() => body.addBall(NaN, 0, 0, 1)).toThrow(/finite/);
    expect(() => body.addBall(0, 0, 0, 1, { radius: -1 })).toThrow(/radius must be a positive/);
    expect(() => body.addBall(0, 0, 0, 0)).toThrow(/strength/);
    expect(() => body.addBall(0, 0, 0, 1, { kernel: 'three' })).toThrow(/subtract/);
    expect(() => body.addBall(0, 0, 0, 1, { group: 'nope' })).toThrow(/group 'nope' does not exist/);
    expect(() => body.polygonize({ iso: -1 })).toThrow(/iso/);
    body.addBall(0, 0, 0, 1, { radius: 1 });
    expect(() => body.polygonize({ cellSize: 1e-4 })).toThrow(/at most 1024/);
    expect(() => body.place()).toThrow(/not bound/);
    const rig = fakeRig();
    const bad = structuredClone(FEET_DOC);
    bad.sources[2]!.bone = ['hip', 'toe'];
    expect(() => Body.forRig(rig, bad)).toThrow('source 2: bone hip–toe does not exist');
    expect(() => Body.forRig(rig, '{"sources": [], "bogus": 1}')).toThrow(/unknown field `bogus`/);
    const bound = Body.forRig(rig, FEET_DOC);
    expect(() => bound.place(new Float32Array(3), rig.rot)).toThrow(/expected 12/);
    rig.pos[0] = NaN;
    expect(() => bound.place()).toThrow(/NaN/);
    bound.dispose();
    body.dispose();
    expect(() => body.polygonize()).toThrow(/disposed/);
  });
});
