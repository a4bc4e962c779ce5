// The builder's cost per edit in Node: a 20-joint character (the biped template grown by eight
// joints), one radius change at a time, split into its three parts: the edit on the document
// (web/src/build/edit.ts), the rebuild (Character.fromJSON: the WASM checks, rig, body) and the
// mesh (polygonise at the document's cell size). The app adds one drawn frame (measured in
// tests/e2e/builder.test.ts, printed there, not timed here).
import { addJoint, setRadius } from '../web/src/build/edit.js';
import { template } from '../web/src/build/templates.js';
import { Character } from '../web/src/character.js';
import type { CharacterDocument } from '../web/src/character.js';
import { loadSkeg } from '../tests/support/wasm-node.js';
import { summarize, table } from './stats.js';
import type { BenchSection } from './run.js';

const EDITS = 200;
const WARMUP = 20;

/** The biped template grown, by one joint at a time from the head, to `joints` joints. */
function twentyJoints(joints: number): CharacterDocument {
  let doc = template('biped');
  let tip = doc.skeleton.joints.find((j) => /head/i.test(j.name))!.name;
  for (let i = 0; doc.skeleton.joints.length < joints; i++) {
    const at = doc.skeleton.joints.find((j) => j.name === tip)!.position;
    const added = addJoint(doc, tip, [at[0], at[1] + 0.06, at[2] + 0.02 * (i % 2)], { mirror: false });
    doc = added.doc;
    tip = added.names[0]!;
  }
  return doc;
}

export default async function run(): Promise<BenchSection> {
  loadSkeg();
  const doc = twentyJoints(20);
  const joint = doc.skeleton.joints[Math.floor(doc.skeleton.joints.length / 2)]!.name;
  const edit: number[] = [];
  const rebuild: number[] = [];
  const mesh: number[] = [];
  let current = doc;
  let triangles = 0;
  for (let i = 0; i < WARMUP + EDITS; i++) {
    const t0 = performance.now();
    current = setRadius(current, joint, 0.05 + 0.0002 * (i % 50), { mirror: false });
    const t1 = performance.now();
    const c = Character.fromJSON(current);
    const t2 = performance.now();
    triangles = c.polygonize().triangles;
    const t3 = performance.now();
    c.dispose();
    if (i < WARMUP) continue;
    edit.push(t1 - t0);
    rebuild.push(t2 - t1);
    mesh.push(t3 - t2);
  }
  const total = edit.map((e, i) => e + rebuild[i]! + mesh[i]!);
  const ms = (xs: number[]) => summarize(xs).median.toFixed(2);
  const p95 = (xs: number[]) => summarize(xs).p95.toFixed(2);
  const rows = [[`${doc.skeleton.joints.length} joints, ${doc.body.sources.length} sources, ${triangles} triangles`, ms(edit), ms(rebuild), ms(mesh), `**${ms(total)}**`, p95(total)]];
  return {
    title: 'Builder: one edit',
    markdown: `${table(['character', 'edit ms', 'rebuild ms', 'mesh ms', 'total ms (median)', 'total ms (p95)'], rows)}

Medians of ${EDITS} radius changes after ${WARMUP} of warm-up, in Node, one thread: the edit on the character document (web/src/build/), the rebuild from the document (Character.fromJSON: the WASM checks, rig and body) and the mesh at the document's cell size. The app draws one frame on top (tests/e2e/builder.test.ts prints that total in headless Chromium on SwiftShader).`,
  };
}
