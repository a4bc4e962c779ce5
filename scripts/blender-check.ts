// Optional check with Blender's own glTF importer (not part of `npm test`: Blender is not a
// dependency): each built-in character's 2-step walk is written as a .glb (float and compact),
// Blender imports it headless (scripts/blender-check.py), plays the clip and compares every
// joint's bone head with Skeg's joint at each frame, and its skinned body at the last frame
// with three.js' skinned vertices.
//   npx tsx scripts/blender-check.ts [BLENDER]   (default: blender on PATH; Debian: apt install blender python3-numpy)
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { Character } from '../web/src/character.js';
import { skinnedGlb } from '../web/src/io/skinned-gltf.js';
import { restBodyMesh } from '../web/src/io/skinned-body.js';
import { loadSkeg } from '../tests/support/wasm-node.js';
import { recordWalk, skeletonOf, FPS } from '../tests/support/recording.js';
import { skinnedBodyAt } from '../tests/support/gltf-playback.js';

const blender = process.argv[2] ?? 'blender';
const script = fileURLToPath(new URL('./blender-check.py', import.meta.url));
const dir = mkdtempSync(join(tmpdir(), 'skeg-blender-'));
loadSkeg();
(globalThis as { self?: unknown }).self ??= globalThis;
let failed = false;
for (const name of ['penguin', 'barbapapa', 'noseguy']) {
  const c = Character.fromJSON(readFileSync(new URL(`../public/characters/${name}.json`, import.meta.url), 'utf8'));
  const rec = recordWalk(c);
  const mesh = restBodyMesh(c.document)!;
  const float = await skinnedGlb({ name, skeleton: skeletonOf(c), mesh, clips: [rec.clip] });
  const reference = join(dir, `${name}.json`);
  writeFileSync(reference, JSON.stringify({ fps: FPS, clip: rec.clip.name, joints: c.rig.jointNames, positions: rec.positions.map((p) => Array.from(p)), skinnedLast: Array.from(await skinnedBodyAt(float, (rec.positions.length - 1) / FPS)) }));
  for (const compact of [false, true]) {
    const file = join(dir, `${name}${compact ? '-compact' : ''}.glb`);
    writeFileSync(file, compact ? await skinnedGlb({ name, skeleton: skeletonOf(c), mesh, clips: [rec.clip], compact }) : float);
    const out = execFileSync(blender, ['-b', '--python', script, '--', file, reference], { encoding: 'utf8' });
    const lines = out.split('\n').filter((l) => /^(BLENDER|RESULT|SKIN)/.test(l));
    console.log(`${name}${compact ? ' (compact)' : ''}:\n  ${lines.join('\n  ')}`);
    const worst = Number(/worst mm ([\d.]+)/.exec(out)?.[1] ?? NaN);
    if (!(worst < 1)) failed = true;
  }
  c.dispose();
}
console.log(failed ? 'FAILED: a joint is 1 mm or more from Skeg\'s in Blender (or Blender failed)' : 'every joint within 1 mm in Blender');
process.exit(failed ? 1 : 0);
