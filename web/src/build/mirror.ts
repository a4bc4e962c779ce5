// X-mirror: a joint off the middle plane (x ≠ 0) has a twin on the other side, named with the
// other of the suffixes `.L` (x > 0, the character's left) and `.R`; an edit on one applies to
// the other, mirrored in x. Joints on the middle plane have no twin.

import { hasJoint, type Draft, type Vec3 } from './document.js';

/** Joints closer than this to x = 0 (metres) snap onto the middle plane when mirroring. */
export const MIDDLE = 0.02;

/** The side a name says (`.L`, `.R`), or null. */
export function sideOf(name: string): 'L' | 'R' | null {
  const m = /\.(L|R)$/.exec(name);
  return m ? (m[1] as 'L' | 'R') : null;
}

/** The other side's name (`arm1.L` ↔ `arm1.R`), or null for a name without a side. */
export function twinName(name: string): string | null {
  const side = sideOf(name);
  return side === null ? null : `${name.slice(0, -1)}${side === 'L' ? 'R' : 'L'}`;
}

/** The twin of `name` in the document, or null. */
export function twinOf(d: Draft, name: string): string | null {
  const t = twinName(name);
  return t !== null && hasJoint(d, t) ? t : null;
}

export function mirrored(p: readonly number[]): Vec3 {
  return [p[0] === 0 ? 0 : -p[0]!, p[1]!, p[2]!];
}

/** `names` and, when mirroring, their twins (each once). */
export function withTwins(d: Draft, names: readonly string[], mirror: boolean): string[] {
  const out = new Set(names);
  if (mirror) for (const n of names) {
    const t = twinOf(d, n);
    if (t !== null) out.add(t);
  }
  return [...out];
}
