// Metaballs: three.js' webgl_marchingcubes moving-ball scene (its updateCubes motion, 10 and
// 30 balls, isolation 80, no floor plane) at resolutions 28, 64 and 128 on the same field
// (the 'three' kernel, three's normalised coordinates and grid), three.js MarchingCubes vs
// the WASM Body in the same Node run; then the penguin's body at 64 cells.
// With a no-simd128 build in /tmp/skeg-nosimd (see bench/build-nosimd.sh) it is measured too.
import { existsSync, readFileSync } from 'node:fs';
import { MeshBasicMaterial } from 'three';
import { MarchingCubes } from 'three/examples/jsm/objects/MarchingCubes.js';
import { Body } from '../web/src/body.js';
import { Rig } from '../web/src/rig.js';
import { loadSkeg } from '../tests/support/wasm-node.js';
import { summarize, table } from './stats.js';

const NOSIMD_DIR = '/tmp/skeg-nosimd';

/** three.js webgl_marchingcubes.html updateCubes: ball i's position at `time`. */
function ballAt(i: number, time: number): [number, number, number] {
  return [
    Math.sin(i + 1.26 * time * (1.03 + 0.5 * Math.cos(0.21 * i))) * 0.27 + 0.5,
    Math.abs(Math.cos(i + 1.12 * time * Math.cos(1.22 + 0.1424 * i))) * 0.77,
    Math.cos(i + 1.32 * time * 0.1 * Math.sin(0.92 + 0.53 * i)) * 0.27 + 0.5,
  ];
}

const SUBTRACT = 12;
const ISO = 80;
const strengthFor = (n: number) => 1.2 / ((Math.sqrt(n) - 1) / 4 + 1);
/** The example's time step at 60 fps and speed 1. */
const DT = 0.5 / 60;

interface Run {
  ms: number[];
  triangles: number;
}

/** One implementation of the scene: sets the balls for `time`, meshes, returns triangles. */
type Frame = (time: number) => number;

/**
 * Runs the implementations frame by frame on the same ball motion, interleaved (the order
 * rotates every frame), so that a noisy machine (CPU steal, frequency changes) slows all of
 * them alike instead of whichever happened to run during the noise; `warmup` frames first
 * let both JITs (V8 for three.js, TurboFan for WASM) settle.
 */
function measureSideBySide(frames: number, warmup: number, impls: Frame[]): Run[] {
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

function measure(frames: number, warmup: number, frame: Frame): Run {
  return measureSideBySide(frames, warmup, [frame])[0]!;
}

/**
 * three.js MarchingCubes on the scene. Colours on (we output per-vertex colours too, and
 * normals, which three always makes); UVs off (we make none).
 */
function threeFrame(res: number, n: number): Frame {
  const effect = new MarchingCubes(res, new MeshBasicMaterial(), false, true, 250_000);
  effect.isolation = ISO;
  const s = strengthFor(n);
  return (time) => {
    effect.reset();
    for (let i = 0; i < n; i++) {
      const [x, y, z] = ballAt(i, time);
      effect.addBall(x, y, z, s, SUBTRACT);
    }
    effect.update();
    return effect.count / 3;
  };
}

/** The minimal RawBody surface the bench drives (the default build or the no-simd one). */
interface RawLike {
  clear(): void;
  addBall(x: number, y: number, z: number, s: number, r: number, sub: number, g: number, k: number, cr: number, cg: number, cb: number): number;
  setBounds(a: number, b: number, c: number, d: number, e: number, f: number): void;
  polygonize(iso: number, cellSize: number, resolution: number): number;
  free(): void;
}

/** Same grid as three.js: points 1 … res−2 of a res³ lattice over [0, 1]³, cell 1/res. */
function wasmFrame(raw: RawLike, res: number, n: number): Frame {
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
    return raw.polygonize(ISO, 0, res - 3);
  };
}

async function noSimdFactory(): Promise<(() => RawLike) | null> {
  if (!existsSync(`${NOSIMD_DIR}/skeg.js`)) return null;
  const mod = (await import(`${NOSIMD_DIR}/skeg.js`)) as {
    initSync(o: { module: BufferSource }): unknown;
    RawBody: { new (v: number, t: number): RawLike; simd(): boolean };
  };
  mod.initSync({ module: readFileSync(`${NOSIMD_DIR}/skeg_bg.wasm`) });
  if (mod.RawBody.simd()) return null;
  return () => new mod.RawBody(400_000, 800_000);
}

const fmt = (x: number) => (x >= 10 ? x.toFixed(1) : x >= 1 ? x.toFixed(2) : x.toFixed(3));

export default async function metaballs(): Promise<{ title: string; markdown: string }> {
  loadSkeg();
  const { RawBody } = await import('../rust/pkg/skeg.js');
  const simdMake = () => new RawBody(400_000, 800_000) as unknown as RawLike;
  const noSimd = await noSimdFactory();
  const rows: (string | number)[][] = [];
  const medians = new Map<string, number>();
  for (const n of [10, 30]) {
    for (const res of [28, 64, 128]) {
      const frames = res === 128 ? 40 : res === 64 ? 100 : 200;
      const simdRaw = simdMake();
      const plainRaw = noSimd ? noSimd() : null;
      const impls = [threeFrame(res, n), wasmFrame(simdRaw, res, n)];
      if (plainRaw) impls.push(wasmFrame(plainRaw, res, n));
      const [three, wasm, plain] = measureSideBySide(frames, 8, impls) as [Run, Run, Run | undefined];
      simdRaw.free();
      plainRaw?.free();
      const t = summarize(three.ms);
      const w = summarize(wasm.ms);
      const p = plain ? summarize(plain.ms) : null;
      medians.set(`${n}/${res}`, w.median);
      rows.push([
        `${res}³ / ${n}`,
        `${fmt(t.median)} / ${fmt(t.p95)}`,
        `${fmt(w.median)} / ${fmt(w.p95)}`,
        `**${(t.median / w.median).toFixed(1)}×**`,
        p ? `${fmt(p.median)} (simd ${(p.median / w.median).toFixed(2)}×)` : 'n/a',
        Math.round(three.triangles),
        Math.round(wasm.triangles),
      ]);
      console.log(rows[rows.length - 1]!.join(' | '));
    }
  }
  const growth = [10, 30].map((n) => `${n} balls: 28→64 ${(medians.get(`${n}/64`)! / medians.get(`${n}/28`)!).toFixed(2)}× (×2.3 res), 64→128 ${(medians.get(`${n}/128`)! / medians.get(`${n}/64`)!).toFixed(2)}× (×2 res)`);

  // The penguin's body (public/characters/penguin.json), rest pose, 64 cells along its longest side.
  const doc = JSON.parse(readFileSync(new URL('../public/characters/penguin.json', import.meta.url), 'utf8')) as { skeleton: unknown; body: unknown };
  const rig = Rig.fromJSON(doc.skeleton as never);
  const body = Body.forRig(rig, doc.body as never);
  const penguinRows: (string | number)[][] = [];
  for (const opts of [{ resolution: 64 }, { resolution: 128 }, { cellSize: undefined as number | undefined }]) {
    const run = measure(100, 5, () => {
      body.place();
      return body.polygonize(opts).triangles;
    });
    const s = summarize(run.ms);
    const g = body.gridStats();
    const label = opts.cellSize === undefined && !('resolution' in opts) ? `document cell size ${g.cellSize.toFixed(3)} m` : `${(opts as { resolution: number }).resolution} cells`;
    penguinRows.push([label, g.cells.join('×'), `${fmt(s.median)} / ${fmt(s.p95)}`, Math.round(run.triangles), body.vertexCount, `${g.evaluated} / ${g.touched} / ${g.bricks}`]);
  }
  body.dispose();
  rig.dispose();

  const markdown = [
    'three.js `webgl_marchingcubes` ball motion (`updateCubes`, isolation 80, subtract 12, no floor plane), same field',
    "(the `three` kernel in three's normalised coordinates and grid: points 1 … res−2 of res³ over [0, 1]³).",
    'Both make positions, normals and per-vertex colours (three.js: `enableColors` on, `enableUvs` off); three.js outputs',
    'a triangle soup, the WASM Body an indexed mesh (each vertex once).',
    'Frames are interleaved (three.js, WASM, WASM without simd128 on the same balls, the order rotating each frame, after',
    '8 warm-up frames), so machine noise hits all alike. ms per frame, median / p95; ratio = three.js median / WASM median.',
    '',
    table(['grid / balls', 'three.js MarchingCubes', 'WASM Body (simd128)', 'ratio', 'WASM without simd128', 'three.js triangles', 'WASM triangles'], rows),
    '',
    `WASM cost growth: ${growth.join('; ')}.`,
    '',
    "Penguin body (public/characters/penguin.json, rest pose; `place()` + `polygonize()` per frame):",
    '',
    table(['resolution', 'cells', 'ms median / p95', 'triangles', 'vertices', 'bricks evaluated / touched / in box'], penguinRows),
  ].join('\n');
  return { title: 'Metaballs: sparse marching cubes vs three.js MarchingCubes', markdown };
}
