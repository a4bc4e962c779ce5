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
import { ballAt, ISO, measure, measureSideBySide, strengthFor, SUBTRACT, wasmFrame, type Frame, type RawLike, type Run } from './scene.js';

const NOSIMD_DIR = '/tmp/skeg-nosimd';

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
