// What a viewer is told: its mode and the settings the panel and the URL control. Shared by
// the viewer's feature modules and the UI, so it sits below them all.

import type { KernelName } from '../body.js';

export type ViewerMode = 'interactive' | 'walk' | 'build';

/** What the panel and the URL control. */
export interface ViewerSettings {
  mode: ViewerMode;
  /** Cell size of the body's grid in metres; 0 = the character file's. */
  cellSize: number;
  /** Cells along the body's longest side (used when `cellSize` is 0); 0 = the file's. */
  resolution: number;
  /** Iso value of the body surface. */
  iso: number;
  /** Kernel of the body's sources: 'file' keeps each source's own. */
  kernel: KernelName | 'file';
  showSkeleton: boolean;
  showBody: boolean;
  wireframe: boolean;
  /** IK iterations per frame while dragging. */
  solverSteps: number;
  /** Damping gain of the solver (λ = max(λmin, gain · |error|)). */
  damping: number;
  /** Camera follows the character in walk mode. */
  follow: boolean;
  /** Walk continuously (walk mode) without a key held. */
  autoWalk: boolean;
  /** Interactive mode: bones that carry more of the body are stiffer, so a drag moves the nearest joints first. */
  naturalPosing: boolean;
  /** Interactive mode: the feet stay where they are while another joint is dragged. */
  plantFeet: boolean;
  /** How many bones up from a dragged joint may turn (0: the character's default: an imported limb's bones, else all). */
  chainLength: number;
  /** While an imported file's clip plays: the feet that are down hold where they landed (foot locking). */
  lockFeet: boolean;
}

export const DEFAULT_SETTINGS: ViewerSettings = {
  mode: 'walk',
  cellSize: 0,
  resolution: 0,
  iso: 0.5,
  kernel: 'file',
  showSkeleton: false,
  showBody: true,
  wireframe: false,
  solverSteps: 4,
  damping: 0.3,
  follow: true,
  autoWalk: false,
  naturalPosing: true,
  plantFeet: true,
  chainLength: 0,
  lockFeet: false,
};
