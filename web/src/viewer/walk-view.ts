// The walk as the frame shows it, from the walk's state (`Gait.readState`): the shadow under the
// head, the rails, step events, the follow camera and the status line. Outside walk mode: the
// solve's status, and the follow of a clip that travels (feet locked). Nothing allocated per frame.

import { Vector3 } from 'three';
import type { Character } from '../character.js';
import { emptyGaitState } from '../gait.js';
import type { SolveResult } from '../rig.js';
import type { ViewerCallbacks } from './callbacks.js';
import type { CameraRig } from './camera-rig.js';
import type { CharacterLook } from './character-look.js';
import { headJoint, jointPosition } from './joints.js';
import type { ViewerSettings } from './settings.js';
import { SkinnedLook } from './skinned-look.js';
import type { Stage } from './stage.js';
import type { StatusLine } from './status-line.js';
import { WalkRails } from './walk-rails.js';

const _head = new Vector3();

export class WalkView {
  private readonly rails = new WalkRails();
  /** Reused every frame. */
  private readonly state = emptyGaitState();
  private headJoint = 0;
  private lastSteps = 0;

  constructor(
    private readonly stage: Stage,
    private readonly cameraRig: CameraRig,
    private readonly statusLine: StatusLine,
    private readonly callbacks: ViewerCallbacks,
  ) {}

  /** The rails, added to the scene once. */
  get object(): WalkRails['object'] {
    return this.rails.object;
  }

  /** A new character: its head joint, and no steps counted yet. */
  attach(c: Character): void {
    this.headJoint = headJoint(c);
    this.lastSteps = 0;
  }

  /** The head joint's position into `out` (what the camera frames and follows). */
  head(c: Character, out: Vector3): Vector3 {
    return jointPosition(c, this.headJoint, out);
  }

  /** Shadow, rails, step events, follow camera and status for this frame. */
  update(c: Character, settings: Readonly<ViewerSettings>, look: CharacterLook, lastSolve: SolveResult | null, settled = false): void {
    const head = this.head(c, _head);
    this.stage.followShadow(head.x, head.z);
    const gait = settings.mode === 'walk' ? c.gait : null;
    this.rails.object.visible = gait !== null;
    if (!gait) {
      // A clip played with its feet locked travels: followed as a walk is.
      if (settings.follow && look instanceof SkinnedLook && look.travelling) this.cameraRig.follow(head);
      if (lastSolve) this.statusLine.solve(lastSolve, settled);
      return;
    }
    const s = gait.readState(this.state);
    this.rails.update(s, head);
    if (s.steps !== this.lastSteps) {
      this.lastSteps = s.steps;
      this.callbacks.onStep?.(s.steps);
    }
    if (settings.follow) this.cameraRig.follow(head);
    this.statusLine.walk(s);
  }

  dispose(): void {
    this.rails.dispose();
  }
}
