// Posing with the keyboard only (interactive mode), for people who cannot drag: [ and ] select
// a joint, the arrows move it in the screen plane and PageUp / PageDown in depth, Enter pins
// it, Escape lets go. A moved joint is held by the same goal a pointer drag makes (through
// PointerPosing), so the feet stay planted and the IK follows over the next frames; the hold
// ends when the selection changes, on Escape, or on a mode or character change.

import type { ViewerMode } from './settings.js';
import { Vector3, type Camera } from 'three';
import type { Character } from '../character.js';
import { jointPosition } from './joints.js';
import type { PointerPosing } from './pointer-posing.js';
import type { StatusLine } from './status-line.js';

/** One arrow press moves the selected joint this far (metres, in the screen plane or in depth). */
export const NUDGE_STEP = 0.02;

const _right = new Vector3();
const _up = new Vector3();
const _forward = new Vector3();

/** What keyboard posing reads from its viewer. */
export interface KeyPosingHost {
  readonly character: Character | null;
  readonly settings: { readonly mode: ViewerMode };
}

export class KeyboardPosing {
  /** Where the held joint is being moved to (model space, metres). */
  private readonly target = new Vector3();
  private holding = false;

  constructor(
    private readonly host: KeyPosingHost,
    private readonly posing: PointerPosing,
    private readonly camera: Camera,
    private readonly status: StatusLine,
  ) {}

  /** The selected joint's name, or null. */
  get selected(): string | null {
    const c = this.host.character;
    const j = this.posing.selected;
    return c && j >= 0 && j < c.rig.jointCount ? c.rig.jointNames[j]! : null;
  }

  /** Selects the next (`+1`) or previous (`-1`) joint, in the skeleton's order. */
  select(direction: 1 | -1): void {
    const c = this.posable();
    if (!c) return;
    this.release();
    const n = c.rig.jointCount;
    const from = this.posing.selected;
    this.posing.select(from < 0 ? (direction > 0 ? 0 : n - 1) : (from + direction + n) % n);
    const j = this.posing.selected;
    const pinned = this.posing.pins.has(j) ? ', pinned' : '';
    const root = c.rig.root === c.rig.jointNames[j] ? ', root' : '';
    this.status.set(`selected ${c.rig.jointNames[j]} (${j + 1} of ${n}${pinned}${root}): arrows and PageUp/PageDown move it, Enter pins it`);
  }

  /**
   * Moves the selected joint by (right, up, away) steps of `NUDGE_STEP` in the camera's frame
   * (a pinned joint moves its pin; the root carries the skeleton).
   */
  nudge(right: number, up: number, away: number): void {
    const c = this.posable();
    const j = this.posing.selected;
    if (!c || j < 0) {
      if (c) this.status.set('no joint selected: press ] or [ to select one');
      return;
    }
    this.camera.updateMatrixWorld();
    this.camera.matrixWorld.extractBasis(_right, _up, _forward);
    _forward.negate(); // a camera looks down its −z
    const pin = this.posing.pins.get(j);
    if (!this.holding) {
      jointPosition(c, j, this.target);
      if (pin === undefined && !this.posing.grab(j)) return;
      this.holding = true;
    }
    this.target.addScaledVector(_right, right * NUDGE_STEP).addScaledVector(_up, up * NUDGE_STEP).addScaledVector(_forward, away * NUDGE_STEP);
    if (pin !== undefined) c.rig.setGoalTarget(pin, this.target);
    else this.posing.moveTo(j, this.target);
  }

  /** Pins or unpins the selected joint where it is now. */
  togglePin(): void {
    const c = this.posable();
    const name = this.selected;
    if (!c || name === null) return;
    this.release();
    this.posing.togglePin(name);
  }

  /**
   * Lets go of the selected joint (the pose stays) and clears the selection.
   * @returns false when nothing was selected (the key is then not used: Escape goes on to the page)
   */
  deselect(): boolean {
    if (this.posing.selected < 0) return false;
    this.release();
    this.posing.select(-1);
    this.status.set('no joint selected');
    return true;
  }

  /** Ends the hold of a moved joint (its goal goes, the pose stays; its moves become an undo step). */
  release(): void {
    if (!this.holding) return;
    this.holding = false;
    if (this.posing.held !== null) this.posing.end();
  }

  private posable(): Character | null {
    if (this.host.settings.mode !== 'interactive') return null;
    if (this.holding && this.posing.held === null && this.posing.pins.get(this.posing.selected) === undefined) this.holding = false; // a pointer drag or a rebuild ended it
    return this.host.character;
  }
}
