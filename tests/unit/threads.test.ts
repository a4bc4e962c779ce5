// A frame made in slabs: on one thread through the default build's polygonizeBegin /
// meshPart / polygonizeFinish, and on two threads through the threaded build (shared memory,
// a Node worker thread): the same triangles as one polygonize, every part in its range,
// clear errors when the protocol is broken.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { meshPart, RawBody } from '../../rust/pkg/skeg.js';
import { ballAt, ISO, strengthFor, SUBTRACT } from '../../bench/scene.js';
import { loadSkeg } from '../support/wasm-node.js';
import { wasmMemory } from '../../web/src/wasm.js';
import { MeshPool, NO_THREADS, NO_THREADS_HINT, threadedBuilt, THREADS_DIR, type ThreadedRawBody } from '../support/threads-node.js';

beforeAll(loadSkeg);

type AnyBody = Pick<ThreadedRawBody, 'clear' | 'addBall' | 'setBounds' | 'partCount' | 'partRange' | 'positionsPtr' | 'indicesPtr' | 'maxVertices' | 'maxTriangles'>;

/** The three.js example's 30 balls at `time` in a res³ box (as bench/scene.ts). */
function balls(body: AnyBody, res: number, time: number): void {
  body.clear();
  body.setBounds(1 / res, 1 / res, 1 / res, (res - 2) / res, (res - 2) / res, (res - 2) / res);
  for (let i = 0; i < 30; i++) {
    const [x, y, z] = ballAt(i, time);
    body.addBall(x, y, z, strengthFor(30), 0, SUBTRACT, 0, 2, -1, 0, 0);
  }
}

/** Every triangle of every part as its corners' position bits, sorted, and how many vertices the triangles use. */
function triangles(body: AnyBody, memory: ArrayBufferLike): { tris: string[]; used: number } {
  const pos = new Uint32Array(memory, body.positionsPtr(), 3 * body.maxVertices);
  const idx = new Uint32Array(memory, body.indicesPtr(), 3 * body.maxTriangles);
  const tris: string[] = [];
  const used = new Set<number>();
  for (let p = 0; p < body.partCount; p++) {
    const [v0, nv, t0, nt] = body.partRange(p);
    const lowest = p > 0 ? body.partRange(p - 1)[0]! : 0;
    for (let t = t0!; t < t0! + nt!; t++) {
      const corners = [0, 1, 2].map((k) => {
        const v = idx[3 * t + k]!;
        if (v < lowest || v >= v0! + nv!) throw new Error(`part ${p}: vertex ${v} outside its range`);
        used.add(v);
        return `${pos[3 * v]},${pos[3 * v + 1]},${pos[3 * v + 2]}`;
      });
      const first = corners.indexOf([...corners].sort()[0]!);
      tris.push([...corners.slice(first), ...corners.slice(0, first)].join(' '));
    }
  }
  return { tris: tris.sort(), used: used.size };
}

describe('a frame made in parts on one thread (default build)', () => {
  it('gives the triangles of one polygonize, each part in its range, the seam welded', () => {
    const body = new RawBody(400_000, 800_000);
    balls(body, 64, 1.5);
    const whole = body.polygonize(ISO, 0, 61);
    expect(body.partCount).toBe(1);
    const expected = triangles(body, wasmMemory().buffer);
    expect(whole).toBeGreaterThan(10_000);
    expect(expected.tris.length).toBe(whole);
    for (const parts of [2, 3, 4]) {
      expect(body.polygonizeBegin(ISO, 0, 61, parts)).toBe(parts);
      for (let p = parts - 1; p >= 0; p--) expect(meshPart(body.jobsPtr(), p)).toBe(true);
      expect(meshPart(body.jobsPtr(), 0)).toBe(false); // each part runs once
      expect(body.polygonizeFinish()).toBe(whole);
      expect(body.partCount).toBe(parts);
      const got = triangles(body, wasmMemory().buffer);
      expect(got.tris).toEqual(expected.tris);
      // The welded copies are left unused: the triangles use as many vertices as before.
      expect(got.used).toBe(expected.used);
      expect(body.vertexCount).toBeGreaterThan(expected.used);
    }
    body.free();
  });

  it('refuses to be used while a frame is running, and a frame whose parts did not all run', () => {
    const body = new RawBody(0, 0);
    balls(body, 28, 0.5);
    expect(() => body.polygonizeBegin(ISO, 0, 25, 0)).toThrow(/parts must be between 1 and 4, got 0/);
    expect(() => body.polygonizeFinish()).toThrow(/no frame started/);
    const n = body.polygonizeBegin(ISO, 0, 25, 2);
    expect(n).toBe(2);
    expect(() => body.clear()).toThrow(/a frame made in parts is running/);
    expect(() => body.polygonize(ISO, 0, 25)).toThrow(/a frame made in parts is running/);
    expect(() => body.polygonizeBegin(ISO, 0, 25, 2)).toThrow(/a frame made in parts is running/);
    expect(meshPart(body.jobsPtr(), 1)).toBe(true);
    expect(() => body.polygonizeFinish()).toThrow(/1 part\(s\) of the frame have not run/);
    expect(meshPart(body.jobsPtr(), 7)).toBe(false);
    expect(meshPart(body.jobsPtr(), 0)).toBe(true);
    expect(body.polygonizeFinish()).toBeGreaterThan(100);
    expect(() => body.partRange(2)).toThrow(/part 2 out of range \(the mesh has 2 parts\)/);
    // Usable again, whole.
    balls(body, 28, 0.5);
    expect(body.polygonize(ISO, 0, 25)).toBeGreaterThan(100);
    expect(body.partCount).toBe(1);
    body.free();
  });
});

// Skipped only on the explicit opt-out (printed at the top of the run); a missing or broken
// threaded build fails here instead.
describe.skipIf(NO_THREADS)('a frame made on two threads (threaded build)', () => {
  let pool: MeshPool;
  beforeAll(async () => {
    // Throws when the build is missing ("no threaded build in …: run …"): every test below fails.
    pool = await MeshPool.start(1);
  });
  afterAll(async () => {
    await pool?.close();
  });

  it('is built, on a shared memory, with simd128', () => {
    expect(threadedBuilt(), `no threaded build in ${THREADS_DIR}: ${NO_THREADS_HINT}`).toBe(true);
    expect(pool.skeg.memory.buffer).toBeInstanceOf(SharedArrayBuffer);
    expect(pool.skeg.RawBody.simd()).toBe(true);
  });

  it('equals the one-thread mesh, frame after frame, at 64³ and 128³', () => {
    const { RawBody: Threaded, memory } = pool.skeg;
    const one = new Threaded(400_000, 800_000);
    const two = new Threaded(400_000, 800_000);
    for (const [res, time] of [[64, 0.5], [128, 1.0], [64, 2.0], [128, 3.0]] as const) {
      balls(one, res, time);
      balls(two, res, time);
      const whole = one.polygonize(ISO, 0, res - 3);
      const made = pool.mesh(two, ISO, 0, res - 3);
      expect(two.partCount).toBe(2);
      expect(made).toBe(whole);
      const a = triangles(one, memory.buffer);
      const b = triangles(two, memory.buffer);
      expect(b.tris).toEqual(a.tris);
      expect(b.used).toBe(a.used);
    }
    one.free();
    two.free();
  });

  it('takes 4 slabs on 2 threads from the shared counter: the same mesh', async () => {
    const four = await MeshPool.start(1, { slabs: 4 });
    try {
      const { RawBody: Threaded, memory } = four.skeg;
      const one = new Threaded(400_000, 800_000);
      const many = new Threaded(400_000, 800_000);
      for (const [res, time] of [[64, 0.75], [128, 1.25]] as const) {
        balls(one, res, time);
        balls(many, res, time);
        expect(four.mesh(many, ISO, 0, res - 3)).toBe(one.polygonize(ISO, 0, res - 3));
        expect(many.partCount).toBe(4);
        expect(triangles(many, memory.buffer).tris).toEqual(triangles(one, memory.buffer).tris);
      }
      one.free();
      many.free();
    } finally {
      await four.close();
    }
    await expect(MeshPool.start(1, { slabs: 5 })).rejects.toThrow(/slabs must be 1 … 4, got 5/);
  });

  it('refuses bad settings with a clear error and keeps working (the worker is released)', () => {
    const body = new pool.skeg.RawBody(0, 0);
    balls(body, 64, 0.25);
    const good = pool.mesh(body, ISO, 0, 61);
    expect(good).toBeGreaterThan(10_000);
    expect(() => pool.mesh(body, Number.NaN, 0, 61)).toThrow(/iso and cell size must be numbers/);
    expect(() => pool.mesh(body, ISO, -1, 61)).toThrow(/cell size must be a positive finite number/);
    // A grid that is too small to cut: one slab, the worker has nothing to do this frame.
    body.clear();
    body.addBall(0.5, 0.5, 0.5, 4, 0, SUBTRACT, 0, 2, -1, 0, 0);
    expect(pool.mesh(body, ISO, 0, 7)).toBeGreaterThan(0);
    expect(body.partCount).toBe(1);
    balls(body, 64, 0.25);
    expect(pool.mesh(body, ISO, 0, 61)).toBe(good);
    expect(body.partCount).toBe(2);
    // Refused frames between good ones, many times over: no frame is lost or run twice.
    const one = new pool.skeg.RawBody(0, 0);
    for (let f = 0; f < 150; f++) {
      balls(body, 28, f * 0.05);
      if (f % 3 === 1) {
        expect(() => pool.mesh(body, ISO, Number.NaN, 25)).toThrow(/must be numbers/);
        continue;
      }
      balls(one, 28, f * 0.05);
      expect(pool.mesh(body, ISO, 0, 25)).toBe(one.polygonize(ISO, 0, 25));
    }
    one.free();
    body.free();
  });
});
