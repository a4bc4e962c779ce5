// Sampling a character's motion for the export tests with the library's own sampler, plus every
// joint's position at each frame (what the players must reproduce).
import type { Character } from '../../web/src/character.js';
import { exportSkeleton, sampleClip } from '../../web/src/anim/clips.js';
import type { ExportClip, ExportSkeleton } from '../../web/src/io/node-plan.js';

export const FPS = 30;

/** The skeleton `c`'s clips are sampled on. */
export function skeletonOf(c: Character): ExportSkeleton {
  return exportSkeleton(c.rig, c.document.skeleton);
}

export interface Recording { clip: ExportClip; positions: Float32Array[] }

/** Samples `frames` frames of the character at FPS, calling `each` before every frame. */
export function record(c: Character, name: string, frames: number, each: (f: number) => void): Recording {
  const positions: Float32Array[] = [];
  const clip = sampleClip(c, name, FPS, frames, (f) => {
    each(f);
    positions.push(Float32Array.from(c.rig.positions()));
  });
  return { clip, positions };
}

/** Two walk steps (the second asked for while the first goes on), to their end. */
export function recordWalk(c: Character): Recording {
  return record(c, 'walk', Math.ceil(2 * (c.document.gait?.stepSeconds ?? 0.7) * FPS) + 4, (f) => {
    if (f === 0) c.walk();
    if (f === 2) c.walk();
    c.tick(1 / FPS);
  });
}
