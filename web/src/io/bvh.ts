// Skeleton motion as BVH (Biovision Hierarchy), what motion-capture and retargeting tools read
// (Blender, MotionBuilder, three.js BVHLoader). The hierarchy is the node plan's (a joint per
// node, branch nodes where a joint has several bones out), so every joint lands where Skeg put
// it. The root carries Xposition Yposition Zposition; every joint Zrotation Xrotation Yrotation
// in degrees (R = Rz·Rx·Ry, the most common order); a leaf ends in an End Site a quarter of its
// bone further on, so tools draw it with a length. Joint names are written in [A-Za-z0-9_]
// (`bvhJointNames`): readers split on whitespace, and three.js binds a track `name.quaternion`
// by parsing the name, which takes `:` `/` `[` `]` for its own syntax (Mixamo's `mixamorig:Hips`
// bound no track); other characters (Blender's `Foot.L`) go too, for readers that want one word.

import { Euler, Quaternion } from 'three';
import { localRotation, planNodes, type ExportClip, type ExportSkeleton } from './node-plan.js';

/** BVH options. */
export interface BvhOptions {
  /** File units per metre: 1 writes metres (Blender imports them at size), 100 centimetres (common in motion capture). */
  unitsPerMetre?: number;
}

const _q = new Quaternion();
const _e = new Euler();
const _local = new Float32Array(4);

/**
 * The names a BVH file gives nodes named `names` (the node plan's joints and branch nodes
 * `joint>child`): each character outside [A-Za-z0-9_] becomes `_` (`mixamorig:Hips` →
 * `mixamorig_Hips`, `Spine>UpperLeg.L` → `Spine_UpperLeg_L`), an empty name `joint`. Names
 * stay unique: one already written that way keeps it, the others take `_2`, `_3`… in order.
 */
export function bvhJointNames(names: readonly string[]): string[] {
  const safe = names.map((n) => n.replace(/[^A-Za-z0-9_]/g, '_') || 'joint');
  const used = new Set(safe.filter((s, k) => s === names[k]));
  return safe.map((s, k) => {
    if (s === names[k]) return s;
    let out = s;
    for (let i = 2; used.has(out); i++) out = `${s}_${i}`;
    used.add(out);
    return out;
  });
}

/**
 * The BVH text of `clip` on `skeleton`.
 *
 * # Errors
 * Throws when the clip's sizes do not match the skeleton or its fps is not positive.
 */
export function bvhText(skeleton: ExportSkeleton, clip: ExportClip, options: BvhOptions = {}): string {
  const scale = options.unitsPerMetre ?? 1;
  const plan = planNodes(skeleton);
  const bones = skeleton.bones.length / 2;
  const frames = clip.roots.length / 3;
  if (frames < 1 || clip.rotations.length !== frames * bones * 4) throw new Error(`clip '${clip.name}': ${clip.rotations.length / 4} rotations for ${frames} frames of ${bones} bones`);
  if (!(clip.fps > 0)) throw new Error(`clip '${clip.name}': fps must be positive, got ${clip.fps}`);
  const rest = (j: number) => [0, 1, 2].map((c) => skeleton.rest[3 * j + c]!);
  const num = (v: number) => (Math.abs(v) < 5e-7 ? '0' : v.toFixed(6).replace(/\.?0+$/, ''));
  const names = bvhJointNames(plan.nodes.map((n) => n.name));
  const children = plan.nodes.map(() => [] as number[]);
  plan.nodes.forEach((n, k) => { if (n.parent >= 0) children[n.parent]!.push(k); });

  const lines: string[] = ['HIERARCHY'];
  const write = (k: number, indent: string) => {
    const n = plan.nodes[k]!;
    const at = rest(n.joint);
    const from = n.parent >= 0 ? rest(plan.nodes[n.parent]!.joint) : at;
    lines.push(`${indent}${n.parent < 0 ? 'ROOT' : 'JOINT'} ${names[k]}`, `${indent}{`);
    lines.push(`${indent}\tOFFSET ${[0, 1, 2].map((c) => num((at[c]! - from[c]!) * scale)).join(' ')}`);
    lines.push(`${indent}\tCHANNELS ${n.parent < 0 ? '6 Xposition Yposition Zposition' : '3'} Zrotation Xrotation Yrotation`);
    for (const c of children[k]!) write(c, `${indent}\t`);
    if (children[k]!.length === 0) {
      const b = n.bone;
      const [u, v] = [skeleton.bones[2 * b]!, skeleton.bones[2 * b + 1]!];
      const sign = v === n.joint ? 1 : -1;
      const d = [0, 1, 2].map((c) => (sign * (rest(v)[c]! - rest(u)[c]!) * scale) / 4);
      lines.push(`${indent}\tEnd Site`, `${indent}\t{`, `${indent}\t\tOFFSET ${d.map(num).join(' ')}`, `${indent}\t}`);
    }
    lines.push(`${indent}}`);
  };
  write(0, '');
  lines.push('MOTION', `Frames: ${frames}`, `Frame Time: ${num(1 / clip.fps)}`);
  // Channel values in the hierarchy's depth-first order.
  const order: number[] = [];
  const visit = (k: number) => { order.push(k); for (const c of children[k]!) visit(c); };
  visit(0);
  const deg = 180 / Math.PI;
  for (let f = 0; f < frames; f++) {
    const values: string[] = [0, 1, 2].map((c) => num(clip.roots[3 * f + c]! * scale));
    for (const k of order) {
      localRotation(plan.nodes[k]!, clip.rotations, f * bones * 4, _local);
      _e.setFromQuaternion(_q.fromArray(_local), 'ZXY');
      values.push(num(_e.z * deg), num(_e.x * deg), num(_e.y * deg));
    }
    lines.push(values.join(' '));
  }
  return `${lines.join('\n')}\n`;
}
