// A rigged glTF's skins as one Skeg skeleton: the joint nodes' world rest positions become
// joints (scene metres, whatever scales and rotations their ancestors carry), the nearest joint
// ancestor of each joint node becomes its bone's parent, the file's node names are kept. A joint
// node at its parent's place (a zero-length bone, e.g. an exporter's extra root) is merged into
// that parent: one Skeg joint then drives several nodes. Every joint keeps the list of nodes it
// stands for, so a solved pose can be written back into the file's node hierarchy.

import { Vector3, type Object3D } from 'three';
import type { JointDocument, SkeletonDocument } from '../rig.js';

/** What a glTF file's node is called in the file, and its index there (from GLTFLoader's associations). */
export interface NodeIdentity {
  /** The node's `name` in the file (three.js sanitises names: `Foot.L` becomes `FootL`); may be empty. */
  name: string;
  /** Index in the file's `nodes`, or -1 when not known. */
  index: number;
}

/** One joint of the imported rig and the file's nodes it stands for. */
export interface SkinJoint {
  /** The Skeg joint name: the file's node name, made unique, or `joint<index>` for an unnamed node. */
  name: string;
  /** The joint node, then any nodes merged into it (zero-length children), in depth order. */
  nodes: Object3D[];
  /** The file's identities of `nodes`, in the same order. */
  identities: NodeIdentity[];
}

/** A skinned glTF's joints as a Skeg rig description. */
export interface SkinRig {
  /** The Skeg skeleton document (model space = the glTF scene's world space, metres, y up). */
  skeleton: SkeletonDocument;
  /** Per Skeg joint, in the document's joint order. */
  joints: SkinJoint[];
  /** How many skins (three.js Skeletons) were read; their joints are unioned into one rig. */
  skins: number;
  /** Things a user may want to know (merged nodes, joined roots), one sentence each. */
  notes: string[];
}

/** A glTF that cannot become a Skeg rig; the message says why. */
export class SkinRigError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'SkinRigError';
  }
}

/** Joints closer than this fraction of the rig's size to their parent are merged into it. */
export const MERGE_FRACTION = 1e-4;

const _a = new Vector3();
const _b = new Vector3();

/**
 * Builds the Skeg rig of every skinned mesh under `root` (a GLTFLoader `gltf.scene`).
 *
 * `identify` gives a node's name and index in the file (see `gltfIdentities`); by default the
 * three.js name is used and the index is unknown.
 *
 * # Errors
 * `SkinRigError` when `root` holds no skinned mesh, or when its joints span no distance (a
 * single joint, or every joint at one place).
 */
export function rigFromSkins(root: Object3D, identify: (o: Object3D) => NodeIdentity = (o) => ({ name: o.name, index: -1 })): SkinRig {
  const jointSet = new Set<Object3D>();
  const skeletons = new Set<unknown>();
  root.traverse((o) => {
    const mesh = o as Object3D & { isSkinnedMesh?: boolean; skeleton?: { bones: Object3D[] } };
    if (!mesh.isSkinnedMesh || !mesh.skeleton) return;
    skeletons.add(mesh.skeleton);
    for (const bone of mesh.skeleton.bones) if (bone) jointSet.add(bone);
  });
  if (jointSet.size === 0) throw new SkinRigError('it has no skinned mesh (no glTF skin): there is no skeleton to pose');
  if (jointSet.size < 2) throw new SkinRigError('its skin has a single joint: a skeleton needs at least two');

  root.updateMatrixWorld(true);
  // Depth-first from the scene root: parents before children, siblings in file order.
  const order: Object3D[] = [];
  root.traverse((o) => {
    if (jointSet.has(o)) order.push(o);
  });
  const parentJoint = new Map<Object3D, Object3D | null>();
  for (const j of order) {
    let p = j.parent;
    while (p && !jointSet.has(p)) p = p.parent;
    parentJoint.set(j, p);
  }
  const world = new Map<Object3D, [number, number, number]>();
  for (const j of order) world.set(j, j.getWorldPosition(_a).toArray() as [number, number, number]);

  const size = extent([...world.values()]);
  if (!(size > 0)) throw new SkinRigError('all its joints are at one place: the skeleton has no size');
  const mergeDistance = size * MERGE_FRACTION;
  const notes: string[] = [];

  // Each joint node maps to the Skeg joint it belongs to (itself, or the parent it merged into).
  const owner = new Map<Object3D, SkinJoint>();
  const joints: SkinJoint[] = [];
  const bones: [SkinJoint, SkinJoint][] = [];
  const roots: SkinJoint[] = [];
  const usedNames = new Set<string>();
  for (const node of order) {
    const parent = parentJoint.get(node) ?? null;
    const parentOwner = parent ? owner.get(parent)! : null;
    const id = identify(node);
    if (parentOwner && distance(world.get(node)!, world.get(parentOwner.nodes[0]!)!) <= mergeDistance) {
      parentOwner.nodes.push(node);
      parentOwner.identities.push(id);
      owner.set(node, parentOwner);
      notes.push(`joint node '${label(id)}' sits at its parent '${parentOwner.name}' and was merged into it`);
      continue;
    }
    const joint: SkinJoint = { name: uniqueName(id, joints.length, usedNames), nodes: [node], identities: [id] };
    joints.push(joint);
    owner.set(node, joint);
    if (parentOwner) bones.push([parentOwner, joint]);
    else roots.push(joint);
  }

  // Several trees (skins whose joints share no ancestor): hang the others on the largest one's root.
  let main = roots[0]!;
  if (roots.length > 1) {
    const count = new Map<SkinJoint, number>(roots.map((r) => [r, 0]));
    const rootOf = new Map<SkinJoint, SkinJoint>(roots.map((r) => [r, r]));
    for (const [p, c] of bones) rootOf.set(c, rootOf.get(p)!);
    for (const j of joints) count.set(rootOf.get(j)!, count.get(rootOf.get(j)!)! + 1);
    main = roots.reduce((a, b) => (count.get(b)! > count.get(a)! ? b : a));
    for (const r of roots) {
      if (r === main) continue;
      if (distance(world.get(r.nodes[0]!)!, world.get(main.nodes[0]!)!) <= mergeDistance) {
        // Two roots at one place: one joint drives both trees.
        main.nodes.push(...r.nodes);
        main.identities.push(...r.identities);
        for (const bone of bones) if (bone[0] === r) bone[0] = main;
        joints.splice(joints.indexOf(r), 1);
        notes.push(`the joint tree of '${r.name}' starts where '${main.name}' is and was merged into it`);
      } else {
        bones.push([main, r]);
        notes.push(`the joint tree of '${r.name}' was joined to '${main.name}' by a bone`);
      }
    }
  }

  const doc: JointDocument[] = joints.map((j) => ({ name: j.name, position: world.get(j.nodes[0]!)! }));
  const skeleton: SkeletonDocument = {
    joints: doc,
    bones: bones.map(([p, c]) => [p.name, c.name] as const),
    root: main.name,
  };
  return { skeleton, joints, skins: skeletons.size, notes };
}

/**
 * The file identity of every node GLTFLoader made, from `gltf.parser` (its `associations` and
 * `json.nodes`): the name as written in the file, which three.js would have sanitised.
 */
export function gltfIdentities(parser: { associations: Map<unknown, { nodes?: number } | undefined>; json: { nodes?: { name?: string }[] } }): (o: Object3D) => NodeIdentity {
  return (o) => {
    const index = parser.associations.get(o)?.nodes;
    if (index === undefined) return { name: o.name, index: -1 };
    return { name: parser.json.nodes?.[index]?.name ?? '', index };
  };
}

function label(id: NodeIdentity): string {
  return id.name || `node ${id.index}`;
}

function uniqueName(id: NodeIdentity, ordinal: number, used: Set<string>): string {
  const base = id.name.trim() !== '' ? id.name : `joint${id.index >= 0 ? id.index : ordinal}`;
  let name = base;
  for (let k = 2; used.has(name); k++) name = `${base}_${k}`;
  used.add(name);
  return name;
}

function distance(a: readonly number[], b: readonly number[]): number {
  return _a.fromArray(a).distanceTo(_b.fromArray(b));
}

function extent(points: readonly (readonly number[])[]): number {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (const p of points) {
    for (let k = 0; k < 3; k++) {
      lo[k] = Math.min(lo[k]!, p[k]!);
      hi[k] = Math.max(hi[k]!, p[k]!);
    }
  }
  return Math.hypot(hi[0]! - lo[0]!, hi[1]! - lo[1]!, hi[2]! - lo[2]!);
}
