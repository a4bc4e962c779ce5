// The moving-ball scene of three.js' webgl_marchingcubes example and the interleaved timing
// loop, shared by bench/metaballs.bench.ts (against three.js) and bench/ab.ts (build against
// build).

/** three.js webgl_marchingcubes.html updateCubes: ball i's position at `time`. */
export function ballAt(i: number, time: number): [number, number, number] {
  return [
    Math.sin(i + 1.26 * time * (1.03 + 0.5 * Math.cos(0.21 * i))) * 0.27 + 0.5,
    Math.abs(Math.cos(i + 1.12 * time * Math.cos(1.22 + 0.1424 * i))) * 0.77,
    Math.cos(i + 1.32 * time * 0.1 * Math.sin(0.92 + 0.53 * i)) * 0.27 + 0.5,
  ];
}

export const SUBTRACT = 12;
export const ISO = 80;
export const strengthFor = (n: number) => 1.2 / ((Math.sqrt(n) - 1) / 4 + 1);
/** The example's time step at 60 fps and speed 1. */
export const DT = 0.5 / 60;

export interface Run {
  ms: number[];
  triangles: number;
}

/** One implementation of the scene: sets the balls for `time`, meshes, returns triangles. */
export type Frame = (time: number) => number;

/**
 * Runs the implementations frame by frame on the same ball motion, interleaved (the order
 * rotates every frame), so that a noisy machine (CPU steal, frequency changes) slows all of
 * them alike instead of whichever happened to run during the noise; `warmup` frames first
 * let both JITs (V8 for three.js, TurboFan for WASM) settle.
 */
export function measureSideBySide(frames: number, warmup: number, impls: Frame[]): Run[] {
  const runs: Run[] = impls.map(() => ({ ms: [], triangles: 0 }));
  for (let f = 0; f < warmup + frames; f++) {
    const time = f * DT;
    for (let q = 0; q < impls.length; q++) {
      const k = (q + f) % impls.length;
      const t0 = performance.now();
      const tris = impls[k]!(time);
      const dt = performance.now() - t0;
      if (f >= warmup) {
        runs[k]!.ms.push(dt);
        runs[k]!.triangles += tris / frames;
      }
    }
  }
  return runs;
}

export function measure(frames: number, warmup: number, frame: Frame): Run {
  return measureSideBySide(frames, warmup, [frame])[0]!;
}

/** The minimal RawBody surface the bench drives (the default build or the no-simd one). */
export interface RawLike {
  clear(): void;
  addBall(x: number, y: number, z: number, s: number, r: number, sub: number, g: number, k: number, cr: number, cg: number, cb: number): number;
  setBounds(a: number, b: number, c: number, d: number, e: number, f: number): void;
  polygonize(iso: number, cellSize: number, resolution: number): number;
  free(): void;
}

/** Same grid as three.js: points 1 … res−2 of a res³ lattice over [0, 1]³, cell 1/res. */
export function wasmFrame(raw: RawLike, res: number, n: number, mesh: (raw: RawLike) => number = (r) => r.polygonize(ISO, 0, res - 3)): Frame {
  const lo = 1 / res;
  const hi = (res - 2) / res;
  raw.setBounds(lo, lo, lo, hi, hi, hi);
  const s = strengthFor(n);
  return (time) => {
    raw.clear();
    for (let i = 0; i < n; i++) {
      const [x, y, z] = ballAt(i, time);
      raw.addBall(x, y, z, s, 0, SUBTRACT, 0, 2, -1, 0, 0);
    }
    return mesh(raw);
  };
}
