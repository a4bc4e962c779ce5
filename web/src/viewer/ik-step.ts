// The frame's IK step: the look's own motion (an imported clip playing), else the walk's tick in
// walk mode, or a solve towards the goals in the other modes. A failing step is reported once
// per new message (FrameErrors); the frame goes on. Nothing allocated per frame.

import type { Character } from '../character.js';
import type { SolveOptions, SolveResult } from '../rig.js';
import { errorMessage, FrameErrors, type ViewerCallbacks } from './callbacks.js';
import type { CharacterLook } from './character-look.js';
import { DEFAULT_SETTINGS, type ViewerSettings } from './settings.js';

/**
 * A solve whose error moves less than this from one frame to the next is still: 0.02 mm, or a
 * ten-thousandth of the error (a far target is approached ever more slowly, never reached).
 */
const SETTLE_EPS = 2e-5;
const SETTLE_SHARE = 1e-4;
/** Still frames in a row after which a solve short of its goals has settled (out of reach). */
const SETTLE_FRAMES = 20;

export class IkStep {
  /** The last solve towards goals (null when there was none since the character came). */
  lastSolve: SolveResult | null = null;
  /**
   * The solve has settled short of its goals: for SETTLE_FRAMES frames its error has not moved,
   * so the chain and its limits cannot bring the goals closer (out of reach).
   */
  settled = false;
  private still = 0;
  private lastError = -1;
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
        this.settled = false;
        if (c.gait) c.tick(dt);
      } else if (c.rig.goalCount > 0) {
        this.options.maxSteps = settings.solverSteps;
        const solve = c.rig.solve(this.options);
        this.still = Math.abs(solve.error - this.lastError) < Math.max(SETTLE_EPS, SETTLE_SHARE * solve.error) ? this.still + 1 : 0;
        this.lastError = solve.error;
        this.settled = solve.status !== 'converged' && this.still >= SETTLE_FRAMES;
        this.lastSolve = solve;
      } else {
        this.settled = false;
        this.still = 0;
      }
      this.errors.ok();
    } catch (e) {
      this.errors.fail(errorMessage(e));
    }
  }
}
