// How far a drag's IK chain reaches: the `k` bones up from a joint towards the root, their top
// joint and total length (bones are rigid, so today's positions give their lengths). A drag on
// a character's default chain (an imported limb's bones) grows the chain when its target lies
// beyond that reach, so a T-posed arm dragged straight up bends the shoulder and spine too.

import type { Character } from '../character.js';
import { skeletonTree } from '../skeleton-tree.js';

/** The tree of `c`'s bones hung from its root: each joint's parent. */
function parents(c: Character): Map<number, number> {
  const b = c.rig.bones();
  const pairs: [number, number][] = [];
  for (let i = 0; i + 1 < b.length; i += 2) pairs.push([b[i]!, b[i + 1]!]);
  return skeletonTree(pairs, c.rig.jointIndex(c.rig.root)).parent;
}

/** The top joint and reach (metres) of the `k` bones up from joint `j` (k 0 or past the root: up to the root). */
export function chainReach(c: Character, j: number, k: number, parent = parents(c)): { top: number; reach: number; bones: number } {
  const p = c.rig.positions();
  let joint = j;
  let reach = 0;
  let bones = 0;
  for (let up = parent.get(joint); up !== undefined && (k === 0 || bones < k); up = parent.get(joint)) {
    reach += Math.hypot(p[3 * joint]! - p[3 * up]!, p[3 * joint + 1]! - p[3 * up + 1]!, p[3 * joint + 2]! - p[3 * up + 2]!);
    joint = up;
    bones++;
  }
  return { top: joint, reach, bones };
}

/**
 * The chain length (bones, 0 = up to the root) a drag of joint `j` on `chain` bones needs to
 * reach `target`: `chain` when it does, else the shortest longer chain whose top is within
 * its reach of the target, else 0 (the whole way to the root).
 */
export function chainFor(c: Character, j: number, chain: number, target: { x: number; y: number; z: number }): number {
  if (chain === 0) return 0;
  const p = c.rig.positions();
  const parent = parents(c); // once per call, not once per chain length tried
  for (let k = chain; ; k++) {
    const { top, reach, bones } = chainReach(c, j, k, parent);
    if (bones < k) return 0; // the root came first
    if (Math.hypot(target.x - p[3 * top]!, target.y - p[3 * top + 1]!, target.z - p[3 * top + 2]!) <= reach) return k;
  }
}
