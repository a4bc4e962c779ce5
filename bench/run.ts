// `npm run bench`: runs every bench/*.bench.ts (alphabetical), prints each section and writes
// them all to BENCHMARKS.md. A bench module's default export returns { title, markdown }.
import { readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { cpus } from 'node:os';
import { fileURLToPath, pathToFileURL } from 'node:url';

export interface BenchSection {
  title: string;
  markdown: string;
}

const here = fileURLToPath(new URL('.', import.meta.url));
const only = process.argv.slice(2);
const files = readdirSync(here)
  .filter((f) => f.endsWith('.bench.ts'))
  .filter((f) => only.length === 0 || only.some((o) => f.includes(o)))
  .sort();

const sections: BenchSection[] = [];
for (const file of files) {
  const mod = (await import(pathToFileURL(here + file).href)) as { default: () => Promise<BenchSection> };
  console.log(`\n## ${file}`);
  const section = await mod.default();
  console.log(`\n### ${section.title}\n\n${section.markdown}`);
  sections.push(section);
}

/** Which well-kept libraries do the work, and where hand-written code won a measurement. */
const LIBRARIES = `
## Libraries, and where hand-written code won

| job | used | why |
| --- | --- | --- |
| dense solve in the IK (Cholesky of the m×m JJᵀ + λ²I, m = 3 × goals) | nalgebra | a hand-written Cholesky was 1.6× faster at 3×3 and ~5 % at 12×12, but factorising is ~2 % of an iteration: not worth owning |
| 3-D math (vectors, quaternions) | glam (DVec3/DQuat in the solver, Vec3A/Vec4 lanes with simd128) | |
| JSON documents | serde + serde_json | precise error positions (line, column) for the messages |
| marching cubes | hand-written sparse bricks (rust/src/mesh/) | three.js MarchingCubes is the anchor above (about 8× to 55× slower than one WASM thread by grid and ball count, dense grid, triangle soup); no crate does sparse bricks with blend groups, shared vertices and analytic normals |
| threads | the threaded build's own pool over \`worker_threads\` and \`Atomics\` (tests/support/threads-node.ts) | wasm-bindgen-rayon targets browsers (Web Workers) and a work-stealing pool; a frame here is 2–4 fixed slabs, woken and joined with a few \`Atomics\` words |
| camera, static body export, import | three.js OrbitControls, GLTFExporter, GLTFLoader (rigged glTF import, in the app and in Node tests) | |
| skinned, animated glTF export (app, element, command line) | glTF-Transform (\`@gltf-transform/core\`): one writer for the browser and Node | GLTFExporter needs a DOM (FileReader) and three.js objects; glTF-Transform writes from our arrays in both, and keeps an imported file's meshes, materials and clips as they are when the pose is added (export of a 10-second penguin walk: 28 ms, table above) |
| checking every file we write | Khronos' glTF-Validator (npm \`gltf-validator\`) in the tests; three.js GLTFLoader + AnimationMixer and BVHLoader play the files back | |
| BVH export | hand-written (web/src/io/bvh.ts, 80 lines over the shared node plan) | no maintained BVH writer on npm; three.js has only the loader, used to check ours |
| settings panel | lil-gui | |
| video | the browser's MediaRecorder over canvas.captureStream() | |
`;

const machine = `${cpus().length} × ${cpus()[0]?.model ?? 'unknown CPU'}, Node ${process.version}`;
const header = `# Benchmarks\n\nWritten by \`npm run bench\` on ${new Date().toISOString().slice(0, 10)} (${machine}).\nSingle-threaded unless a column says \`2 threads\`; WASM is the release build (simd128), the threaded build for the 2-thread columns. Each anchor runs in the same Node process on the same inputs.\n`;
if (only.length === 0) {
  // bench/memory.md: figures a browser test measures (per-viewer memory), kept across bench runs.
  const measuredByTests = readFileSync(new URL('./memory.md', import.meta.url), 'utf8');
  writeFileSync(new URL('../BENCHMARKS.md', import.meta.url), header + sections.map((s) => `\n## ${s.title}\n\n${s.markdown}\n`).join('') + LIBRARIES + measuredByTests);
  console.log('\nwrote BENCHMARKS.md');
} else {
  console.log('\n(partial run: BENCHMARKS.md not written)');
}
