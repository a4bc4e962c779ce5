// Export speed and size: a 10-second walk of each character as a skinned, animated .glb and as
// BVH, timed from the character document to the file's bytes (clip sampling by the real gait in
// WASM, then writing), after one warm-up export; and the compact .glb (quantised) against the
// float one, gzipped and with EXT_meshopt_compression on top (the anchor, meshopt-anchor.ts).
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import { parseCharacter } from '../web/src/character.js';
import { walkClip } from '../web/src/anim/clips.js';
import { skinnedGlb } from '../web/src/io/skinned-gltf.js';
import { restBodyMesh } from '../web/src/io/skinned-body.js';
import { bvhText } from '../web/src/io/bvh.js';
import { loadSkeg } from '../tests/support/wasm-node.js';
import { summarize, table } from './stats.js';
import { meshoptGlb } from './meshopt-anchor.js';
import type { BenchSection } from './run.js';

const SECONDS = 10;
const FPS = 30;
const RUNS = 5;

export default async function run(): Promise<BenchSection> {
  loadSkeg();
  const rows: (string | number)[][] = [];
  const compactRows: (string | number)[][] = [];
  const kib = (n: number) => (n / 1024).toFixed(0);
  for (const name of ['penguin', 'barbapapa', 'noseguy']) {
    const doc = parseCharacter(readFileSync(new URL(`../public/characters/${name}.json`, import.meta.url), 'utf8'));
    const steps = Math.max(1, Math.round(SECONDS / (doc.gait?.stepSeconds ?? 0.7)));
    const times = { sample: [] as number[], body: [] as number[], glb: [] as number[], bvh: [] as number[], compact: [] as number[] };
    let bytes = 0;
    let clipBytes = 0;
    let bvhBytes = 0;
    let seconds = 0;
    let float: Uint8Array = new Uint8Array();
    let compact: Uint8Array = new Uint8Array();
    let compactClipBytes = 0;
    for (let r = 0; r <= RUNS; r++) {
      const t0 = performance.now();
      const { skeleton, clip } = walkClip(doc, steps, { fps: FPS });
      const t1 = performance.now();
      const mesh = restBodyMesh(doc) ?? undefined;
      const tb = performance.now();
      const glb = await skinnedGlb({ name, skeleton, mesh, clips: [clip] });
      const t2 = performance.now();
      const bvh = bvhText(skeleton, clip);
      const t3 = performance.now();
      const small = await skinnedGlb({ name, skeleton, mesh, clips: [clip], compact: true });
      const t4 = performance.now();
      if (r === 0) continue;
      times.sample.push(t1 - t0);
      times.body.push(tb - t1);
      times.glb.push(t2 - tb);
      times.bvh.push(t3 - t2);
      times.compact.push(t4 - t3);
      const motionOnly = await skinnedGlb({ name, skeleton, clips: [clip] });
      clipBytes = motionOnly.byteLength;
      compactClipBytes = (await skinnedGlb({ name, skeleton, clips: [clip], compact: true })).byteLength;
      float = glb;
      compact = small;
      bytes = glb.byteLength;
      bvhBytes = bvh.length;
      seconds = clip.roots.length / 3 / FPS;
    }
    const m = (a: number[]) => summarize(a).median.toFixed(1);
    const meshopt = await meshoptGlb(compact);
    const gz = (b: Uint8Array) => gzipSync(b, { level: 9 }).byteLength;
    compactRows.push([name, kib(float.byteLength), kib(gz(float)), m(times.glb), `**${kib(compact.byteLength)}** (${(compact.byteLength / float.byteLength).toFixed(2)})`, `${kib(gz(compact))} (${(gz(compact) / gz(float)).toFixed(2)})`, (compactClipBytes / seconds / 1024).toFixed(1), m(times.compact), `${kib(meshopt.bytes.byteLength)} (${(meshopt.bytes.byteLength / float.byteLength).toFixed(2)})`, `${kib(gz(meshopt.bytes))} (${(gz(meshopt.bytes) / gz(float)).toFixed(2)})`, meshopt.ms.toFixed(1), `${meshopt.errors} / ${meshopt.warnings}`]);
    rows.push([name, `${steps} steps, ${seconds.toFixed(1)} s`, m(times.sample), m(times.body), m(times.glb), `**${m(times.sample.map((t, i) => t + times.body[i]! + times.glb[i]!))}**`, (bytes / 1024).toFixed(0), (clipBytes / seconds / 1024).toFixed(1), m(times.bvh), (bvhBytes / seconds / 1024).toFixed(1)]);
  }
  return {
    title: 'Export: a 10-second walk as skinned, animated glTF and BVH',
    markdown: `${table(['character', 'clip', 'sample the walk ms', 'rest body + weights ms', 'write .glb ms', 'total .glb ms (goal ≤ 200)', '.glb KiB', 'clip KiB per s', 'write BVH ms', 'BVH KiB per s'], rows)}\n\nMedian of ${RUNS} runs after a warm-up, in Node, from the character document to the file's bytes; ${FPS} fps, a rotation track per node and a translation track for the root (glTF-Transform writes the file). The rest body is polygonised at the document's cell size with four bones per vertex (field/skin.rs); its size is paid once, the clip's per second.

${table(['character', 'float .glb KiB', 'gzip -9 KiB', 'write float ms', 'compact .glb KiB (× float)', 'compact gzip KiB (× float gzip)', 'compact clip KiB per s', 'write compact ms', '+ meshopt KiB (× float)', 'meshopt gzip KiB (× float gzip)', 'meshopt encode ms', 'meshopt: validator errors / warnings'], compactRows)}

The same 10-second walks, \`compact: true\` (web/src/io/compact-gltf.ts): KHR_mesh_quantization mesh (int16 positions, int8 normals, uint8 colours and weights, uint8 joints, uint16 indices) and int16 rotations; \`write\` times are from the sampled clip and the rest body to the bytes. The meshopt columns are the anchor, not shipped: EXT_meshopt_compression (glTF-Transform + \`meshoptimizer\`, lossless QUANTIZE mode) over the compact file, encoded once.

Why compact is quantisation and not meshopt: the quantised file needs nothing from its reader beyond KHR_mesh_quantization, which three.js GLTFLoader (tests) and Blender 3.4 (the optional Blender check) read as they are, and glTF-Validator checks every value in it (0 errors, 0 warnings in the tests). It plays back as the float file does: every joint within 0.09 mm in three.js (int16 rotations), the skinned body within 0.05 mm of the float file's (tests/unit/gltf-compact.test.ts). Meshopt on top halves it again (0.19–0.21 of the float file; 0.32–0.33 gzipped, against 0.52–0.56 for the quantised file gzipped) and validates with 0 errors and 0 warnings, but the validator cannot look inside the compressed views (an UNSUPPORTED_EXTENSION info), every reader has to be handed a decoder (three.js: \`setMeshoptDecoder\`), and the library would take two more runtime dependencies and an encoder that instantiates its WASM on import. Served with gzip, the quantised file is already half the float one.`,
  };
}
