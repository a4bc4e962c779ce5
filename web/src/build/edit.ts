// The builder's edits of a character's shape: grow a child joint (a bone) from a joint, move a
// joint in the rest pose, set a joint's ball radius, capsules along bones on or off, delete a
// joint and its subtree. Each takes a document and returns a new one (the input is untouched);
// an edit that cannot be made throws a BuildError and changes nothing. With `mirror`, the edit
// applies to the joint's twin as well (see mirror.ts).

import type { CharacterDocument } from '../character.js';
import {
  BuildError, MAX_JOINTS, MAX_RADIUS, MIN_BONE, MIN_RADIUS, ballsOf, bonesOf, capsuleOf, capsuleRadius, distance, draft,
  freshName, groupOf, same, hasCapsules, jointOf, parents, radiusOf, round, roundVec, subtree, type Draft, type Source, type Vec3,
} from './document.js';
import { MIDDLE, mirrored, sideOf, twinOf, withTwins } from './mirror.js';

export interface EditOptions {
  /** Apply the edit to the twin too (default true). */
  mirror?: boolean;
}

/** What `addJoint` made: the new document and the new joints (the one asked for first). */
export interface Added {
  doc: CharacterDocument;
  names: string[];
}

const mirrorOn = (o?: EditOptions) => o?.mirror ?? true;

function checkBone(d: Draft, a: string, b: string): void {
  const len = distance(jointOf(d, a).position, jointOf(d, b).position);
  if (len < MIN_BONE) throw new BuildError(`bone '${a}'–'${b}' would be ${(len * 1000).toFixed(0)} mm long; bones need at least ${MIN_BONE * 1000} mm`);
}

function checkRadius(r: number): void {
  if (!Number.isFinite(r) || r < MIN_RADIUS || r > MAX_RADIUS) throw new BuildError(`a ball's radius must be between ${MIN_RADIUS} and ${MAX_RADIUS} m (got ${r})`);
}

function checkPosition(p: readonly number[]): void {
  if (p.length !== 3 || !p.every((x) => Number.isFinite(x) && Math.abs(x) < 100)) throw new BuildError(`a joint's position must be three finite numbers within 100 m (got [${p.join(', ')}])`);
}

/** Adds the capsule of bone a–b (a the parent) in the child's group. */
function addCapsule(d: Draft, a: string, b: string): void {
  const s: Source = {
    kind: 'capsule', bone: [a, b], from: [...jointOf(d, a).position], to: [...jointOf(d, b).position],
    radius: capsuleRadius(radiusOf(d, a), radiusOf(d, b)), group: groupOf(d, b),
  };
  d.body.sources.push(s);
}

/**
 * Grows a child joint of `parent` at `position` (rest pose, metres) with a ball of support
 * radius `radius` (default: 80 % of the parent's), and its capsule when the bones have them.
 * Mirroring: a child off the middle plane gets a twin (`.L`/`.R`), under the parent's twin when
 * the parent has one; a child of a middle joint within 2 cm of x = 0 snaps onto it.
 * @throws BuildError for an unknown parent, a bone shorter than MIN_BONE, more than MAX_JOINTS joints
 */
export function addJoint(doc: CharacterDocument, parent: string, position: readonly number[], options: EditOptions & { radius?: number; base?: string } = {}): Added {
  const d = draft(doc);
  checkPosition(position);
  jointOf(d, parent);
  const mirror = mirrorOn(options);
  const capsules = hasCapsules(d);
  let p = roundVec(position);
  const parentSide = sideOf(parent);
  const parentTwin = twinOf(d, parent);
  let twin = false;
  let side: 'L' | 'R' | null = null;
  if (mirror) {
    if (parentSide !== null && parentTwin !== null) {
      side = parentSide;
      twin = true;
    } else if (Math.abs(p[0]) < MIDDLE) {
      p = [0, p[1], p[2]];
    } else {
      side = p[0] > 0 ? 'L' : 'R';
      twin = true;
    }
  }
  const count = d.skeleton.joints.length + (twin ? 2 : 1);
  if (count > MAX_JOINTS) throw new BuildError(`a built character has at most ${MAX_JOINTS} joints (this would make ${count})`);
  const base = freshName(d, options.base ?? 'joint');
  const radius = round(options.radius ?? Math.max(MIN_RADIUS, 0.8 * (radiusOf(d, parent) || 0.15)));
  checkRadius(radius);
  const make = (name: string, at: Vec3, from: string) => {
    d.skeleton.joints.push({ name, position: at });
    d.skeleton.bones.push([from, name]);
    checkBone(d, from, name);
    d.body.sources.push({ kind: 'ball', bone: [from, name], center: [...at], radius, group: groupOf(d, from) });
    if (capsules) addCapsule(d, from, name);
  };
  const name = side === null ? base : `${base}.${side}`;
  make(name, p, parent);
  const names = [name];
  if (twin) {
    const other = `${base}.${side === 'L' ? 'R' : 'L'}`;
    make(other, mirrored(p), parentTwin ?? parent);
    names.push(other);
  }
  return { doc: d as CharacterDocument, names };
}

/** Carries the sources bound to moved joints: a point of bone a–c at t along it moves by (1−t)·Δa + t·Δc. */
function carrySources(d: Draft, before: Map<string, Vec3>): void {
  const delta = (name: string, at: Vec3) => {
    const old = before.get(name);
    return old === undefined ? [0, 0, 0] : [at[0] - old[0], at[1] - old[1], at[2] - old[2]];
  };
  for (const s of d.body.sources) {
    if (!s.bone || !(before.has(s.bone[0]) || before.has(s.bone[1]))) continue;
    const [a, c] = s.bone;
    const pa = before.get(a) ?? jointOf(d, a).position;
    const pc = before.get(c) ?? jointOf(d, c).position;
    const da = delta(a, jointOf(d, a).position);
    const dc = delta(c, jointOf(d, c).position);
    const ac = [pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]];
    const len2 = ac[0]! ** 2 + ac[1]! ** 2 + ac[2]! ** 2;
    const carry = (q: [number, number, number] | undefined): [number, number, number] | undefined => {
      if (!q) return q;
      // A source on a joint (its ball, a capsule's end) lands exactly on the joint's new place.
      if (same(q, pa)) return [...jointOf(d, a).position];
      if (same(q, pc)) return [...jointOf(d, c).position];
      const t = len2 > 0 ? Math.min(1, Math.max(0, ((q[0] - pa[0]) * ac[0]! + (q[1] - pa[1]) * ac[1]! + (q[2] - pa[2]) * ac[2]!) / len2)) : 0;
      return roundVec([0, 1, 2].map((k) => q[k]! + (1 - t) * da[k]! + t * dc[k]!));
    };
    s.center = carry(s.center);
    s.from = carry(s.from);
    s.to = carry(s.to);
  }
}

/**
 * Moves joint `name` to `position` in the rest pose (its children stay where they are; the
 * sources on its bones stretch with them). Mirroring moves the twin to the mirrored point and
 * keeps a middle joint on x = 0.
 * @throws BuildError for an unknown joint or a bone shorter than MIN_BONE
 */
export function moveJoint(doc: CharacterDocument, name: string, position: readonly number[], options: EditOptions = {}): CharacterDocument {
  const d = draft(doc);
  checkPosition(position);
  const j = jointOf(d, name);
  const mirror = mirrorOn(options);
  const twin = mirror ? twinOf(d, name) : null;
  let p = roundVec(position);
  if (mirror && twin === null && sideOf(name) === null && j.position[0] === 0) p = [0, p[1], p[2]];
  const before = new Map<string, Vec3>([[name, [...j.position]]]);
  j.position = p;
  if (twin !== null) {
    const t = jointOf(d, twin);
    before.set(twin, [...t.position]);
    t.position = mirrored(p);
  }
  for (const moved of before.keys()) for (const [a, b] of bonesOf(d, moved)) checkBone(d, a, b);
  carrySources(d, before);
  return d as CharacterDocument;
}

/**
 * Sets the support radius of joint `name`'s ball (metres; adds the ball if it had none) and
 * refits the capsules of its bones.
 * @throws BuildError for an unknown joint or a radius outside [MIN_RADIUS, MAX_RADIUS]
 */
export function setRadius(doc: CharacterDocument, name: string, radius: number, options: EditOptions = {}): CharacterDocument {
  const d = draft(doc);
  jointOf(d, name);
  checkRadius(radius);
  const r = round(radius);
  const parent = parents(d);
  for (const n of withTwins(d, [name], mirrorOn(options))) {
    const balls = ballsOf(d, n);
    if (balls.length === 0) {
      const bone = bonesOf(d, n).find(([a, b]) => parent.get(n) === a || parent.get(n) === b) ?? bonesOf(d, n)[0]!;
      d.body.sources.push({ kind: 'ball', bone: [...bone], center: [...jointOf(d, n).position], radius: r, group: d.body.groups[0]!.name });
    }
    for (const i of balls) d.body.sources[i]!.radius = r;
    for (const [a, b] of bonesOf(d, n)) {
      const c = capsuleOf(d, a, b);
      if (c >= 0) d.body.sources[c]!.radius = capsuleRadius(radiusOf(d, a), radiusOf(d, b));
    }
  }
  return d as CharacterDocument;
}

/** Capsules along every bone (on) or none of the builder's (off); other sources stay. */
export function setCapsules(doc: CharacterDocument, on: boolean): CharacterDocument {
  const d = draft(doc);
  const parent = parents(d);
  for (const [a, b] of d.skeleton.bones) {
    const i = capsuleOf(d, a, b);
    if (on && i < 0) {
      const [p, c] = parent.get(b) === a ? [a, b] : [b, a];
      addCapsule(d, p, c);
    } else if (!on && i >= 0) d.body.sources.splice(i, 1);
  }
  if (d.body.sources.length === 0) throw new BuildError('the body would have no source left: give a joint a ball first');
  return d as CharacterDocument;
}

/**
 * Deletes joint `name` and every joint below it (and, mirroring, its twin's), their bones and
 * the sources on those bones; the gait goes if it named a deleted joint.
 * @throws BuildError for the root, an unknown joint, or when no bone would be left
 */
export function deleteJoint(doc: CharacterDocument, name: string, options: EditOptions = {}): CharacterDocument {
  const d = draft(doc);
  jointOf(d, name);
  const parent = parents(d);
  if (parent.get(name) === null) throw new BuildError(`'${name}' is the root: it cannot be deleted (delete its children, or start from a template)`);
  const gone = new Set<string>();
  for (const n of withTwins(d, [name], mirrorOn(options))) for (const k of subtree(d, n)) gone.add(k);
  const joints = d.skeleton.joints.filter((j) => !gone.has(j.name));
  const bones = d.skeleton.bones.filter(([a, b]) => !gone.has(a) && !gone.has(b));
  if (bones.length === 0) throw new BuildError('a character needs at least one bone: this would delete them all');
  d.skeleton.joints = joints;
  d.skeleton.bones = bones;
  // A surviving joint's ball bound to a deleted bone (the root's, say) moves to one of its bones.
  d.body.sources = d.body.sources.flatMap((s) => {
    if (!s.bone || !(gone.has(s.bone[0]) || gone.has(s.bone[1]))) return [s];
    const keeper = gone.has(s.bone[0]) ? s.bone[1] : s.bone[0];
    if (s.kind !== 'ball' || gone.has(keeper) || !same(s.center, jointOf(d, keeper).position)) return [];
    const bone = bones.find(([a, b]) => a === keeper || b === keeper);
    return bone ? [{ ...s, bone: [...bone] }] : [];
  });
  if (d.body.sources.length === 0) throw new BuildError('the body would have no source left');
  if (d.gait && [d.gait.leftFoot, d.gait.rightFoot, d.gait.head, d.gait.front].some((j) => j !== undefined && gone.has(j))) {
    if (d.gait.front !== undefined && gone.has(d.gait.front) && ![d.gait.leftFoot, d.gait.rightFoot, d.gait.head].some((j) => gone.has(j))) delete d.gait.front;
    else delete d.gait;
  }
  return d as CharacterDocument;
}

