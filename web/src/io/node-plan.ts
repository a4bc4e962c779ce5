// The node hierarchy of a Skeg skeleton for formats whose nodes turn all their children at once
// (glTF, BVH). Skeg turns each bone on its own; so every joint is a node at the joint, named after
// it, turning with its primary bone (the one towards the child with the most joints below it; a
// leaf turns with the bone arriving at it), and each other bone leaving a joint gets a branch node
// `joint>child` at that joint, which turns by the difference. Every joint is then exactly where
// Skeg put it with rotations only, plus the root's translation.

/** A skeleton as Skeg's rig reports it (document order, model space, metres). */
export interface ExportSkeleton {
  /** Joint names, document order. */
  joints: readonly string[];
  /** Rest positions, x, y, z per joint. */
  rest: ArrayLike<number>;
  /** Bones as joint index pairs, document order (`rig.bones()`). */
  bones: ArrayLike<number>;
  /** The joint the node hierarchy starts from (it carries the translation track). */
  root: number;
}

/** A clip sampled at `fps`: per frame, every bone's rest-relative rotation and the root's position. */
export interface ExportClip {
  name: string;
  fps: number;
  /** frames × bones × (x, y, z, w), as `rig.boneRotations()` gives them. */
  rotations: Float32Array;
  /** frames × (x, y, z): the root joint's position. */
  roots: Float32Array;
}

/** How the skeleton became nodes: for tests and other writers (BVH). */
export interface NodePlan {
  /** Nodes in parent-first order. */
  nodes: PlannedNode[];
  /** Per document bone: the index in `nodes` of the node that turns with it. */
  boneNode: Int32Array;
}

/** One node of the plan. */
export interface PlannedNode {
  name: string;
  /** Index in `nodes` of the parent, -1 for the root. */
  parent: number;
  /** The joint it stands at. */
  joint: number;
  /** The document bone whose rotation it takes in the world. */
  bone: number;
  /** The document bone its parent turns with (-1: none, the root). */
  parentBone: number;
}

/**
 * Plans the node hierarchy of `skeleton` from its root (see the module comment).
 *
 * # Errors
 * Throws when the bones do not form one tree over the joints (a Skeg rig's always do).
 */
export function planNodes(skeleton: ExportSkeleton): NodePlan {
  const n = skeleton.joints.length;
  const adjacent: { bone: number; other: number }[][] = Array.from({ length: n }, () => []);
  for (let b = 0; 2 * b < skeleton.bones.length; b++) {
    const [u, v] = [skeleton.bones[2 * b]!, skeleton.bones[2 * b + 1]!];
    adjacent[u]!.push({ bone: b, other: v });
    adjacent[v]!.push({ bone: b, other: u });
  }
  // Tree from the root: arriving bone and children of each joint, parents first.
  const arrive = new Int32Array(n).fill(-2);
  const order: number[] = [skeleton.root];
  arrive[skeleton.root] = -1;
  const children: { bone: number; joint: number }[][] = Array.from({ length: n }, () => []);
  for (let k = 0; k < order.length; k++) {
    const u = order[k]!;
    for (const { bone, other } of adjacent[u]!) {
      if (arrive[other] !== -2) continue;
      arrive[other] = bone;
      children[u]!.push({ bone, joint: other });
      order.push(other);
    }
  }
  if (order.length !== n) throw new Error(`the bones do not reach every joint from '${skeleton.joints[skeleton.root]}'`);
  const below = new Int32Array(n).fill(1);
  for (let k = n - 1; k > 0; k--) {
    const v = order[k]!;
    const b = arrive[v]!;
    below[skeleton.bones[2 * b]! === v ? skeleton.bones[2 * b + 1]! : skeleton.bones[2 * b]!] += below[v]!;
  }
  const primary = new Int32Array(n).fill(-1);
  for (let u = 0; u < n; u++) {
    let best = -1;
    for (const c of children[u]!) if (best < 0 || below[c.joint]! > below[children[u]![best]!.joint]!) best = children[u]!.indexOf(c);
    primary[u] = best < 0 ? arrive[u]! : children[u]![best]!.bone;
  }
  const nodes: PlannedNode[] = [];
  const boneNode = new Int32Array(skeleton.bones.length / 2).fill(-1);
  const jointNode = new Int32Array(n).fill(-1);
  for (const u of order) {
    const b = arrive[u]!;
    let parent = -1;
    let parentBone = -1;
    if (b >= 0) {
      parent = boneNode[b]!;
      parentBone = b;
    }
    jointNode[u] = nodes.length;
    nodes.push({ name: skeleton.joints[u]!, parent, joint: u, bone: primary[u]!, parentBone });
    for (const c of children[u]!) {
      if (c.bone === primary[u]) {
        boneNode[c.bone] = jointNode[u]!;
      } else {
        boneNode[c.bone] = nodes.length;
        nodes.push({ name: `${skeleton.joints[u]}>${skeleton.joints[c.joint]}`, parent: jointNode[u]!, joint: u, bone: c.bone, parentBone: primary[u]! });
      }
    }
  }
  return { nodes, boneNode };
}


/**
 * The local rotation of `node` in one frame: (its parent's world rotation)⁻¹ · (its own), from
 * `rotations` (x, y, z, w per bone, the frame's bones starting at `base`), into `out` (x, y, z, w).
 */
export function localRotation(node: PlannedNode, rotations: ArrayLike<number>, base: number, out: Float32Array): void {
  const b = base + 4 * node.bone;
  const [bx, by, bz, bw] = [rotations[b]!, rotations[b + 1]!, rotations[b + 2]!, rotations[b + 3]!];
  if (node.parentBone < 0) {
    out[0] = bx;
    out[1] = by;
    out[2] = bz;
    out[3] = bw;
  } else {
    const a = base + 4 * node.parentBone;
    // The conjugate of the parent's (unit) rotation, times this one.
    const [ax, ay, az, aw] = [-rotations[a]!, -rotations[a + 1]!, -rotations[a + 2]!, rotations[a + 3]!];
    out[0] = aw * bx + ax * bw + ay * bz - az * by;
    out[1] = aw * by - ax * bz + ay * bw + az * bx;
    out[2] = aw * bz + ax * by - ay * bx + az * bw;
    out[3] = aw * bw - ax * bx - ay * by - az * bz;
  }
  const len = Math.hypot(out[0]!, out[1]!, out[2]!, out[3]!);
  for (let c = 0; c < 4; c++) out[c] = out[c]! / len;
}
