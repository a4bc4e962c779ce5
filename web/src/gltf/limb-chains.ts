// Per-joint default IK chain lengths of an imported skeleton (the panel's chain length 0 =
// "default"): a joint dragged in a limb turns the bones of that limb only, up to where it leaves
// the body. Walking up from the joint, a branch point counts as the limb's top when its other
// branches hold more joints than the limb (the torso an arm hangs from), not when they are
// smaller (the thumb beside RobotExpressive's hand). RobotExpressive's palm: 3 (forearm, upper
// arm, shoulder); its foot: 2 (shin, thigh). Joints outside limbs get 0 (every bone to the root).

import type { SkeletonDocument } from '../rig.js';
import { skeletonTree } from '../skeleton-tree.js';

/** The least limb length (bones) that makes a default; shorter ones turn every bone. */
const MIN_LIMB_BONES = 2;

/** The default chain of each joint with one (see the module comment), under root `root`. */
export function limbChains(skeleton: SkeletonDocument, root: string): Record<string, number> {
  const { parent, children, order } = skeletonTree(skeleton.bones, root);
  const size = new Map<string, number>();
  for (const j of [...order].reverse()) size.set(j, 1 + (children.get(j) ?? []).reduce((n, c) => n + size.get(c)!, 0));
  const out: Record<string, number> = {};
  for (const joint of order) {
    let chain = 0;
    for (let at = joint, up = parent.get(at); up !== undefined && up !== root; at = up, up = parent.get(at)) {
      // The others hanging from `up` (all but this limb), and what lies above it (the rest of the body).
      const others = size.get(up)! - 1 - size.get(at)!;
      if (others > size.get(at)!) break;
      chain++;
    }
    if (chain >= MIN_LIMB_BONES) out[joint] = chain;
  }
  return out;
}
