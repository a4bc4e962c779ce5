// What a viewer tells its owner (the app, the element): the callbacks, and the one way its
// feature modules report an error through them.

import type { Character } from '../character.js';
import type { ViewerSettings } from './settings.js';

export interface ViewerCallbacks {
  /** A walk step finished (`steps` completed so far). */
  onStep?(steps: number): void;
  /** A joint was dragged to `target` (model space, metres). */
  onDrag?(joint: string, target: [number, number, number]): void;
  /** A drag of `joint` began (pointer down on it, posing). */
  onDragStart?(joint: string): void;
  /** The drag of `joint` ended (one drag: one undo step). */
  onDragEnd?(joint: string): void;
  /** `joint` became the root (Alt/Ctrl+click or `setRoot`; an undo step). */
  onRoot?(joint: string): void;
  /** The undo history changed (an edit recorded, an undo or a redo): update buttons, autosave. */
  onHistory?(): void;
  /** Something went wrong; the viewer keeps the last good state. */
  onError?(message: string): void;
  /** A completed build-mode edit (one drag, wheel turn, key or button), named by what it did. */
  onBuildEdit?(label: string): void;
  /** The status line changed. */
  onStatus?(text: string): void;
  /**
   * Something the user did or should know (an action's result, a character loaded), not the
   * walk's or solver's running figures: for a polite live region (screen readers).
   */
  onAnnounce?(text: string): void;
  /** A long press on `joint` (touch): show its menu at canvas pixels (x, y). */
  onJointMenu?(joint: string, x: number, y: number, pinned: boolean): void;
  /**
   * The last long press is taken back: its finger had moved or lifted within the press's time,
   * as events that came late (a busy page) show. Close the menu `onJointMenu` opened.
   */
  onJointMenuCancel?(): void;
  /**
   * The selected joint changed (a tap on a joint, [ ] or Esc, a tap on empty space; null: none),
   * or it was pinned, unpinned or made the root: a toolbar shows its Pin and Root buttons.
   */
  onSelect?(joint: string | null): void;
  /** Settings changed from inside (keys). */
  onSettings?(settings: ViewerSettings): void;
  /** The character changed. */
  onCharacter?(character: Character): void;
}

/** The message of anything thrown. */
export function errorMessage(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

/** Reports `e` through `onError` and returns its message. */
export function report(callbacks: ViewerCallbacks, e: unknown): string {
  const message = errorMessage(e);
  callbacks.onError?.(message);
  return message;
}

/**
 * Reports a step that runs every frame (the IK step, the mesh step) once per new message, not
 * once per frame; `ok()` after a good frame, so the same failure later is reported again.
 */
export class FrameErrors {
  private last = '';

  constructor(private readonly callbacks: ViewerCallbacks) {}

  ok(): void {
    this.last = '';
  }

  fail(message: string): void {
    if (message !== this.last) this.callbacks.onError?.(message);
    this.last = message;
  }
}
