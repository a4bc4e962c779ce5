// A skeleton's bones (joint pairs, undirected) as a tree hung from a root: each joint's parent
// and children, and the joints in breadth-first order. Skeg's IK can make any joint the root, so
// a skeleton's parents depend on which joint that is. Shared by the builder (build/document.ts),
// an import's default limb chains (gltf/limb-chains.ts) and the foot lock's legs
// (viewer/foot-lock.ts); joints are names or indices alike. Imports nothing.

export interface SkeletonTree<J> {
  /** Each joint reached from the root, but the root, mapped to its parent. */
  readonly parent: Map<J, J>;
  /** Each joint's children, in bone order (a joint with none: absent). */
  readonly children: Map<J, J[]>;
  /** The joints reached from the root, root first, each after its parent (breadth first). */
  readonly order: J[];
}

/** The tree of `bones` hung from `root` (joints no bone connects to it are left out). */
export function skeletonTree<J>(bones: Iterable<readonly [J, J]>, root: J): SkeletonTree<J> {
  const neighbours = new Map<J, J[]>();
  const link = (a: J, b: J) => {
    const list = neighbours.get(a);
    if (list) list.push(b);
    else neighbours.set(a, [b]);
  };
  for (const [a, b] of bones) {
    link(a, b);
    link(b, a);
  }
  const parent = new Map<J, J>();
  const children = new Map<J, J[]>();
  const order = [root];
  for (let i = 0; i < order.length; i++) {
    const j = order[i]!;
    for (const c of neighbours.get(j) ?? []) {
      if (c === root || parent.has(c)) continue;
      parent.set(c, j);
      const list = children.get(j);
      if (list) list.push(c);
      else children.set(j, [c]);
      order.push(c);
    }
  }
  return { parent, children, order };
}

/** A bone buffer of joint index pairs (`Rig.bones()`) as pairs. */
export function bonePairs(bones: ArrayLike<number>): [number, number][] {
  return Array.from({ length: bones.length >> 1 }, (_, b) => [bones[2 * b]!, bones[2 * b + 1]!]);
}
