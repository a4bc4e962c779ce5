// Getting the current result out: the metaball body as glTF binary (three.js GLTFExporter, from
// a copy of the drawn mesh), the skeleton in its current pose as the project's skeleton file,
// and the whole character file re-based on that pose (README, "Record, export, import").

import { BufferAttribute, BufferGeometry, Mesh, MeshStandardMaterial, Quaternion, Vector3 } from 'three';
import { GLTFExporter } from 'three/addons/exporters/GLTFExporter.js';
import type { CharacterDocument } from '../character.js';
import type { JointDocument, SkeletonDocument } from '../rig.js';

/** What a body export reads (the library's `Body` fits): views valid for the last polygonise. */
export interface MeshSource {
  positions(): Float32Array;
  normals(): Float32Array;
  colors(): Float32Array;
  indices(): Uint32Array;
  readonly vertexCount: number;
  readonly triangleCount: number;
}

/** What a pose export reads (the library's `Rig` fits). */
export interface PoseSource {
  readonly jointNames: readonly string[];
  readonly root: string;
  positions(): Float32Array;
  boneRotations(): Float32Array;
}

/**
 * The pose stored beside a skeleton file's joints (an extra top-level field, which skeleton
 * readers ignore): bone rotations x, y, z, w per bone in `bones` order, model space, relative
 * to the rest pose of the character it was taken from. It keeps the twist of each bone, which
 * joint positions alone cannot; `import.ts` uses it when the file is a pose of the current
 * character.
 */
export interface PoseRecord {
  rotations: number[];
}

/** A skeleton document as exported: joint positions are the current pose. */
export interface PosedSkeletonDocument extends SkeletonDocument {
  pose?: PoseRecord;
}

const _q = new Quaternion();
const _v = new Vector3();

/** Micrometre / 1e-7 rounding keeps files readable; far below the 1e-5 m round-trip tolerance. */
const round = (x: number, digits: number) => Number(x.toFixed(digits));

/**
 * A three.js mesh over a copy of the body's drawn range (the first `vertexCount` vertices and
 * `triangleCount` triangles), with its vertex colours; the caller disposes its geometry and
 * material.
 * @throws Error when the body has no triangles
 */
export function bodyMesh(body: MeshSource, name = 'body'): Mesh {
  const v = body.vertexCount;
  const t = body.triangleCount;
  if (t === 0 || v === 0) throw new Error('the body has no triangles to export (is it shown, and does the character have one?)');
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(body.positions().slice(0, 3 * v), 3));
  geometry.setAttribute('normal', new BufferAttribute(body.normals().slice(0, 3 * v), 3));
  geometry.setAttribute('color', new BufferAttribute(body.colors().slice(0, 3 * v), 3));
  geometry.setIndex(new BufferAttribute(body.indices().slice(0, 3 * t), 1));
  const mesh = new Mesh(geometry, new MeshStandardMaterial({ vertexColors: true, roughness: 0.42, metalness: 0 }));
  mesh.name = name;
  return mesh;
}

/**
 * The body as a glTF 2.0 binary (.glb): one mesh, positions, normals, linear vertex colours
 * (COLOR_0), 32-bit indices; metres, y up (glTF's own conventions).
 * @throws Error when the body has no triangles
 */
export async function exportBodyGlb(body: MeshSource, name = 'body'): Promise<ArrayBuffer> {
  const mesh = bodyMesh(body, name);
  try {
    const result = await new GLTFExporter().parseAsync(mesh, { binary: true });
    if (!(result instanceof ArrayBuffer)) throw new Error('GLTFExporter did not return binary glTF');
    return result;
  } finally {
    mesh.geometry.dispose();
    (mesh.material as MeshStandardMaterial).dispose();
  }
}

/**
 * The skeleton of `doc` with joint positions set to the current pose of `rig` (same names,
 * order, bones and limits; `root` = the rig's current root), plus the pose's bone rotations.
 */
export function posedSkeleton(rig: PoseSource, doc: SkeletonDocument): PosedSkeletonDocument {
  const p = rig.positions();
  const byName = new Map(doc.joints.map((j) => [j.name, j]));
  const joints: JointDocument[] = rig.jointNames.map((name, i) => {
    const limit = byName.get(name)?.limit;
    const position: [number, number, number] = [round(p[3 * i]!, 6), round(p[3 * i + 1]!, 6), round(p[3 * i + 2]!, 6)];
    return limit ? { name, position, limit: { ...limit } } : { name, position };
  });
  const out: PosedSkeletonDocument = { joints, bones: doc.bones.map(([a, b]) => [a, b] as const), root: rig.root };
  if (doc.name !== undefined) out.name = doc.name;
  out.pose = { rotations: Array.from(rig.boneRotations(), (x) => round(x, 7)) };
  return out;
}

/**
 * The character file re-based on the current pose: its skeleton's rest pose is the current
 * pose, and every source bound to a bone is carried rigidly with that bone, so the file loads
 * showing the body as it is now. Unbound sources, groups and the gait are kept as they are.
 */
export function posedCharacter(rig: PoseSource, doc: CharacterDocument): CharacterDocument {
  const { pose: _pose, ...skeleton } = posedSkeleton(rig, doc.skeleton);
  const p = rig.positions();
  const q = rig.boneRotations();
  const index = new Map(rig.jointNames.map((n, i) => [n, i]));
  const rest = new Map(doc.skeleton.joints.map((j) => [j.name, j.position]));
  const boneOf = new Map<string, number>();
  doc.skeleton.bones.forEach(([a, b], i) => {
    boneOf.set(`${a}\u0000${b}`, i);
    boneOf.set(`${b}\u0000${a}`, i);
  });
  const carry = (point: readonly number[] | undefined, anchor: string, bone: number): [number, number, number] | undefined => {
    if (!point) return undefined;
    const r = rest.get(anchor)!;
    const j = index.get(anchor)!;
    _q.set(q[4 * bone]!, q[4 * bone + 1]!, q[4 * bone + 2]!, q[4 * bone + 3]!);
    _v.set(point[0]! - r[0], point[1]! - r[1], point[2]! - r[2]).applyQuaternion(_q);
    return [round(p[3 * j]! + _v.x, 6), round(p[3 * j + 1]! + _v.y, 6), round(p[3 * j + 2]! + _v.z, 6)];
  };
  const sources = doc.body.sources.map((s) => {
    const bone = s.bone ? boneOf.get(`${s.bone[0]}\u0000${s.bone[1]}`) : undefined;
    if (!s.bone || bone === undefined) return { ...s };
    const anchor = s.bone[0];
    const moved = { ...s };
    if (s.center) moved.center = carry(s.center, anchor, bone);
    if (s.from) moved.from = carry(s.from, anchor, bone);
    if (s.to) moved.to = carry(s.to, anchor, bone);
    return moved;
  });
  return { ...doc, skeleton, body: { ...doc.body, sources } };
}

const FLAT_ARRAY = /\[\s*((?:-?[\d.eE+-]+|"[^"\n]*")(?:\s*,\s*(?:-?[\d.eE+-]+|"[^"\n]*"))*)\s*\]/g;

const TOKEN = /-?[\d.eE+-]+|"[^"\n]*"/g;

/** JSON text as the app saves it: two-space indent, arrays of numbers or names on one line. */
export function toJsonText(doc: unknown): string {
  return `${JSON.stringify(doc, null, 2).replace(FLAT_ARRAY, (_m, inner: string) => `[${inner.match(TOKEN)!.join(', ')}]`)}\n`;
}
