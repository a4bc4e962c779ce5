// Marking a built character for the walk (the `gait` section of a character file): its feet,
// its head and its front (a joint ahead of the head, softly pulled towards the heading). The
// walk needs the feet and the head; marking the feet also makes each foot a part of its own
// that blends with its leg, so the two feet never fuse.

import type { CharacterDocument } from '../character.js';
import { BuildError, distance, draft, jointOf, parents, round, type Draft } from './document.js';
import { setBlend } from './parts.js';
import { twinOf } from './mirror.js';

/** The highest joint on the middle plane that is not a foot: the walk's head by default. */
function defaultHead(d: Draft, feet: readonly string[]): string {
  const candidates = d.skeleton.joints.filter((j) => !feet.includes(j.name));
  const middle = candidates.filter((j) => Math.abs(j.position[0]) < 1e-9);
  const pool = middle.length > 0 ? middle : candidates;
  return pool.reduce((best, j) => (j.position[1] > best.position[1] ? j : best)).name;
}

/** A stride the legs can make: 45 % of the foot's distance to its grandparent, within [5, 30] cm. */
function strideFor(d: Draft, foot: string): number {
  const parent = parents(d);
  let up = foot;
  for (let k = 0; k < 2; k++) up = parent.get(up) ?? up;
  const leg = distance(jointOf(d, foot).position, jointOf(d, up).position);
  return round(Math.min(0.3, Math.max(0.05, 0.45 * leg)));
}

/**
 * Marks `foot` and `other` (default: `foot`'s mirror twin) as the feet; the one with the larger
 * x is the left (the character faces +z). Keeps the head and front already marked, else takes
 * the highest middle joint as the head.
 * @throws BuildError when there is no second foot, or both are the same joint
 */
export function markFeet(doc: CharacterDocument, foot: string, other?: string): CharacterDocument {
  let d = draft(doc);
  jointOf(d, foot);
  const second = other ?? twinOf(d, foot);
  if (second === null) throw new BuildError(`'${foot}' has no mirror twin: build the other leg with mirror on, or name both feet`);
  if (second === foot) throw new BuildError('the two feet must be different joints');
  jointOf(d, second);
  const [left, right] = jointOf(d, foot).position[0] >= jointOf(d, second).position[0] ? [foot, second] : [second, foot];
  // Each foot a part of its own, blending with its leg (no mirroring: both are named).
  for (const f of [left, right]) d = draft(setBlend(d as CharacterDocument, f, 'own', { mirror: false }));
  const head = d.gait?.head && ![left, right].includes(d.gait.head) ? d.gait.head : defaultHead(d, [left, right]);
  const front = d.gait?.front && ![left, right, head].includes(d.gait.front) ? d.gait.front : undefined;
  d.gait = { leftFoot: left, rightFoot: right, head, ...(front ? { front } : {}), stride: strideFor(d, left), lift: 0.05, stepSeconds: 0.7 };
  return d as CharacterDocument;
}

function requireGait(d: Draft, what: string): NonNullable<Draft['gait']> {
  if (!d.gait) throw new BuildError(`mark the feet first, then the ${what}`);
  return d.gait;
}

/**
 * Marks `name` as the head (the joint the walk carries forward).
 * @throws BuildError before the feet are marked, or for a foot
 */
export function markHead(doc: CharacterDocument, name: string): CharacterDocument {
  const d = draft(doc);
  jointOf(d, name);
  const g = requireGait(d, 'head');
  if (name === g.leftFoot || name === g.rightFoot) throw new BuildError(`'${name}' is a foot: the head must be another joint`);
  g.head = name;
  if (g.front === name) delete g.front;
  return d as CharacterDocument;
}

/**
 * Marks `name` as the front (ahead of the head, on the middle plane ideally), or clears it (null).
 * @throws BuildError before the feet are marked, or for a foot or the head
 */
export function markFront(doc: CharacterDocument, name: string | null): CharacterDocument {
  const d = draft(doc);
  const g = requireGait(d, 'front');
  if (name === null) {
    delete g.front;
    return d as CharacterDocument;
  }
  jointOf(d, name);
  if ([g.leftFoot, g.rightFoot, g.head].includes(name)) throw new BuildError(`'${name}' is already a foot or the head: the front must be another joint`);
  g.front = name;
  return d as CharacterDocument;
}

/** What joint `name` is for the walk: 'left foot', 'right foot', 'head', 'front', or ''. */
export function markOf(doc: CharacterDocument, name: string): string {
  const g = doc.gait;
  if (!g) return '';
  return name === g.leftFoot ? 'left foot' : name === g.rightFoot ? 'right foot' : name === g.head ? 'head' : name === g.front ? 'front' : '';
}

