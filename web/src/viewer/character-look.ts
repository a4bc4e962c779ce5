// The seam between a character's pose and how it looks: the frame calls `update` once after
// the IK step, whatever draws the character. The metaball body (metaball-look.ts) is the one
// look today; a skinned glTF mesh would be another implementation of the same interface.

import type { Box3, Object3D } from 'three';
import type { Character } from '../character.js';
import type { ViewerSettings } from './settings.js';

export interface CharacterLook {
  /** What it draws into; the viewer adds it to the scene once. */
  readonly object: Object3D;
  /** A new character: size buffers (or load assets) for it. */
  attach(character: Character): void;
  /**
   * Draws the character's current pose as `settings` say (shown or not, wireframe, mesh
   * resolution); returns the triangles drawn. Failures are reported, not thrown: the frame goes on.
   */
  update(character: Character, settings: Readonly<ViewerSettings>): number;
  /**
   * Moves the pose itself this frame instead of the IK (an imported file's clip playing):
   * returns true when it did. Absent: the pose is the IK's.
   */
  advance?(character: Character, dt: number): boolean;
  /**
   * The world box of what it draws in `character`'s current pose, into `out` (the camera frames
   * it: a head mesh above the top joint stays in view); empty when nothing is drawn.
   */
  bounds(character: Character, out: Box3): Box3;
  /** Releases its GPU resources. */
  dispose(): void;
}
