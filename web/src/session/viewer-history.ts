// Undo and redo for a viewer: takes a viewer's state (document, pose, root, keyframes) into the
// History at each completed edit (a drag's end, a root change, a reset, a loaded character, a
// saved keyframe, a builder edit through `commit`), and puts a recorded state back. Restoring a
// state whose document differs goes through `setCharacter`, then the root and the pose; pins
// stay on their joints, re-placed where the restored pose puts them. Walking is not an edit.
// Undo and redo during a pointer drag are ignored (the dragged joint stays under the finger);
// a joint held by the keys is let go first, so its moves are the step undone.

import type { Character, CharacterDocument } from '../character.js';
import type { ViewerCallbacks } from '../viewer/callbacks.js';
import type { ViewerSettings } from '../viewer/settings.js';
import { History, type HistoryLimits, type HistoryStep, type SessionState } from './history.js';

/** What the history reads and restores on its viewer. */
export interface HistoryHost {
  readonly character: Character | null;
  readonly settings: ViewerSettings;
  readonly pins: Map<number, number>;
  setCharacter(doc: CharacterDocument | string): Character;
  /** As setCharacter, the camera left where it is (the builder's edits). */
  rebuild(doc: CharacterDocument | string): Character;
  setRoot(name: string): void;
  setPose(rotations: ArrayLike<number>, rootPosition: [number, number, number]): void;
  pinJoint(name: string, on?: boolean): void;
  /**
   * Before an undo or redo: ends what may end first (a joint held by the keys); false while a
   * pointer drag is under way, whose joint must not jump under the finger (the undo waits).
   */
  settleForUndo(): boolean;
}

/** Saved keyframes the history keeps with each state (the app's `PoseTimeline` fits). */
export interface KeyframeStore {
  readonly count: number;
  keyframe(i: number): Float32Array;
  add(positions: ArrayLike<number>, jointNames: readonly string[]): number;
  clear(): void;
}

/** The state of `character` (and `keyframes`) now, copied. */
export function captureState(character: Character, keyframes: KeyframeStore | null): SessionState {
  const rig = character.rig;
  const p = rig.positions();
  const r = rig.jointIndex(rig.root);
  return {
    document: JSON.stringify(character.document),
    pose: { root: rig.root, rootPosition: [p[3 * r]!, p[3 * r + 1]!, p[3 * r + 2]!], rotations: rig.boneRotations().slice() },
    keyframes: keyframes ? Array.from({ length: keyframes.count }, (_, i) => keyframes.keyframe(i)) : [],
  };
}

export class ViewerHistory {
  readonly history: History;
  /** The keyframes kept with each state (set by the owner that has a timeline). */
  keyframes: KeyframeStore | null = null;
  /**
   * The viewer's callbacks for pointer posing, with the end of a drag and a root change made
   * steps (the owner's own callbacks still run; later changes to them are seen).
   */
  readonly posingCallbacks: ViewerCallbacks;
  private restoring = false;

  constructor(private readonly host: HistoryHost, private readonly callbacks: ViewerCallbacks, limits?: Partial<HistoryLimits>) {
    this.history = new History(limits);
    this.posingCallbacks = Object.create(callbacks, {
      onDragEnd: { value: (joint: string) => { this.commit(`drag ${joint}`); callbacks.onDragEnd?.(joint); } },
      onRoot: { value: (joint: string) => { this.commit(`root ${joint}`); callbacks.onRoot?.(joint); } },
    }) as ViewerCallbacks;
  }

  get canUndo(): boolean {
    return this.history.canUndo;
  }

  get canRedo(): boolean {
    return this.history.canRedo;
  }

  /** The viewer's state now (null without a character). */
  capture(): SessionState | null {
    const c = this.host.character;
    return c ? captureState(c, this.keyframes) : null;
  }

  /**
   * Records the viewer's state after the edit `label` (the first one starts the history);
   * nothing while a state is being restored, nor when nothing changed. Returns true when a
   * step was recorded.
   */
  commit(label: string): boolean {
    if (this.restoring) return false;
    const state = this.capture();
    if (!state) return false;
    const pushed = this.history.push(state, label);
    if (pushed) this.callbacks.onHistory?.();
    return pushed;
  }

  /** Starts a new history from the viewer's state (e.g. an imported glTF, whose look no document rebuilds). */
  restart(label: string): void {
    const state = this.capture();
    if (state) this.history.reset(state, label);
    this.callbacks.onHistory?.();
  }

  /** Puts back the state before the last edit; false when there is none. */
  undo(): boolean {
    return this.settled('undo') && this.go(this.history.undo(), 'undo');
  }

  /** Puts back the state the last undo took away; false when there is none. */
  redo(): boolean {
    return this.settled('redo') && this.go(this.history.redo(), 'redo');
  }

  /** False (said in the status) while the host is not ready for an undo or redo: a drag is on. */
  private settled(verb: string): boolean {
    if (this.host.settleForUndo()) return true;
    this.callbacks.onStatus?.(`${verb} waits until the drag ends`);
    return false;
  }

  private go(step: HistoryStep | null, verb: string): boolean {
    if (!step) return false;
    // The label of what was undone is the step after the new cursor; of what was redone, this one.
    const label = verb === 'undo' ? (this.history.at(-1)?.label ?? '') : step.label;
    this.restore(step);
    this.callbacks.onStatus?.(`${verb}: ${label}`);
    this.callbacks.onHistory?.();
    return true;
  }

  /** Shows `state`: its document (only when it differs), root, pose, keyframes. */
  restore(state: SessionState): void {
    this.restoring = true;
    try {
      const host = this.host;
      let c = host.character;
      if (!c || JSON.stringify(c.document) !== state.document) {
        // Undoing a build edit keeps the builder's camera; another character is framed.
        c = host.settings.mode === 'build' ? host.rebuild(state.document) : host.setCharacter(state.document);
      }
      const pinned = [...host.pins.keys()].map((j) => c!.rig.jointNames[j]!);
      for (const name of pinned) host.pinJoint(name, false);
      if (c.gait && host.settings.mode === 'walk') {
        c.gait.setWalking(false);
        c.gait.finish();
      }
      if (c.rig.root !== state.pose.root) host.setRoot(state.pose.root);
      host.setPose(state.pose.rotations, state.pose.rootPosition);
      for (const name of pinned) host.pinJoint(name, true);
      this.restoreKeyframes(c, state.keyframes);
    } finally {
      this.restoring = false;
    }
  }

  private restoreKeyframes(c: Character, frames: readonly Float32Array[]): void {
    const store = this.keyframes;
    if (!store) return;
    const same = store.count === frames.length && frames.every((f, i) => store.keyframe(i).every((v, k) => v === f[k]));
    if (same) return;
    store.clear();
    for (const f of frames) store.add(f, c.rig.jointNames);
  }
}
