// Touch on a viewer's canvas: one finger orbits (or drags a joint, see controls/joint-drag.ts),
// two fingers pinch to zoom and move to pan (OrbitControls' touch map), and `touch-action`
// decides what the page keeps: `none` (the app: the canvas takes every gesture) or `pan-y`
// (an embedded viewer, model-viewer's convention: a vertical swipe on empty space scrolls the
// page, a horizontal one orbits; a finger on a joint or a second finger keeps the page still).

import { TOUCH } from 'three';
import type { Stage } from './stage.js';

/** The `touch-action` values a viewer accepts. */
export const TOUCH_ACTIONS = ['none', 'pan-y', 'pan-x'] as const;
export type TouchActionValue = (typeof TOUCH_ACTIONS)[number];

export class TouchGestures {
  constructor(private readonly stage: Stage, touchAction: TouchActionValue = 'none') {
    stage.controls.touches = { ONE: TOUCH.ROTATE, TWO: TOUCH.DOLLY_PAN };
    this.touchAction = touchAction;
    stage.renderer.domElement.addEventListener('touchstart', this.onTouch, { passive: false });
  }

  /** What the page keeps of a gesture that starts on the canvas. */
  set touchAction(value: TouchActionValue) {
    this.stage.renderer.domElement.style.touchAction = value;
  }

  dispose(): void {
    this.stage.renderer.domElement.removeEventListener('touchstart', this.onTouch);
  }

  /** A second finger: the gesture is a pinch or pan of the viewer, not a page scroll or zoom. */
  private readonly onTouch = (e: TouchEvent): void => {
    if (e.touches.length >= 2 && e.cancelable) e.preventDefault();
  };
}
