// Sampling a character's motion as Skeg reports it, for the export tests: bone rotations and the
// root's position per frame (what the writers take) and every joint's position (what the
// players must reproduce).
import type { Character } from '../../web/src/character.js';
import type { ExportClip, ExportSkeleton } from '../../web/src/io/node-plan.js';

export const FPS = 30;

export function skeletonOf(c: Character): ExportSkeleton {
  const rootName = c.document.skeleton.root ?? c.rig.jointNames[0]!;
  return { joints: c.rig.jointNames, rest: c.rig.restPositions(), bones: Uint32Array.from(c.rig.bones()), root: c.rig.jointIndex(rootName) };
}

export interface Recording { clip: ExportClip; positions: Float32Array[] }

/** Samples `frames` frames of the character at FPS, calling `each` before every frame. */
export function record(c: Character, name: string, frames: number, each: (f: number) => void): Recording {
  const sk = skeletonOf(c);
  const bones = c.rig.boneCount;
  const rotations = new Float32Array(frames * bones * 4);
  const roots = new Float32Array(frames * 3);
  const positions: Float32Array[] = [];
  for (let f = 0; f < frames; f++) {
    each(f);
    rotations.set(c.rig.boneRotations(), f * bones * 4);
    const p = c.rig.positions();
    roots.set(p.subarray(3 * sk.root, 3 * sk.root + 3), 3 * f);
    positions.push(Float32Array.from(p));
  }
  return { clip: { name, fps: FPS, rotations, roots }, positions };
}

