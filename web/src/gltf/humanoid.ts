// Which joint of an imported skeleton is which: the feet, the head, the hips, the knees and
// elbows, read from joint names in the schemes rigging tools use (Mixamo `mixamorig:LeftFoot`,
// Blender `Foot.L` / `foot_l` / `DEF-foot.L`, Unreal `foot_l` / `calf_l`, plain `LeftFoot`, VRM
// humanoid `leftFoot` / `leftLowerLeg`). The walk needs the feet and the head; knees and elbows
// get default limits (they do not bend backwards). A skeleton that cannot be mapped gets a
// message that says what is missing, and can still be posed.

import { skeletonTree } from '../skeleton-tree.js';
import type { GaitDocument } from '../gait.js';
import type { SkeletonDocument } from '../rig.js';

/** A joint's side, from its name. */
export type Side = 'left' | 'right' | 'center';

/** The roles the walk and the default limits use. */
export type Role = 'foot' | 'toe' | 'knee' | 'elbow' | 'head' | 'hips';

/** The joints the walk uses, as saved with an imported character (`gltf.mapping`) and edited in the panel. */
export type HumanoidRoles = Pick<HumanoidMap, 'leftFoot' | 'rightFoot' | 'head' | 'hips' | 'facing'>;

/** A joint name split into what it is and which side it is on. */
export interface NameParts {
  side: Side;
  /** Lower case, without prefixes (`mixamorig:`, `DEF-`), the side and separators: `foot`, `lowerleg`. */
  base: string;
}

/** The joints found for each role (names as in the skeleton). */
export interface HumanoidMap {
  leftFoot?: string;
  rightFoot?: string;
  head?: string;
  hips?: string;
  /**
   * Where the character faces in its rest pose: radians from +z towards +x (0: +z, π: −z), from
   * where its toes point (the joints below the feet); absent: +z, the glTF convention.
   */
  facing?: number;
  /** Joints that bend one way (knees, elbows), each with its side. */
  hinges: { joint: string; role: 'knee' | 'elbow'; side: Side }[];
  /** Why the walk cannot be mapped, or null when it can. */
  problem: string | null;
}

const BASES: Record<Role, readonly string[]> = {
  foot: ['foot', 'ankle'],
  toe: ['toe', 'toes', 'toebase', 'ball', 'toe0'],
  knee: ['lowerleg', 'shin', 'calf', 'knee', 'leg', 'crus'],
  elbow: ['forearm', 'lowerarm', 'elbow'],
  head: ['head'],
  hips: ['hips', 'hip', 'pelvis'],
};

/**
 * Splits `name` into side and base: `mixamorig:LeftFoot` → left, `foot`; `Foot.L` → left,
 * `foot`; `calf_r` → right, `calf`; `leftLowerLeg` → left, `lowerleg`; `Head` → center, `head`.
 */
export function nameParts(name: string): NameParts {
  // Namespaces, rig prefixes (`DEF-`, `Bip01 `, `b_`) and trailing numbering (`_017`).
  let n = name.replace(/^.*[:|]/, '').replace(/^(DEF|ORG|MCH|CC_Base|Bip0?1|b)[-_ ]/i, '').replace(/([._\- ]?\d+)+$/, '');
  let side: Side = 'center';
  // `Foot.L`, `foot_l`, `foot-R`, or three.js' sanitised `FootL` (an upper-case L/R after a lower-case letter).
  const suffix = /[._\- ]([LR])$/i.exec(n) ?? /(?<=[a-z])([LR])$/.exec(n);
  if (suffix) {
    side = suffix[1]!.toUpperCase() === 'L' ? 'left' : 'right';
    n = n.slice(0, suffix.index);
  } else if (/^(left|right)/i.test(n)) {
    side = /^left/i.test(n) ? 'left' : 'right';
    n = n.replace(/^(left|right)/i, '');
  } else if (/(left|right)$/i.test(n)) {
    side = /left$/i.test(n) ? 'left' : 'right';
    n = n.replace(/(left|right)$/i, '');
  } else if (/^[LR][._\- ]/i.test(n)) {
    side = n[0]!.toUpperCase() === 'L' ? 'left' : 'right';
    n = n.slice(2);
  }
  return { side, base: n.toLowerCase().replace(/[._\- ]/g, '') };
}

/** The role a joint name says, if any. */
export function roleOf(name: string): Role | null {
  const { base } = nameParts(name);
  for (const role of Object.keys(BASES) as Role[]) if (BASES[role].includes(base)) return role;
  return null;
}

/**
 * Maps a skeleton's joints to the walk's roles by their names.
 *
 * When a role matches several joints, the one nearest the root wins (a foot before its toe's
 * helper bones). `problem` names what is missing: "no joint is named like a left foot (Foot.L,
 * LeftFoot, foot_l, mixamorig:LeftFoot, leftFoot)".
 */
export function mapHumanoid(skeleton: SkeletonDocument): HumanoidMap {
  const depth = jointDepths(skeleton);
  const pick = (role: Role, side: Side): string | undefined => {
    let best: string | undefined;
    for (const j of skeleton.joints) {
      const parts = nameParts(j.name);
      if (parts.side !== side || !BASES[role].includes(parts.base)) continue;
      if (best === undefined || depth.get(j.name)! < depth.get(best)!) best = j.name;
    }
    return best;
  };
  const map: HumanoidMap = {
    leftFoot: pick('foot', 'left'),
    rightFoot: pick('foot', 'right'),
    head: pick('head', 'center'),
    hips: pick('hips', 'center'),
    hinges: [],
    problem: null,
  };
  const facing = map.leftFoot && map.rightFoot && map.head ? facingOf(skeleton, [map.leftFoot, map.rightFoot], map.head) : null;
  if (facing !== null && facing !== 0) map.facing = facing;
  for (const j of skeleton.joints) {
    const role = roleOf(j.name);
    if (role === 'knee' || role === 'elbow') map.hinges.push({ joint: j.name, role, side: nameParts(j.name).side });
  }
  map.problem = mappingProblem(map);
  return map;
}

/** Why `roles` cannot walk (what is missing, and how such joints are named), or null. */
export function mappingProblem(roles: HumanoidRoles): string | null {
  const missing: string[] = [];
  if (!roles.leftFoot) missing.push('a left foot (Foot.L, LeftFoot, foot_l, mixamorig:LeftFoot, leftFoot)');
  if (!roles.rightFoot) missing.push('a right foot (Foot.R, RightFoot, foot_r, mixamorig:RightFoot, rightFoot)');
  if (!roles.head) missing.push('a head (Head, head, mixamorig:Head)');
  if (missing.length > 0) return `it cannot walk: no joint is named like ${missing.join(', nor like ')}; it can still be posed`;
  if (roles.leftFoot === roles.rightFoot) return `it cannot walk: both feet are '${roles.leftFoot}'; it can still be posed`;
  return null;
}

/**
 * The walk of a mapped humanoid: its feet and head, with a stride and lift scaled to its legs
 * (the penguin's 0.14 m stride is about 0.4 of its leg; ours take the same share).
 *
 * # Errors
 * Throws an Error with the map's `problem` when the feet or the head are missing.
 */
export function humanoidGait(skeleton: SkeletonDocument, map: HumanoidMap): GaitDocument {
  if (map.problem || !map.leftFoot || !map.rightFoot || !map.head) throw new Error(map.problem ?? 'it cannot walk');
  const at = new Map(skeleton.joints.map((j) => [j.name, j.position]));
  const foot = at.get(map.leftFoot)!;
  const hip = at.get(map.hips ?? map.head)!;
  const leg = Math.max(1e-3, hip[1] - foot[1]);
  const facing = map.facing ?? 0;
  return {
    leftFoot: map.leftFoot, rightFoot: map.rightFoot, head: map.head, stride: round(0.4 * leg), lift: round(0.1 * leg), stepSeconds: 0.7,
    ...(facing !== 0 ? { heading: facing } : {}),
  };
}

/** Headings within this of a quarter turn are taken as it (toes splay; models face an axis). */
const SNAP = 0.35;

/**
 * Where a skeleton faces, from where its toes point: the horizontal sum of the offsets of the
 * joints below each foot (the skeleton hung from the head) from that foot, as a heading in
 * radians from +z towards +x, snapped to the nearest quarter turn within 20°; null when the
 * feet have nothing below them (no toes: the +z convention stands).
 */
export function facingOf(skeleton: SkeletonDocument, feet: readonly string[], head: string): number | null {
  const at = new Map(skeleton.joints.map((j) => [j.name, j.position]));
  const tree = skeletonTree(skeleton.bones, head);
  let x = 0;
  let z = 0;
  for (const foot of feet) {
    const f = at.get(foot);
    if (!f) continue;
    for (const j of tree.order) {
      let below = false;
      for (let p = tree.parent.get(j); p !== undefined && !below; p = tree.parent.get(p)) below = p === foot;
      if (!below) continue;
      const t = at.get(j)!;
      x += t[0] - f[0];
      z += t[2] - f[2];
    }
  }
  if (Math.hypot(x, z) < 1e-6) return null;
  const heading = Math.atan2(x, z);
  const quarter = Math.round(heading / (Math.PI / 2)) * (Math.PI / 2);
  const snapped = Math.abs(heading - quarter) <= SNAP ? quarter : heading;
  // −π and π are one heading: say π; and no −0.
  return Math.abs(snapped + Math.PI) < 1e-12 ? Math.PI : snapped === 0 ? 0 : snapped;
}

/**
 * The joint to pose an imported skeleton from: the hips when mapped, else the first joint from
 * the file's root where the skeleton branches (an armature's root node and an exporter's extra
 * root above the hips are single links). Clips translate that joint, not those below it, so a
 * clip read back from it is exact below it; and dragging a hand leaves it in place.
 */
export function poseRoot(skeleton: SkeletonDocument, map: HumanoidMap | null): string {
  if (map?.hips) return map.hips;
  const children = new Map<string, string[]>();
  for (const [a, b] of skeleton.bones) children.set(a, [...(children.get(a) ?? []), b]);
  let at = skeleton.root ?? skeleton.joints[0]!.name;
  for (let guard = 0; guard <= skeleton.joints.length && (children.get(at)?.length ?? 0) === 1; guard++) at = children.get(at)![0]!;
  return (children.get(at)?.length ?? 0) > 1 ? at : (skeleton.root ?? skeleton.joints[0]!.name);
}

function round(v: number): number {
  return Number(v.toPrecision(3));
}

function jointDepths(skeleton: SkeletonDocument): Map<string, number> {
  const children = new Map<string, string[]>();
  for (const [a, b] of skeleton.bones) {
    children.set(a, [...(children.get(a) ?? []), b]);
    children.set(b, [...(children.get(b) ?? []), a]);
  }
  const root = skeleton.root ?? skeleton.joints[0]!.name;
  const depth = new Map<string, number>([[root, 0]]);
  const queue = [root];
  while (queue.length > 0) {
    const j = queue.shift()!;
    for (const c of children.get(j) ?? []) if (!depth.has(c)) { depth.set(c, depth.get(j)! + 1); queue.push(c); }
  }
  for (const j of skeleton.joints) if (!depth.has(j.name)) depth.set(j.name, Infinity);
  return depth;
}
