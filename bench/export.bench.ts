// Export speed and size: a 10-second walk of each character as a skinned, animated .glb and as
// BVH, timed from the character document to the file's bytes (clip sampling by the real gait in
// WASM, then writing), after one warm-up export.
import { readFileSync } from 'node:fs';
import { parseCharacter } from '../web/src/character.js';
import { walkClip } from '../web/src/anim/clips.js';
import { skinnedGlb } from '../web/src/io/skinned-gltf.js';
import { restBodyMesh } from '../web/src/io/skinned-body.js';
import { bvhText } from '../web/src/io/bvh.js';
import { loadSkeg } from '../tests/support/wasm-node.js';
import { summarize, table } from './stats.js';
import type { BenchSection } from './run.js';

const SECONDS = 10;
const FPS = 30;
const RUNS = 5;

export default async function run(): Promise<BenchSection> {
  loadSkeg();
  const rows: (string | number)[][] = [];
  for (const name of ['penguin', 'barbapapa', 'noseguy']) {
    const doc = parseCharacter(readFileSync(new URL(`../public/characters/${name}.json`, import.meta.url), 'utf8'));
    const steps = Math.max(1, Math.round(SECONDS / (doc.gait?.stepSeconds ?? 0.7)));
    const times = { sample: [] as number[], body: [] as number[], glb: [] as number[], bvh: [] as number[] };
    let bytes = 0;
    let clipBytes = 0;
    let bvhBytes = 0;
    let seconds = 0;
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
      if (r === 0) continue;
      times.sample.push(t1 - t0);
      times.body.push(tb - t1);
      times.glb.push(t2 - tb);
      times.bvh.push(t3 - t2);
      const motionOnly = await skinnedGlb({ name, skeleton, clips: [clip] });
      clipBytes = motionOnly.byteLength;
      bytes = glb.byteLength;
      bvhBytes = bvh.length;
      seconds = clip.roots.length / 3 / FPS;
    }
    const m = (a: number[]) => summarize(a).median.toFixed(1);
    rows.push([name, `${steps} steps, ${seconds.toFixed(1)} s`, m(times.sample), m(times.body), m(times.glb), `**${m(times.sample.map((t, i) => t + times.body[i]! + times.glb[i]!))}**`, (bytes / 1024).toFixed(0), (clipBytes / seconds / 1024).toFixed(1), m(times.bvh), (bvhBytes / seconds / 1024).toFixed(1)]);
  }
  return {
    title: 'Export: a 10-second walk as skinned, animated glTF and BVH',
    markdown: `${table(['character', 'clip', 'sample the walk ms', 'rest body + weights ms', 'write .glb ms', 'total .glb ms (goal ≤ 200)', '.glb KiB', 'clip KiB per s', 'write BVH ms', 'BVH KiB per s'], rows)}\n\nMedian of ${RUNS} runs after a warm-up, in Node, from the character document to the file's bytes; ${FPS} fps, a rotation track per node and a translation track for the root (glTF-Transform writes the file). The rest body is polygonised at the document's cell size with four bones per vertex (field/skin.rs); its size is paid once, the clip's per second.`,
  };
}
