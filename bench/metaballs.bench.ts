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
import { MeshPool, threadedBuilt, type ThreadedRawBody } from '../tests/support/threads-node.js';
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
  // The threaded build: this thread and one worker thread (the machine's 2 cores). Here the
  // worker spins between its frames (longer than a three.js frame at 128³): it is awake when
  // the next frame comes. The sleeping worker is measured after the table.
  const pool = threadedBuilt() ? await MeshPool.start(1, { spinMs: 400 }) : null;
  if (!pool) console.warn('no threaded build (rust/pkg-threads): the 2-thread column is n/a');
  const rows: (string | number)[][] = [];
  const medians = new Map<string, number>();
  for (const n of [10, 30]) {
    for (const res of [28, 64, 128]) {
      const frames = res === 128 ? 40 : res === 64 ? 100 : 200;
      const simdRaw = simdMake();
      const plainRaw = noSimd ? noSimd() : null;
      const threadedRaw = pool ? new pool.skeg.RawBody(400_000, 800_000) : null;
      const impls = [threeFrame(res, n), wasmFrame(simdRaw, res, n)];
      if (threadedRaw) impls.push(wasmFrame(threadedRaw as unknown as RawLike, res, n, (r) => pool!.mesh(r as unknown as ThreadedRawBody, ISO, 0, res - 3)));
      if (plainRaw) impls.push(wasmFrame(plainRaw, res, n));
      const runs = measureSideBySide(frames, 8, impls);
      const [three, wasm] = runs as [Run, Run];
      const threaded = threadedRaw ? runs[2] : undefined;
      const plain = plainRaw ? runs[threadedRaw ? 3 : 2] : undefined;
      simdRaw.free();
      plainRaw?.free();
      threadedRaw?.free();
      const t = summarize(three.ms);
      const w = summarize(wasm.ms);
      const p = plain ? summarize(plain.ms) : null;
      const th = threaded ? summarize(threaded.ms) : null;
      if (threaded && Math.abs(threaded.triangles - wasm.triangles) > 0.5) throw new Error(`threaded mesh differs: ${threaded.triangles} vs ${wasm.triangles} triangles`);
      medians.set(`${n}/${res}`, w.median);
      if (th) medians.set(`${n}/${res}/threads`, th.median);
      rows.push([
        `${res}³ / ${n}`,
        `${fmt(t.median)} / ${fmt(t.p95)}`,
        `${fmt(w.median)} / ${fmt(w.p95)}`,
        `**${(t.median / w.median).toFixed(1)}×**`,
        th ? `${fmt(th.median)} / ${fmt(th.p95)}` : 'n/a',
        th ? `**${(t.median / th.median).toFixed(1)}×**` : 'n/a',
        p ? `${fmt(p.median)} (simd ${(p.median / w.median).toFixed(2)}×)` : 'n/a',
        Math.round(three.triangles),
        Math.round(wasm.triangles),
      ]);
      console.log(rows[rows.length - 1]!.join(' | '));
    }
  }
  await pool?.close();

  // The same with a worker that sleeps between frames (Atomics.wait), woken at each frame.
  const sleepRows: (string | number)[][] = [];
  const sleeping = threadedBuilt() ? await MeshPool.start(1, { spinMs: 0 }) : null;
  for (const res of sleeping ? [64, 128] : []) {
    const n = 30;
    const simdRaw = simdMake();
    const threadedRaw = new sleeping!.skeg.RawBody(400_000, 800_000);
    const runs = measureSideBySide(res === 128 ? 40 : 100, 8, [threeFrame(res, n), wasmFrame(simdRaw, res, n), wasmFrame(threadedRaw as unknown as RawLike, res, n, (r) => sleeping!.mesh(r as unknown as ThreadedRawBody, ISO, 0, res - 3))]);
    simdRaw.free();
    threadedRaw.free();
    const [t, w, th] = runs.map((r) => summarize(r.ms)) as [ReturnType<typeof summarize>, ReturnType<typeof summarize>, ReturnType<typeof summarize>];
    sleepRows.push([`${res}³ / ${n}`, `${fmt(t.median)} / ${fmt(t.p95)}`, `${fmt(w.median)} / ${fmt(w.p95)}`, `**${(t.median / w.median).toFixed(1)}×**`, `${fmt(th.median)} / ${fmt(th.p95)}`, `**${(t.median / th.median).toFixed(1)}×**`]);
    console.log(sleepRows[sleepRows.length - 1]!.join(' | '));
  }
  await sleeping?.close();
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
    'WASM, 2 threads: the threaded build (rust/pkg-threads: shared memory, atomics) making each frame in two slabs of brick',
    'layers, one on the Node main thread and one on a worker thread, welded where they meet (RawBody.polygonizeBegin /',
    'meshPart / polygonizeFinish; the same triangles as one thread). three.js and the other WASM columns use one thread.',
    'Frames are interleaved (three.js, WASM, WASM on 2 threads, WASM without simd128 on the same balls, the order rotating each frame, after',
    '8 warm-up frames), so machine noise hits all alike. ms per frame, median / p95; ratio = three.js median / WASM median.',
    '',
    table(['grid / balls', 'three.js MarchingCubes', 'WASM Body (simd128)', 'ratio', 'WASM, 2 threads', 'ratio (2 threads)', 'WASM without simd128', 'three.js triangles', 'WASM triangles'], rows),
    '',
    `WASM cost growth: ${growth.join('; ')}.`,
    '',
    'WASM on 2 threads with a worker that sleeps between frames (`MeshPool` `spinMs: 0`, woken by `Atomics.notify` at',
    "each frame while the main thread plans it); the table above keeps the worker spinning between frames (`spinMs: 400`).",
    'On this VM a vCPU woken from sleep runs slowly for a while, so the sleeping worker gains less:',
    '',
    sleepRows.length ? table(['grid / balls', 'three.js MarchingCubes', 'WASM Body (simd128)', 'ratio', 'WASM, 2 threads, sleeping worker', 'ratio (2 threads)'], sleepRows) : '(no threaded build)',
    '',
    "Penguin body (public/characters/penguin.json, rest pose; `place()` + `polygonize()` per frame):",
    '',
    table(['resolution', 'cells', 'ms median / p95', 'triangles', 'vertices', 'bricks evaluated / touched / in box'], penguinRows),
  ].join('\n');
  return { title: 'Metaballs: sparse marching cubes vs three.js MarchingCubes', markdown };
}
