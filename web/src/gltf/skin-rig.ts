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
  const tree = nodeTree(root, jointSet);
  const size = extent([...tree.world.values()]);
  if (!(size > 0)) throw new SkinRigError('all its joints are at one place: the skeleton has no size');
  // Coincident nodes across chains (an IK control bone at an ankle) merge too, unless that
  // makes a cycle; then only zero-length bones and siblings at one place merge.
  const groups = groupNodes(tree, size * MERGE_FRACTION, true) ?? groupNodes(tree, size * MERGE_FRACTION, false)!;
  return assemble(tree, groups, skeletons.size, identify, size * MERGE_FRACTION);
}

/** The joint nodes and the tips of their chains, parents first, with their world rest positions. */
interface NodeTree {
  /** Depth-first from the scene root: parents before children, siblings in file order. */
  order: Object3D[];
  /** Nodes that are no skin joint but the bare end of a chain (FBX2glTF's and Blender's `…_end`). */
  tips: Set<Object3D>;
  /** Nearest ancestor in `order`. */
  parent: Map<Object3D, Object3D | null>;
  depth: Map<Object3D, number>;
  world: Map<Object3D, [number, number, number]>;
}

function nodeTree(root: Object3D, joints: Set<Object3D>): NodeTree {
  const tips = new Set<Object3D>();
  for (const j of joints) {
    let leaf = true;
    j.traverse((o) => { if (o !== j && joints.has(o)) leaf = false; });
    if (!leaf) continue;
    // A chain's end has no joint of its own: a bare child node (no mesh below it) marks its tip.
    for (const c of j.children) {
      let bare = true;
      c.traverse((o) => { if ((o as { isMesh?: boolean }).isMesh) bare = false; });
      if (bare && c.children.length === 0) tips.add(c);
    }
  }
  const order: Object3D[] = [];
  root.traverse((o) => { if (joints.has(o) || tips.has(o)) order.push(o); });
  const member = new Set(order);
  const parent = new Map<Object3D, Object3D | null>();
  const depth = new Map<Object3D, number>();
  const world = new Map<Object3D, [number, number, number]>();
  for (const n of order) {
    let p = n.parent;
    while (p && !member.has(p)) p = p.parent;
    parent.set(n, p);
    depth.set(n, p ? depth.get(p)! + 1 : 0);
    world.set(n, n.getWorldPosition(_a).toArray() as [number, number, number]);
  }
  return { order, tips, parent, depth, world };
}

/** Nodes at one place grouped, and each group's parent group; null when a cycle would form. */
function groupNodes(tree: NodeTree, mergeDistance: number, anyCoincident: boolean): { members: Object3D[]; parent: number }[] | null {
  const groups: { members: Object3D[]; parent: number }[] = [];
  const groupOf = new Map<Object3D, number>();
  const cells = new Map<string, number[]>();
  const cell = (p: readonly number[], d: readonly number[] = [0, 0, 0]) => p.map((v, k) => Math.floor(v / (2 * mergeDistance)) + d[k]!).join(',');
  const near: number[][] = [];
  for (let dx = -1; dx <= 1; dx++) for (let dy = -1; dy <= 1; dy++) for (let dz = -1; dz <= 1; dz++) near.push([dx, dy, dz]);
  for (const n of tree.order) {
    const p = tree.world.get(n)!;
    const parent = tree.parent.get(n) ?? null;
    let found = -1;
    for (const d of near) {
      for (const g of cells.get(cell(p, d)) ?? []) {
        const first = groups[g]!.members[0]!;
        if (found < 0 && distance(p, tree.world.get(first)!) <= mergeDistance
          && (anyCoincident || groups[g]!.members.some((m) => m === parent || (tree.parent.get(m) ?? null) === parent))) found = g;
      }
    }
    if (found < 0) {
      found = groups.length;
      groups.push({ members: [], parent: -1 });
      const key = cell(p);
      cells.set(key, [...(cells.get(key) ?? []), found]);
    }
    groups[found]!.members.push(n);
    groupOf.set(n, found);
  }
  // A group hangs from the parent of its deepest member whose parent lies outside the group
  // (the ankle's chain, not the control bone's root).
  for (const [g, group] of groups.entries()) {
    let best: Object3D | null = null;
    for (const m of group.members) {
      const p = tree.parent.get(m);
      if (p && groupOf.get(p) !== g && (!best || tree.depth.get(m)! > tree.depth.get(best)!)) best = m;
    }
    group.parent = best ? groupOf.get(tree.parent.get(best)!)! : -1;
  }
  for (let g = 0; g < groups.length; g++) {
    let at = g;
    for (let steps = 0; at >= 0; steps++) {
      if (steps > groups.length) return null;
      at = groups[at]!.parent;
    }
  }
  return groups;
}

/** The Skeg skeleton document and the per-joint node lists from the groups. */
function assemble(tree: NodeTree, groups: { members: Object3D[]; parent: number }[], skins: number, identify: (o: Object3D) => NodeIdentity, mergeDistance: number): SkinRig {
  const notes: string[] = [];
  const usedNames = new Set<string>();
  const joints: SkinJoint[] = groups.map((g, k) => {
    // Named after its first skin joint (a tip only when it holds no joint).
    const named = g.members.find((m) => !tree.tips.has(m)) ?? g.members[0]!;
    const identities = g.members.map(identify);
    const joint: SkinJoint = { name: uniqueName(identify(named), k, usedNames), nodes: g.members, identities };
    if (g.members.length > 1) notes.push(`nodes ${identities.map((i) => `'${label(i)}'`).join(', ')} are at one place and move as joint '${joint.name}'`);
    return joint;
  });
  const tips = groups.filter((g) => g.members.every((m) => tree.tips.has(m))).length;
  if (tips > 0) notes.push(`${tips} chain ends without a joint of their own (such as '${joints[groups.findIndex((g) => g.members.every((m) => tree.tips.has(m)))]!.name}') became joints, so they can be dragged`);
  const bones: [number, number][] = [];
  for (const [g, group] of groups.entries()) if (group.parent >= 0) bones.push([group.parent, g]);
  const roots = groups.flatMap((g, k) => (g.parent < 0 ? [k] : []));
  // Several trees (skins whose joints share no ancestor): hang the others on the largest one's root.
  let main = roots[0]!;
  if (roots.length > 1) {
    const rootOf = (g: number): number => (groups[g]!.parent < 0 ? g : rootOf(groups[g]!.parent));
    const count = new Map<number, number>();
    for (let g = 0; g < groups.length; g++) count.set(rootOf(g), (count.get(rootOf(g)) ?? 0) + 1);
    main = roots.reduce((a, b) => (count.get(b)! > count.get(a)! ? b : a));
    for (const r of roots) {
      if (r === main) continue;
      // Roots at one place were grouped already; another root is at least mergeDistance away.
      bones.push([main, r]);
      notes.push(`the joint tree of '${joints[r]!.name}' was joined to '${joints[main]!.name}' by a bone`);
    }
  }
  void mergeDistance;
  const skeleton: SkeletonDocument = {
    joints: joints.map((j): JointDocument => ({ name: j.name, position: tree.world.get(j.nodes[0]!)! })),
    bones: bones.map(([p, c]) => [joints[p]!.name, joints[c]!.name] as const),
    root: joints[main]!.name,
  };
  return { skeleton, joints, skins, notes };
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
