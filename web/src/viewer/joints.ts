// Joints of a character's current pose read into three.js vectors, without allocating: shared
// by the frame (head, shadow, rails), the camera and pointer posing.

import type { Vector3 } from 'three';
import type { Character } from '../character.js';

/** The joint the camera frames and the rails run past: the gait's head, else the first joint. */
export function headJoint(character: Character): number {
  return character.gait ? character.gait.joints()[2] : 0;
}

/** Joint `j`'s position (model space, metres) into `out`. */
export function jointPosition(character: Character, j: number, out: Vector3): Vector3 {
  const p = character.rig.positions();
  return out.set(p[3 * j]!, p[3 * j + 1]!, p[3 * j + 2]!);
}

/** The largest side of the joints' bounding box (metres). */
export function jointExtent(p: Float32Array): number {
  let size = 0;
  for (let k = 0; k < 3; k++) {
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = k; i < p.length; i += 3) {
      lo = Math.min(lo, p[i]!);
      hi = Math.max(hi, p[i]!);
    }
    size = Math.max(size, hi - lo);
  }
  return size;
}
