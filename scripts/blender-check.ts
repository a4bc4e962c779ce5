// Optional check with Blender's own glTF importer (not part of `npm test`: Blender is not a
// dependency): each built-in character's 2-step walk is written as a .glb (float and compact),
// Blender imports it headless (scripts/blender-check.py), plays the clip and compares every
// joint's bone head with Skeg's joint at each frame, and its skinned body at the last frame
// with three.js' skinned vertices; then RobotExpressive.glb with a walk added, against three.js'
// playback of the same file, which must import as one action; then the BVH of the robot with
// Mixamo names through Blender's BVH importer. Fails beyond the bounds below (about 2.5× what
// was measured).
//   npx tsx scripts/blender-check.ts [BLENDER]   (default: blender on PATH; Debian: apt install blender python3-numpy)
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { Character } from '../web/src/character.js';
import { skinnedGlb } from '../web/src/io/skinned-gltf.js';
import { restBodyMesh } from '../web/src/io/skinned-body.js';
import { loadSkeg } from '../tests/support/wasm-node.js';
import { recordWalk, skeletonOf, FPS } from '../tests/support/recording.js';
import { skinnedBodyAt } from '../tests/support/gltf-playback.js';
import { AnimationMixer, LoopOnce, Vector3, type Object3D } from 'three';
import { gltfLoader, loadRiggedGltf } from '../web/src/gltf/load.js';
import { importedCharacter } from '../web/src/gltf/imported-character.js';
import { SkinnedLook } from '../web/src/viewer/skinned-look.js';
import { animationGlb } from '../web/src/viewer/animation-export.js';
import { WebIO } from '@gltf-transform/core';
import { KHRMeshQuantization } from '../web/src/io/compact-gltf.js';
import { exportImported, readImported } from '../web/src/gltf/imported-export.js';

const blender = process.argv[2] ?? 'blender';
// The bounds, about 2.5× what was measured (Blender 3.4.1, 2026-12-22): joints 0.0008 mm
// (compact, int16 rotations: 0.083 mm), the skinned body 0.0003 mm from three.js' at most.
const JOINT_MM = 0.002;
const COMPACT_JOINT_MM = 0.2;
const SKIN_MM = 0.001;
// The robot against three.js' playback of the same file: measured 0.0026 mm (2026-12-23).
const ROBOT_JOINT_MM = 0.006;

/** What is wrong in Blender's report `out` of one file (none: it passed). */
function judge(out: string, compact: boolean): string[] {
  const faults: string[] = [];
  const worst = Number(/worst mm ([\d.]+)/.exec(out)?.[1] ?? NaN);
  const bound = compact ? COMPACT_JOINT_MM : JOINT_MM;
  if (!(worst <= bound)) faults.push(`worst joint ${worst} mm from Skeg's (bound ${bound} mm)`);
  if (!/missing \[\]/.test(out)) faults.push(`joints missing in Blender: ${/missing (\[.*?\])/.exec(out)?.[1] ?? '?'}`);
  const skin = Number(/SKIN vertices \d+ mean mm [\d.]+ max mm ([\d.]+)/.exec(out)?.[1] ?? NaN);
  if (!compact && !(skin <= SKIN_MM)) faults.push(`skinned body ${skin} mm from three.js' (bound ${SKIN_MM} mm)`);
  const actions = /actions \[(.*?)\]/.exec(out)?.[1]?.split(',').filter((a) => a.trim().length > 0).length ?? 0;
  if (actions !== 1) faults.push(`${actions} actions where the file has one clip`);
  return faults;
}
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
    const out = execFileSync(blender, ['-b', '--python', script, '--', file, reference], { encoding: 'utf8', timeout: 300_000 });
    const lines = out.split('\n').filter((l) => /^(BLENDER|RESULT|SKIN)/.test(l));
    console.log(`${name}${compact ? ' (compact)' : ''}:\n  ${lines.join('\n  ')}`);
    const faults = judge(out, compact);
    for (const f of faults) console.log(`  FAILED: ${f}`);
    if (faults.length > 0) failed = true;
  }
  c.dispose();
}
// An imported file made by others: the robot (14 meshes, 2 skins, nodes scaled ×100) with a walk
// of 2 steps added by Skeg. The reference is three.js' playback of the same file (joint nodes in
// the file's units, by their names in the file), which the unit tests hold to Skeg's joints.
{
  const file = 'RobotExpressive.glb';
  const bytes = readFileSync(new URL(`../tests/assets/${file}`, import.meta.url));
  const gltf = await loadRiggedGltf(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer, file, { fitHeight: 1.2 });
  const c = Character.fromJSON(importedCharacter(gltf).document);
  const look = new SkinnedLook(gltf, {});
  const { bytes: glb } = await animationGlb(c, look, { steps: 2, fps: FPS });
  const clip = 'walk 2 steps';
  const played = await gltfLoader().parseAsync(glb.slice().buffer, '');
  const json = played.parser.json as { nodes: { name?: string }[]; skins: { joints: number[] }[] };
  const jointNodes = [...new Set(json.skins.flatMap((s) => s.joints))];
  const objects = new Map<number, Object3D>();
  played.scene.traverse((o) => {
    const index = played.parser.associations.get(o)?.nodes;
    if (index !== undefined && !objects.has(index)) objects.set(index, o);
  });
  const mixer = new AnimationMixer(played.scene);
  const animation = played.animations.find((a) => a.name === clip)!;
  mixer.clipAction(animation).setLoop(LoopOnce, 1).play().clampWhenFinished = true;
  const frames = Math.round(animation.duration * FPS) + 1;
  const positions: number[][] = [];
  const w = new Vector3();
  for (let f = 0; f < frames; f++) {
    mixer.setTime(f / FPS);
    played.scene.updateMatrixWorld(true);
    positions.push(jointNodes.flatMap((n) => objects.get(n)!.getWorldPosition(w).toArray()));
  }
  const reference = join(dir, 'robot.json');
  writeFileSync(reference, JSON.stringify({ fps: FPS, clip, joints: jointNodes.map((n) => json.nodes[n]!.name!), positions }));
  const out = join(dir, 'robot-walk.glb');
  writeFileSync(out, glb);
  const report = execFileSync(blender, ['-b', '--python', script, '--', out, reference], { encoding: 'utf8', timeout: 300_000 });
  console.log(`${file} + ${clip}:\n  ${report.split('\n').filter((l) => /^(BLENDER|RESULT|action)/.test(l)).join('\n  ')}`);
  const worst = Number(/worst mm ([\d.]+)/.exec(report)?.[1] ?? NaN);
  // In the file's units (the robot's are centimetres scaled ×100 to metres by its root node).
  if (!(worst <= ROBOT_JOINT_MM)) { console.log(`  FAILED: worst joint ${worst} mm from three.js' (bound ${ROBOT_JOINT_MM} mm)`); failed = true; }
  if (!/missing \[\]/.test(report)) { console.log('  FAILED: joint nodes missing in Blender'); failed = true; }
  const actions = (/actions \[(.*?)\]/.exec(report)?.[1] ?? '').split(',').filter((a) => a.includes(clip)).length;
  if (actions !== 1) { console.log(`  FAILED: Blender made ${actions} actions of the clip '${clip}' (one clip, one action)`); failed = true; }
  look.dispose();
  c.dispose();
}

// The BVH of a Mixamo-named rig (the robot's joints renamed `mixamorig:<name>`) through
// Blender's BVH importer: one armature whose bones are the file's joints, by the names written
// (`mixamorig_Hips`…: bvh.ts writes [A-Za-z0-9_]), with the clip as one action.
{
  const io = new WebIO().registerExtensions([KHRMeshQuantization]);
  const doc = await io.readBinary(readFileSync(new URL('../tests/assets/RobotExpressive.glb', import.meta.url)));
  const joints = new Set(doc.getRoot().listSkins().flatMap((s) => s.listJoints()));
  for (const node of doc.getRoot().listNodes()) {
    const parent = node.getParentNode();
    if (joints.has(node) || (parent && joints.has(parent) && !node.getMesh() && node.listChildren().length === 0)) node.setName(`mixamorig:${node.getName()}`);
  }
  const bytes = await io.writeBinary(doc);
  const source = await readImported(bytes.slice().buffer, 'MixamoRobot.glb');
  const text = (await exportImported(source, { kind: 'walk', steps: 2 }, { format: 'bvh', fps: FPS })).data as string;
  const written = [...text.matchAll(/^\s*(?:ROOT|JOINT) (\S+)$/gm)].map((m) => m[1]!);
  const file = join(dir, 'mixamo-robot.bvh');
  writeFileSync(file, text);
  // Debian's Blender 3.4.1 runs Python 3.11, which dropped the 'U' open() mode its BVH importer
  // asks for: the importer's own open() without it.
  const expr = [
    'import bpy, builtins, io_anim_bvh.import_bvh as ib',
    "ib.open = lambda f, mode='r', *a, **k: builtins.open(f, mode.replace('U', ''), *a, **k)",
    `bpy.ops.import_anim.bvh(filepath=${JSON.stringify(file)})`,
    "arms = [o for o in bpy.data.objects if o.type == 'ARMATURE']",
    "print('BVH armatures', len(arms), 'actions', len(bpy.data.actions), 'bones', ' '.join(b.name for a in arms for b in a.data.bones))",
  ].join('\n');
  const report = execFileSync(blender, ['-b', '--python-expr', expr], { encoding: 'utf8', timeout: 300_000 });
  const line = report.split('\n').find((l) => l.startsWith('BVH armatures')) ?? '';
  const bones = line.split(' bones ')[1]?.split(' ').filter((b) => b.length > 0) ?? [];
  console.log(`MixamoRobot BVH (walk 2 steps, ${written.length} joints written):\n  ${line.split(' bones ')[0]} bones ${bones.length}: ${bones.slice(0, 4).join(' ')} …`);
  if (!/^BVH armatures 1 actions 1$/.test(line.split(' bones ')[0] ?? '')) { console.log('  FAILED: one armature and one action expected'); failed = true; }
  if (bones.length !== written.length || [...bones].sort().join() !== [...written].sort().join()) { console.log(`  FAILED: Blender's bones are not the ${written.length} joints written`); failed = true; }
}

console.log(failed ? 'FAILED (see above)' : `every joint within ${JOINT_MM} mm (compact ${COMPACT_JOINT_MM} mm), the skinned body within ${SKIN_MM} mm of three.js', one action per file; the Mixamo-named BVH as its joints' bones`);
rmSync(dir, { recursive: true, force: true });
process.exit(failed ? 1 : 0);
