// Foot locking while an imported file's clip plays ("feet locked while playing"): a foot that
// is down holds where its contact began. Clips made for game engines walk on the spot, so a
// foot on the floor slides back under the body; locked, the character moves instead (the root
// follows the foot down the longest: the clip's root motion, horizontal), and each foot down is
// then held exactly by IK on its leg (goals on the feet after the clip's pose is read back;
// chain = the leg's bones), so what is left of the slide is only what the leg cannot reach.
//
// Contact = the foot low and slow: within 10 % of its height range over the clip above its lowest
// point there (sampled when the clip starts), and not moving forwards in the clip's own frame
// faster than a quarter of a leg length per second (a foot down on a clip made on the spot moves
// backwards under the body, one swinging moves forwards; on a clip that travels, a foot down
// stands still).

import type { Rig } from '../rig.js';
import { bonePairs, skeletonTree } from '../skeleton-tree.js';

type V3 = [number, number, number];

/** One foot: its joint, how many bones up its leg IK may turn, and its band of contact heights. */
export interface LockedFoot {
  joint: string;
  chain: number;
  /** Height (model space, metres) below which the foot counts as down. */
  contactHeight: number;
  /** Forward speed in the clip's frame (metres per second) above which the foot counts as swinging. */
  swingSpeed: number;
}

/** Share of a foot's height range over the clip, above its lowest point, that counts as down. */
export const CONTACT_SHARE = 0.1;
/** Forward speed in the clip's frame, in leg lengths per second, above which a foot is swinging. */
export const SWING_LEGS_PER_SECOND = 0.25;

/**
 * The chain of a foot's leg: the bones from `foot` up to the first joint that branches (the
 * pelvis the legs hang from), under root `root`. RobotExpressive's `Foot.L`: 2 (shin, thigh).
 */
export function legChain(rig: Rig, foot: string, root: string): number {
  const r = rig.jointIndex(root);
  const { parent, children } = skeletonTree(bonePairs(rig.bones()), r);
  let chain = 0;
  for (let j = rig.jointIndex(foot), up = parent.get(j); up !== undefined && up !== r && children.get(up)!.length <= 1; j = up, up = parent.get(j)) chain++;
  return Math.max(1, chain);
}

export class FootLock {
  /** The root motion added so far (model space, metres): the clip's root is placed this far off. */
  readonly offset: V3 = [0, 0, 0];
  private readonly locks: (V3 | null)[];
  private readonly goals: number[] = [];
  /** Per foot: the frame its contact began. */
  private readonly since: number[];
  private frame = 0;

  /** Per foot: where it was in the clip's own frame last frame (x, z), and whether that is known. */
  private readonly last: Float64Array;
  private known = false;
  private readonly down: boolean[];

  /** `front`: the character's front (model space, unit, horizontal). */
  constructor(readonly feet: readonly LockedFoot[], readonly front: readonly [number, number, number]) {
    this.locks = feet.map(() => null);
    this.since = feet.map(() => 0);
    this.last = new Float64Array(2 * feet.length);
    this.down = feet.map(() => false);
  }

  /** Forgets the contacts and the root motion (a clip starts again). */
  reset(): void {
    this.offset.fill(0);
    this.locks.fill(null);
    this.known = false;
  }

  /** Which feet were down in the last `apply` (by index in `feet`). */
  contacts(): readonly boolean[] {
    return this.down;
  }

  /**
   * Finds the feet that are down (low and slow, see the module comment) in the clip's pose on
   * `rig`, before any root motion this frame, `dt` seconds after the last (`apply` calls it; call
   * it alone to watch contacts without locking).
   */
  observe(rig: Rig, dt: number): void {
    this.feet.forEach((f, i) => {
      const p = rig.jointPosition(f.joint);
      const [x, z] = [p[0] - this.offset[0], p[2] - this.offset[2]];
      const forward = this.known && dt > 0 ? ((x - this.last[2 * i]!) * this.front[0] + (z - this.last[2 * i + 1]!) * this.front[2]) / dt : 0;
      this.down[i] = p[1] <= f.contactHeight && forward <= f.swingSpeed;
      this.last[2 * i] = x;
      this.last[2 * i + 1] = z;
    });
    this.known = true;
  }

  /**
   * After the clip's pose is on `rig` (its root placed at the clip's root + `offset`), `dt` seconds
 * after the last frame: moves the
   * body with the feet that stay down, then holds each of them where its contact began by IK on
   * its leg. The rig's goals are its own again afterwards (none is left).
   */
  apply(rig: Rig, dt: number): void {
    this.observe(rig, dt);
    const down = this.down;
    // Root motion: the body moves so that the foot down the longest (the support foot) is back
    // on its lock, horizontally; the others are held by their legs.
    let support = -1;
    for (let i = 0; i < this.feet.length; i++) {
      if (down[i] && this.locks[i] && (support < 0 || this.since[i]! < this.since[support]!)) support = i;
    }
    if (support >= 0) {
      const lock = this.locks[support]!;
      const p = rig.jointPosition(this.feet[support]!.joint);
      const [dx, dz] = [lock[0] - p[0], lock[2] - p[2]];
      rig.translate([dx, 0, dz]);
      this.offset[0] += dx;
      this.offset[2] += dz;
    }
    this.frame++;
    this.goals.length = 0;
    for (let i = 0; i < this.feet.length; i++) {
      const foot = this.feet[i]!;
      if (!down[i]) {
        this.locks[i] = null;
        continue;
      }
      if (!this.locks[i]) this.since[i] = this.frame;
      const lock = (this.locks[i] ??= rig.jointPosition(foot.joint));
      this.goals.push(rig.setGoal(foot.joint, lock, { chain: foot.chain }));
    }
    if (this.goals.length === 0) return;
    rig.solve({ maxSteps: 40, tolerance: 1e-5 });
    for (const id of this.goals) rig.removeGoal(id);
  }
}
