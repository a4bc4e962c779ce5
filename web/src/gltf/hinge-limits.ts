// Default joint limits for an imported skeleton whose joint names say which joints are knees
// and elbows: each becomes a hinge (README, "Skeleton file format") that bends one way only.
// The axis comes from the rest pose: the plane the upper and lower bone make at the joint when
// the limb is bent at rest, otherwise the side-to-side axis of the character's front (the way
// its feet point; +z, glTF's front, when it has none). A knee bends its shin backwards, an
// elbow its forearm forwards; both stop straight (no hyperextension) and at 150° of bend.

import type { HingeLimit, JointDocument, SkeletonDocument } from '../rig.js';
import type { HumanoidMap } from './humanoid.js';
import { roleOf } from './humanoid.js';

type V3 = [number, number, number];

/** The most a knee or an elbow bends from straight, radians. */
export const MAX_HINGE_BEND = (150 * Math.PI) / 180;

/** Below this sine of the rest bend the limb counts as straight at rest (its plane is unknown). */
const STRAIGHT_SINE = Math.sin((3 * Math.PI) / 180);

/** A joint's hinge, as added to the skeleton. */
export interface DefaultHinge {
  joint: string;
  role: 'knee' | 'elbow';
  hinge: HingeLimit;
}

/**
 * The hinges the map's knees and elbows get (see the module comment). A joint is left free when
 * it is not between two bones of a limb: no single bone ends at it, it has no bone below it,
 * or its upper bone starts at the hips (the top of a leg named like a knee, `b_LeftLeg01`).
 */
export function defaultHinges(skeleton: SkeletonDocument, map: HumanoidMap): DefaultHinge[] {
  const at = new Map(skeleton.joints.map((j) => [j.name, j.position as V3]));
  const children = new Map<string, string[]>();
  const parents = new Map<string, string[]>();
  for (const [a, b] of skeleton.bones) {
    children.set(a, [...(children.get(a) ?? []), b]);
    parents.set(b, [...(parents.get(b) ?? []), a]);
  }
  const size = (j: string, guard = 0): number => guard > skeleton.joints.length ? 0 : 1 + (children.get(j) ?? []).reduce((n, c) => n + size(c, guard + 1), 0);
  const front = frontOf(at, children, map);
  const out: DefaultHinge[] = [];
  for (const { joint, role } of map.hinges) {
    const up = parents.get(joint);
    const below = children.get(joint) ?? [];
    if (up?.length !== 1 || below.length === 0 || up[0] === map.hips || roleOf(up[0]!) === 'hips') continue;
    // The lower bone: towards the biggest part below (the hand, not the thumb).
    const child = below.reduce((best, c) => (size(c) > size(best) ? c : best));
    const upper = unit(sub(at.get(joint)!, at.get(up[0]!)!));
    const lower = unit(sub(at.get(child)!, at.get(joint)!));
    // Straight limbs bend about the side axis: a knee sends the shin back, an elbow the forearm forward.
    const side = unit(role === 'knee' ? cross(front, lower) : cross(lower, front));
    const plane = cross(upper, lower);
    const bent = length(plane) > STRAIGHT_SINE && dot(plane, side) > 0;
    const axis = bent ? unit(plane) : side;
    if (!axis.every(Number.isFinite) || length(axis) < 0.5) continue;
    const restBend = Math.atan2(dot(cross(upper, lower), axis), dot(upper, lower));
    const min = Math.min(0, -restBend);
    const max = Math.max(0, MAX_HINGE_BEND - restBend);
    out.push({ joint, role, hinge: { axis: axis.map(round) as V3, min: round(min), max: round(max) } });
  }
  return out;
}

/** `skeleton` with the default hinges on its knees and elbows (other joints unchanged). */
export function withDefaultHinges(skeleton: SkeletonDocument, map: HumanoidMap): { skeleton: SkeletonDocument; hinges: DefaultHinge[] } {
  const hinges = defaultHinges(skeleton, map);
  const byJoint = new Map(hinges.map((h) => [h.joint, h.hinge]));
  const joints: JointDocument[] = skeleton.joints.map((j) => {
    const hinge = byJoint.get(j.name);
    return hinge ? { ...j, limit: { hinge } } : j;
  });
  return { skeleton: { ...skeleton, joints }, hinges };
}

/** The character's front in model space, horizontal and unit: the way its feet point (foot → toe), else +z. */
export function characterFront(skeleton: SkeletonDocument, map: HumanoidMap): V3 {
  const at = new Map(skeleton.joints.map((j) => [j.name, j.position as V3]));
  const children = new Map<string, string[]>();
  for (const [a, b] of skeleton.bones) children.set(a, [...(children.get(a) ?? []), b]);
  return frontOf(at, children, map);
}

function frontOf(at: Map<string, V3>, children: Map<string, string[]>, map: HumanoidMap): V3 {
  let sum: V3 = [0, 0, 0];
  for (const foot of [map.leftFoot, map.rightFoot]) {
    const toe = foot ? children.get(foot)?.[0] : undefined;
    if (!foot || !toe) continue;
    const d = sub(at.get(toe)!, at.get(foot)!);
    sum = [sum[0] + d[0], 0, sum[2] + d[2]];
  }
  return length(sum) > 1e-6 ? unit(sum) : [0, 0, 1];
}

function sub(a: V3, b: V3): V3 {
  return [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
}
function dot(a: V3, b: V3): number {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
function cross(a: V3, b: V3): V3 {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}
function length(a: V3): number {
  return Math.hypot(a[0], a[1], a[2]);
}
function unit(a: V3): V3 {
  const l = length(a);
  return [a[0] / l, a[1] / l, a[2] / l];
}
function round(v: number): number {
  return Number(v.toFixed(6));
}
