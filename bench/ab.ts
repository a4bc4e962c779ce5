// A/B timing of WASM builds of the mesher against each other, for deciding whether a change
// is faster: every build is loaded into the same Node process and their frames interleave (the
// order rotating each frame), so machine noise hits all alike. On this VM an A/A run of one
// build against a copy of itself agrees within about ±5 %; separate processes, or
// instruction counts, were misleading (V8's code for the one large polygonise function
// moves by ±10 % with small source changes).
//
//   npm run bench:ab -- <pkg dir> <pkg dir> [...]   (wasm-pack --target web output folders)
//
// Scenes: three.js' moving balls (30 balls, 64³ and 128³) and the penguin's body (rest pose,
// 64 cells and its document cell size). Prints median ms per build and the ratio to the first.
import { existsSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { DT, measureSideBySide, wasmFrame, type Frame, type RawLike } from './scene.js';
import { summarize, table } from './stats.js';

interface Build {
  RawBody: {
    new (v: number, t: number): RawLike;
    fromDoc(doc: string, names: string[], bones: Uint32Array, rest: Float32Array, v: number, t: number): RawLike;
  };
}

async function load(dir: string, k: number): Promise<Build> {
  const js = resolve(dir, 'skeg.js');
  if (!existsSync(js)) throw new Error(`${dir}: no skeg.js (give folders made by wasm-pack --target web)`);
  // A distinct URL per build: each import is its own module instance with its own WASM memory.
  const mod = (await import(`${pathToFileURL(js).href}?build=${k}`)) as Build & { initSync(o: { module: BufferSource }): unknown };
  mod.initSync({ module: readFileSync(resolve(dir, 'skeg_bg.wasm')) });
  return mod;
}

function penguin(build: Build, resolution: number): Frame {
  const doc = JSON.parse(readFileSync(new URL('../public/characters/penguin.json', import.meta.url), 'utf8')) as {
    skeleton: { joints: { name: string; position: number[] }[]; bones: [string, string][] };
    body: unknown;
  };
  const names = doc.skeleton.joints.map((j) => j.name);
  const bones = Uint32Array.from(doc.skeleton.bones.flatMap(([a, b]) => [names.indexOf(a), names.indexOf(b)]));
  const rest = Float32Array.from(doc.skeleton.joints.flatMap((j) => j.position));
  const raw = build.RawBody.fromDoc(JSON.stringify(doc.body), names, bones, rest, 0, 0);
  return () => raw.polygonize(0, 0, resolution);
}

const dirs = process.argv.slice(2);
if (dirs.length < 2) {
  console.error('usage: npm run bench:ab -- <pkg dir A> <pkg dir B> [...]');
  process.exit(2);
}
const builds = await Promise.all(dirs.map(load));
const scenes: [string, number, (b: Build) => Frame][] = [
  ['balls 64³ / 30', 150, (b) => wasmFrame(new b.RawBody(400_000, 800_000), 64, 30)],
  ['balls 128³ / 30', 60, (b) => wasmFrame(new b.RawBody(400_000, 800_000), 128, 30)],
  ['penguin 64 cells', 150, (b) => penguin(b, 64)],
  ['penguin, document cell size', 150, (b) => penguin(b, 0)],
];
const rows: string[][] = [];
for (const [name, frames, make] of scenes) {
  const runs = measureSideBySide(frames, 10, builds.map(make));
  const medians = runs.map((r) => summarize(r.ms).median);
  const triangles = new Set(runs.map((r) => Math.round(r.triangles)));
  rows.push([name, ...medians.map((m, k) => (k === 0 ? m.toFixed(3) : `${m.toFixed(3)} (${(m / medians[0]!).toFixed(3)})`)), [...triangles].join(' / ')]);
  console.log(rows[rows.length - 1]!.join(' | '));
}
console.log(`\nms per frame, median (ratio to the first build), frames interleaved, ${DT.toFixed(4)} s of ball motion per frame\n`);
console.log(table(['scene', ...dirs, 'triangles'], rows));
