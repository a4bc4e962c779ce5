// The compact .glb's small integers: positions back within half a step of where they were,
// weights summing to exactly 255 (what glTF-Validator checks), joints and indices in the
// smallest type that holds them.
import { describe, expect, it } from 'vitest';
import { quantiseColors, quantiseNormals, quantisePositions, quantiseRotations, quantiseWeights, smallestUint } from '../../web/src/io/compact-gltf.js';
import { rng } from '../../bench/stats.js';

describe('compact glTF quantisation', () => {
  it('positions come back within half a step of the bounding cube', () => {
    const random = rng(7);
    const p = Float32Array.from({ length: 3000 }, (_, i) => (i % 3 === 1 ? 0.2 + 1.6 * random() : -0.4 + 0.8 * random()));
    const q = quantisePositions(p);
    const step = q.scale / 32767;
    let worst = 0;
    for (let i = 0; i < p.length; i++) worst = Math.max(worst, Math.abs(q.offset[i % 3]! + (q.scale * q.array[i]!) / 32767 - p[i]!));
    expect(worst).toBeLessThanOrEqual(step / 2 + 1e-7);
    // A 1.6 m tall cloud: steps of 0.024 mm.
    expect(step).toBeCloseTo(0.8 / 32767, 6);
    expect(Math.max(...q.array)).toBe(32767);
    expect(quantisePositions(new Float32Array(0))).toEqual({ array: new Int16Array(0), offset: [0, 0, 0], scale: 1 });
  });

  it('weights sum to exactly 255 per vertex, the largest taking the rounding; no weights → all on the first', () => {
    const w = Float32Array.from([1 / 3, 1 / 3, 1 / 3, 0, 0.5, 0.25, 0.125, 0.125, 0.001, 0.001, 0.998, 0, 0, 0, 0, 0]);
    const q = quantiseWeights(w);
    for (let v = 0; v < q.length; v += 4) expect(q[v]! + q[v + 1]! + q[v + 2]! + q[v + 3]!).toBe(255);
    // 127.5 + 63.75 + 31.875 + 31.875 round to 256: the largest gives one back.
    expect([...q]).toEqual([85, 85, 85, 0, 127, 64, 32, 32, 0, 0, 255, 0, 255, 0, 0, 0]);
  });

  it('normals, colours and rotations clamp into their range; indices and joints take the smallest type', () => {
    expect([...quantiseNormals(Float32Array.from([1, -1, 0.5, 1.2]))]).toEqual([127, -127, 64, 127]);
    expect([...quantiseColors(Float32Array.from([0, 1, 0.5, -0.1]))]).toEqual([0, 255, 128, 0]);
    expect([...quantiseRotations(Float32Array.from([0, 0, -1, 1.0000001]))]).toEqual([0, 0, -32767, 32767]);
    expect(smallestUint(Uint32Array.from([0, 255]), 255)).toBeInstanceOf(Uint8Array);
    expect(smallestUint(Uint32Array.from([0, 300]), 300)).toBeInstanceOf(Uint16Array);
    expect(smallestUint(Uint32Array.from([0, 70000]), 70000)).toBeInstanceOf(Uint32Array);
  });
});
