// The frame's IK step: the look's own motion (an imported clip playing), else the walk's tick in
// walk mode, or a solve towards the goals in the other modes. A failing step is reported once
// per new message (FrameErrors); the frame goes on. Nothing allocated per frame.

import type { Character } from '../character.js';
import type { SolveOptions, SolveResult } from '../rig.js';
import { errorMessage, FrameErrors, type ViewerCallbacks } from './callbacks.js';
import type { CharacterLook } from './character-look.js';
import { DEFAULT_SETTINGS, type ViewerSettings } from './settings.js';

export class IkStep {
  /** The last solve towards goals (null when there was none since the character came). */
  lastSolve: SolveResult | null = null;
  private readonly errors: FrameErrors;
  /** Reused every frame. */
  private readonly options: SolveOptions = { maxSteps: DEFAULT_SETTINGS.solverSteps, tolerance: 1e-4, stepAngle: 0.1 };

  constructor(callbacks: ViewerCallbacks) {
    this.errors = new FrameErrors(callbacks);
  }

  /** Moves `c`'s pose by `dt` seconds. */
  run(c: Character, dt: number, settings: Readonly<ViewerSettings>, look: CharacterLook): void {
    try {
      if (look.advance?.(c, dt)) {
        this.errors.ok();
        return;
      }
      if (settings.mode === 'walk') {
        if (c.gait) c.tick(dt);
      } else if (c.rig.goalCount > 0) {
        this.options.maxSteps = settings.solverSteps;
        this.lastSolve = c.rig.solve(this.options);
      }
      this.errors.ok();
    } catch (e) {
      this.errors.fail(errorMessage(e));
    }
  }
}
