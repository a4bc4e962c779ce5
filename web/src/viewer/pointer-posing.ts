// Posing with the pointer (interactive mode): dragging a joint moves an IK goal (or, for the
// root, the whole skeleton), Shift+click pins a joint where it is, Alt/Ctrl+click makes it the
// root. Owns the pins and the drag goal, and colours the skeleton's joints by their state.
// A long press (touch) asks the owner for the joint's menu; a tap (touch, pen) selects the
// joint (a tap on empty space lets go of it), the selection keyboard posing (keyboard-posing.ts)
// also makes with [ ], which grabs and moves joints through the same goals (`grab`, `moveTo`).

import { Vector3, type Camera } from 'three';
import type { Character } from '../character.js';
import { defaultChain } from '../gltf/imported-character.js';
import { JointDrag } from '../controls/joint-drag.js';
import type { SkeletonView } from '../render/skeleton-view.js';
import { report, type ViewerCallbacks } from './callbacks.js';
import { chainFor } from './chain-reach.js';
import { jointPosition } from './joints.js';
import type { ViewerSettings } from './settings.js';
import type { StatusLine } from './status-line.js';

const EMPTY = new Float32Array(0);
const _p = new Vector3();

/** What posing reads from its viewer. */
export interface PosingHost {
  readonly character: Character | null;
  readonly settings: Readonly<Pick<ViewerSettings, 'mode' | 'naturalPosing' | 'plantFeet' | 'chainLength'>>;
}

export class PointerPosing {
  /** Joints pinned by the user (indices), each held by a goal (its index). */
  readonly pins = new Map<number, number>();
  private readonly drag: JointDrag;
  /** The goal of the joint being dragged (-1: none, or the root, which moves by translation). */
  private dragGoal = -1;
  /** Its chain length (bones; 0: to the root), and whether it is the character's default (which grows to reach). */
  private dragChain = 0;
  private growChain = false;
  /** The joint being dragged (its name), or null. */
  private dragged: string | null = null;
  /** The joint selected for keyboard posing (-1: none). */
  selected = -1;
  /** Goals holding the feet where they were while another joint is dragged. */
  private readonly plantGoals: number[] = [];

  constructor(
    canvas: HTMLElement,
    camera: Camera,
    private readonly skeleton: SkeletonView,
    private readonly host: PosingHost,
    private readonly status: StatusLine,
    private readonly callbacks: ViewerCallbacks,
  ) {
    this.drag = new JointDrag(canvas, camera, {
      positions: () => this.posable()?.rig.positions() ?? EMPTY,
      onHover: (j) => this.refresh(j),
      onStart: (j, e) => this.start(j, e),
      onMove: (j, target) => this.moveTo(j, target),
      onEnd: () => this.end(),
      onLongPress: (j, x, y) => {
        const c = this.posable();
        if (c) this.callbacks.onJointMenu?.(c.rig.jointNames[j]!, x, y, this.pins.has(j));
      },
      onLongPressCancel: () => this.callbacks.onJointMenuCancel?.(),
      onTap: (j) => this.tap(j),
    });
  }

  /** Selects joint `j` (-1: none), coloured as selected; the owner hears of it (`onSelect`). */
  select(j: number): void {
    const c = this.host.character;
    this.selected = c && j >= 0 && j < c.rig.jointCount ? j : -1;
    this.refresh();
    this.notifySelection();
  }

  /** A tap (finger, pen) on joint `j` selects it; on empty space (-1) lets go of the selection. */
  private tap(j: number): void {
    const c = this.posable();
    if (!c || (j < 0 && this.selected < 0)) return;
    this.select(j);
    if (j < 0) {
      this.status.set('no joint selected');
      return;
    }
    const name = c.rig.jointNames[j]!;
    const state = this.pins.has(j) ? ' (pinned)' : c.rig.root === name ? ' (root)' : '';
    this.status.set(`selected ${name}${state}: the toolbar's Pin and Root act on it; tap empty space to let go`);
  }

  /** Tells the owner the selection (or its pin or root) changed. */
  private notifySelection(): void {
    const c = this.host.character;
    this.callbacks.onSelect?.(c && this.selected >= 0 && this.selected < c.rig.jointCount ? c.rig.jointNames[this.selected]! : null);
  }

  /** Pointer posing on or off (keys and orbiting are switched elsewhere). */
  set enabled(on: boolean) {
    this.drag.enabled = on;
  }

  /** A new character: no pins, no drag, every joint in its plain state. */
  attach(): void {
    const had = this.selected >= 0;
    this.pins.clear();
    this.dragGoal = -1;
    this.dragged = null;
    this.selected = -1;
    this.plantGoals.length = 0;
    this.skeleton.clearStates();
    this.applyMobility();
    this.refresh(-1);
    if (had) this.notifySelection();
  }

  /**
   * Natural posing in interactive mode: each bone's mobility the inverse of the joints it
   * carries from the root (so a drag moves the nearest joints first); uniform otherwise (the
   * walk's moves are made with uniform mobility).
   */
  applyMobility(): void {
    const c = this.host.character;
    if (!c) return;
    try {
      const natural = this.host.settings.naturalPosing && this.host.settings.mode === 'interactive';
      c.rig.setMobility(natural ? c.rig.naturalMobility() : new Float64Array(c.rig.boneCount).fill(1));
    } catch (e) {
      report(this.callbacks, e);
    }
  }

  /** Pins (or unpins) a joint where it is now. */
  pinJoint(name: string, on = true): void {
    const c = this.require();
    const j = c.rig.jointIndex(name);
    const existing = this.pins.get(j);
    if (existing !== undefined) {
      c.rig.removeGoal(existing);
      this.pins.delete(j);
    }
    if (on) {
      const p = jointPosition(c, j, _p);
      this.pins.set(j, c.rig.setGoal(name, [p.x, p.y, p.z], { weight: 4 }));
    }
    this.refresh();
    this.status.set(on ? `pinned ${name}` : `unpinned ${name}`);
    if (j === this.selected) this.notifySelection();
  }

  togglePin(name: string): void {
    const j = this.require().rig.jointIndex(name);
    this.pinJoint(name, !this.pins.has(j));
  }

  /** Makes `name` the root: the fixed point of every IK motion. */
  setRoot(name: string): void {
    this.require().rig.setRoot(name);
    this.applyMobility(); // what each bone carries depends on the root
    this.refresh();
    this.status.set(`root: ${name}`);
    this.callbacks.onRoot?.(name);
    if (this.selected >= 0) this.notifySelection();
  }

  /** Lets go of a dragged joint (its goal goes; the pose stays). */
  end(): void {
    if (this.dragGoal >= 0 && this.host.character) {
      try {
        this.host.character.rig.removeGoal(this.dragGoal);
      } catch {
        /* the goal went with a rebuilt character */
      }
    }
    this.dragGoal = -1;
    this.releaseFeet();
    this.refresh();
    const dragged = this.dragged;
    this.dragged = null;
    if (dragged !== null) this.callbacks.onDragEnd?.(dragged);
  }

  /** Colours each joint: dragged, pinned, root, hovered or plain. */
  refresh(hovered = this.drag.hovered): void {
    const c = this.host.character;
    if (!c) return;
    const root = c.rig.jointIndex(c.rig.root);
    for (let j = 0; j < c.rig.jointCount; j++) {
      const state = j === this.drag.dragging ? 'dragged' : j === this.selected ? 'selected' : this.pins.has(j) ? 'pinned' : j === root ? 'root' : j === hovered ? 'hovered' : 'normal';
      this.skeleton.setState(j, state);
    }
  }

  dispose(): void {
    this.drag.dispose();
  }

  /** The character, when it may be posed (interactive mode). */
  private posable(): Character | null {
    return this.host.settings.mode === 'interactive' ? this.host.character : null;
  }

  private require(): Character {
    const c = this.host.character;
    if (!c) throw new Error('no character is loaded');
    return c;
  }

  private start(j: number, e: PointerEvent): boolean {
    const c = this.posable();
    if (!c) return false;
    const name = c.rig.jointNames[j]!;
    if (e.shiftKey) {
      this.togglePin(name);
      return false;
    }
    if (e.altKey || e.ctrlKey || e.metaKey) {
      this.setRoot(name);
      return false;
    }
    this.grab(j);
    return true;
  }

  /**
   * Takes hold of joint `j` as a drag does (a goal where it is, the feet planted; the root
   * takes none: moving it translates the skeleton); `moveTo` moves it, `end` lets go.
   * @returns false when the character may not be posed now (walk mode, none loaded)
   */
  grab(j: number): boolean {
    const c = this.posable();
    if (!c) return false;
    const name = c.rig.jointNames[j]!;
    if (c.rig.root !== name) {
      this.plantFeet(c, name); // before reading the joint: it reuses the same scratch vector
      const p = jointPosition(c, j, _p);
      // Chain length 0 = the character's default (an imported limb's bones, else all), which
      // grows when a target lies beyond its reach (moveTo).
      this.growChain = this.host.settings.chainLength === 0;
      this.dragChain = this.host.settings.chainLength || defaultChain(c.document, name);
      this.dragGoal = c.rig.setGoal(name, [p.x, p.y, p.z], { chain: this.dragChain });
    }
    this.dragged = name;
    this.refresh(j);
    this.callbacks.onDragStart?.(name);
    return true;
  }

  /** A pointer is dragging a joint now (not the keyboard's hold). */
  get dragging(): boolean {
    return this.drag.dragging >= 0;
  }

  /** The joint held now (by the pointer or the keyboard), or null. */
  get held(): string | null {
    return this.dragged;
  }

  /** Holds the gait's feet (not the dragged one, the root or a pinned one) where they are. */
  private plantFeet(c: Character, dragged: string): void {
    const gait = c.document.gait;
    if (!this.host.settings.plantFeet || !gait) return;
    for (const foot of [gait.leftFoot, gait.rightFoot]) {
      const j = c.rig.jointIndex(foot);
      if (foot === dragged || foot === c.rig.root || this.pins.has(j)) continue;
      const p = jointPosition(c, j, _p);
      this.plantGoals.push(c.rig.setGoal(foot, [p.x, p.y, p.z], { weight: 4 }));
    }
  }

  private releaseFeet(): void {
    for (const id of this.plantGoals) {
      try {
        this.host.character?.rig.removeGoal(id);
      } catch {
        /* the goal went with a rebuilt character */
      }
    }
    this.plantGoals.length = 0;
  }

  /** Moves held joint `j`'s goal (or, for the root, the skeleton) to `target` (model space, metres). */
  moveTo(j: number, target: Vector3): void {
    const c = this.host.character;
    if (!c) return;
    const name = c.rig.jointNames[j]!;
    try {
      if (c.rig.root === name) {
        // The root is the fixed point of IK: dragging it carries the whole skeleton.
        const p = jointPosition(c, j, _p);
        c.rig.translate([target.x - p.x, target.y - p.y, target.z - p.z]);
      } else if (this.dragGoal >= 0) {
        const chain = this.growChain ? chainFor(c, j, this.dragChain, target) : this.dragChain;
        if (chain !== this.dragChain) {
          c.rig.removeGoal(this.dragGoal);
          this.dragGoal = c.rig.setGoal(name, [target.x, target.y, target.z], { chain });
          this.dragChain = chain;
        } else {
          c.rig.setGoalTarget(this.dragGoal, target);
        }
      }
      this.callbacks.onDrag?.(name, [target.x, target.y, target.z]);
    } catch (e) {
      report(this.callbacks, e);
    }
  }
}
