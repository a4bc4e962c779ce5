// The builder's view of a character document (README, "Character file format"): the joint
// tree from the root, each joint's ball and the capsules along bones, read from the document
// itself, so a built character is an ordinary file and nothing lives beside it. Pure: no DOM,
// no three.js, no WASM. The conventions the builder keeps (and reads back):
// - a joint's ball is a ball source whose centre is the joint's rest position, bound to a bone
//   of that joint (its parent bone; the root's to one of its child bones);
// - a bone's capsule is a capsule source from one of its joints' rest position to the other's.
// Sources of other shapes (a penguin's belly, its eyes) are kept and carried along by edits.

import type { BodyDocument } from '../body.js';
import type { CharacterDocument } from '../character.js';
import type { GaitDocument } from '../gait.js';
import { skeletonTree } from '../skeleton-tree.js';

export type Vec3 = [number, number, number];
export type Source = BodyDocument['sources'][number];
export type Group = NonNullable<BodyDocument['groups']>[number];

/** A character document the builder may change in place (a deep copy of an input). */
export interface Draft {
  name: string;
  description?: string;
  skeleton: { name?: string; root?: string; joints: { name: string; position: Vec3; limit?: { cone?: number; twist?: number } }[]; bones: [string, string][] };
  body: BodyDocument & { groups: Group[] };
  gait?: GaitDocument;
  [extra: string]: unknown;
}

/** An edit that cannot be made; the message says why, and the document is unchanged. */
export class BuildError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'BuildError';
  }
}

/** Bones shorter than this (metres) are refused: IK and the body need some length. */
export const MIN_BONE = 0.03;
/** The builder's joint limit (the file format allows more; this keeps building interactive). */
export const MAX_JOINTS = 96;
/** Support radius bounds of a joint's ball (metres). */
export const MIN_RADIUS = 0.03;
export const MAX_RADIUS = 1.5;
/** A bone's capsule is this fraction of the smaller ball's radius. */
export const CAPSULE_FRACTION = 0.75;
/** Two positions closer than this are the same point (metres). */
const SAME = 1e-6;

/** A deep copy the builder may change (the input is never touched). */
export function draft(doc: CharacterDocument | Draft): Draft {
  const d = structuredClone(doc) as Draft;
  d.body.groups ??= [{ name: 'body' }];
  if (d.body.groups.length === 0) d.body.groups.push({ name: 'body' });
  return d;
}

export function distance(a: readonly number[], b: readonly number[]): number {
  return Math.hypot(a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!);
}

export function same(a: readonly number[] | undefined, b: readonly number[]): boolean {
  return a !== undefined && distance(a, b) < SAME;
}

export function rootName(d: Draft): string {
  return d.skeleton.root ?? d.skeleton.joints[0]!.name;
}

export function jointOf(d: Draft, name: string): Draft['skeleton']['joints'][number] {
  const j = d.skeleton.joints.find((x) => x.name === name);
  if (!j) throw new BuildError(`there is no joint named '${name}'`);
  return j;
}

export function hasJoint(d: Draft, name: string): boolean {
  return d.skeleton.joints.some((x) => x.name === name);
}

/** Each joint's parent from the root (the root's is null). */
export function parents(d: Draft): Map<string, string | null> {
  const root = rootName(d);
  const { parent, order } = skeletonTree(d.skeleton.bones, root);
  return new Map(order.map((j) => [j, parent.get(j) ?? null]));
}

/** `name` and every joint below it (away from the root). */
export function subtree(d: Draft, name: string): Set<string> {
  const parent = parents(d);
  const out = new Set([name]);
  let grew = true;
  while (grew) {
    grew = false;
    for (const [j, p] of parent) {
      if (p !== null && out.has(p) && !out.has(j)) {
        out.add(j);
        grew = true;
      }
    }
  }
  return out;
}

/** The bones touching joint `name`, as stored (pairs of names). */
export function bonesOf(d: Draft, name: string): [string, string][] {
  return d.skeleton.bones.filter(([a, b]) => a === name || b === name);
}

export function boundTo(s: Source, name: string): boolean {
  return s.bone !== undefined && (s.bone[0] === name || s.bone[1] === name);
}

/** Indices of joint `name`'s balls (see the module's conventions). */
export function ballsOf(d: Draft, name: string): number[] {
  const p = jointOf(d, name).position;
  const out: number[] = [];
  d.body.sources.forEach((s, i) => {
    if (s.kind === 'ball' && boundTo(s, name) && same(s.center, p)) out.push(i);
  });
  return out;
}

/** The index of the capsule along bone a–b (endpoints on the joints), or -1. */
export function capsuleOf(d: Draft, a: string, b: string): number {
  const pa = jointOf(d, a).position;
  const pb = jointOf(d, b).position;
  return d.body.sources.findIndex(
    (s) => s.kind === 'capsule' && s.bone !== undefined && boundTo(s, a) && boundTo(s, b) && ((same(s.from, pa) && same(s.to, pb)) || (same(s.from, pb) && same(s.to, pa))),
  );
}

/** The support radius of joint `name`'s ball (0 when it has none). */
export function radiusOf(d: Draft, name: string): number {
  const i = ballsOf(d, name)[0];
  return i === undefined ? 0 : (d.body.sources[i]!.radius ?? 0);
}

/** The group of joint `name`'s ball (else the first group). */
export function groupOf(d: Draft, name: string): string {
  const i = ballsOf(d, name)[0];
  return (i === undefined ? undefined : d.body.sources[i]!.group) ?? d.body.groups[0]!.name;
}

/** True when every bone has its capsule. */
export function hasCapsules(d: Draft): boolean {
  return d.skeleton.bones.every(([a, b]) => capsuleOf(d, a, b) >= 0);
}

/** The capsule radius of a bone between balls of radii `ra` and `rb`. */
export function capsuleRadius(ra: number, rb: number): number {
  const r = CAPSULE_FRACTION * Math.min(ra || rb, rb || ra);
  return Math.max(MIN_RADIUS, round(r));
}

/** Rounds to 0.1 mm so the files stay readable. */
export function round(x: number): number {
  return Math.round(x * 1e4) / 1e4;
}

export function roundVec(v: readonly number[]): Vec3 {
  return [round(v[0]!), round(v[1]!), round(v[2]!)];
}

/** A name not used yet, with or without a side: `base` + the smallest number that makes it unique. */
export function freshName(d: Draft, base: string): string {
  for (let n = 1; ; n++) {
    const name = `${base}${n}`;
    if (['', '.L', '.R'].every((s) => !hasJoint(d, name + s))) return name;
  }
}
