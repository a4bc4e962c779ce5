// Which parts of a built body blend, and their colours. A joint's sources (its ball, the capsule
// of its parent bone) sit in a blend group; a joint can become a part of its own (a group named
// after it, with its subtree), blending with its parent's part (a foot with its leg) or with
// nothing (an eye); sources of parts that do not blend combine by max, so two feet stay two
// feet (README, "Body API"). Pure functions on documents, like edit.ts.

import type { CharacterDocument } from '../character.js';
import { BuildError, ballsOf, capsuleOf, draft, groupOf, jointOf, parents, subtree, type Draft, type Group } from './document.js';
import { withTwins } from './mirror.js';
import type { EditOptions } from './edit.js';

/** How a joint's part blends: with its parent's part (one surface), or a part of its own. */
export type PartBlend = 'joined' | 'own' | 'apart';

/** The most groups a body may have (rust/src/field: 32). */
const MAX_GROUPS = 32;

const partName = (joint: string) => `part ${joint}`;

/** The sources of joint `name`: its balls and the capsule of its parent bone. */
function ownSources(d: Draft, name: string, parent: Map<string, string | null>): number[] {
  const out = ballsOf(d, name);
  const p = parent.get(name);
  if (p) {
    const c = capsuleOf(d, p, name);
    if (c >= 0) out.push(c);
  }
  return out;
}

function groupNamed(d: Draft, name: string): Group | undefined {
  return d.body.groups.find((g) => g.name === name);
}

/** How joint `name`'s part blends now. */
export function blendOf(doc: CharacterDocument, name: string): PartBlend {
  const d = draft(doc);
  const g = groupNamed(d, groupOf(d, name));
  if (!g || g.name !== partName(name)) return 'joined';
  return (g.blendsWith ?? []).length > 0 ? 'own' : 'apart';
}

/**
 * Makes joint `name` and its subtree a part of its own (`own`: blending with its parent's part;
 * `apart`: blending with nothing), or joins it back to its parent's part (`joined`).
 * @throws BuildError for the root, an unknown joint, or more than 32 groups
 */
export function setBlend(doc: CharacterDocument, name: string, blend: PartBlend, options: EditOptions = {}): CharacterDocument {
  const d = draft(doc);
  jointOf(d, name);
  const parent = parents(d);
  const up = parent.get(name);
  if (up === null || up === undefined) throw new BuildError(`'${name}' is the root: its part is the body itself`);
  for (const n of withTwins(d, [name], options.mirror ?? true)) {
    const p = parent.get(n)!;
    const own = partName(n);
    const parentGroup = groupOf(d, p) === own ? d.body.groups[0]!.name : groupOf(d, p);
    const from = groupOf(d, n);
    const target = blend === 'joined' ? parentGroup : own;
    if (blend !== 'joined' && !groupNamed(d, own)) {
      if (d.body.groups.length >= MAX_GROUPS) throw new BuildError(`a body has at most ${MAX_GROUPS} parts`);
      const color = groupNamed(d, from)?.color;
      d.body.groups.push({ name: own, ...(color !== undefined ? { color } : {}) });
    }
    // Every source of the subtree that was in the joint's part moves with it.
    for (const k of subtree(d, n)) for (const i of ownSources(d, k, parent)) {
      const s = d.body.sources[i]!;
      if ((s.group ?? d.body.groups[0]!.name) === from) s.group = target;
    }
    const g = groupNamed(d, own);
    if (g) g.blendsWith = blend === 'own' ? [parentGroup] : [];
    // The others' lists must not name a group that blends with nothing.
    for (const other of d.body.groups) if (other !== g && other.blendsWith?.includes(own) && blend !== 'own') other.blendsWith = other.blendsWith.filter((x) => x !== own);
    if (blend === 'joined' && g) {
      d.body.groups = d.body.groups.filter((x) => x !== g);
      for (const other of d.body.groups) if (other.blendsWith) other.blendsWith = other.blendsWith.filter((x) => x !== own);
    }
  }
  return d as CharacterDocument;
}

/**
 * Colours joint `name`: its part's colour when it is a part of its own, else its own sources'.
 * @throws BuildError for a colour that is not #rgb or #rrggbb
 */
export function setColor(doc: CharacterDocument, name: string, color: string, options: EditOptions = {}): CharacterDocument {
  if (!/^#([0-9a-f]{3}|[0-9a-f]{6})$/i.test(color)) throw new BuildError(`colour '${color}' must be #rgb or #rrggbb`);
  const d = draft(doc);
  jointOf(d, name);
  const parent = parents(d);
  for (const n of withTwins(d, [name], options.mirror ?? true)) {
    const g = groupNamed(d, groupOf(d, n));
    if (g && g.name === partName(n)) g.color = color;
    else for (const i of ownSources(d, n, parent)) d.body.sources[i]!.color = color;
  }
  return d as CharacterDocument;
}

/** The colour shown for joint `name` (its sources', its group's, else a default grey). */
export function colorOf(doc: CharacterDocument, name: string): string {
  const d = draft(doc);
  const i = ballsOf(d, name)[0];
  const own = i === undefined ? undefined : d.body.sources[i]!.color;
  const group = groupNamed(d, groupOf(d, name))?.color;
  const c = own ?? group;
  return typeof c === 'string' ? c : '#b0b4bc';
}
