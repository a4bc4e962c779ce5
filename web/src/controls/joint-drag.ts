// Dragging joints with the pointer: picks the joint nearest the cursor on screen (within a few
// pixels of its sphere), then moves a target on the camera-facing plane through that joint.
// The owner turns targets into IK goals; orbiting is switched off while a joint is held.
// Fingers get a larger pick radius, and a finger held still on a joint is a long press (the
// owner's joint menu) instead of a drag; a finger on a joint also keeps the page from scrolling.

import { Camera, Plane, Raycaster, Vector2, Vector3 } from 'three';

const _ndc = new Vector2();
const _p = new Vector3();
const _n = new Vector3();
const _ray = new Raycaster();
const _plane = new Plane();

export interface JointDragHandlers {
  /** Joint positions (x, y, z per joint), read at pointer events. */
  positions(): Float32Array;
  /** Hover changed (-1: none). */
  onHover?(joint: number): void;
  /** A drag started on `joint`; return false to refuse it. */
  onStart(joint: number, event: PointerEvent): boolean | void;
  /** The dragged joint's target moved (model space, metres). */
  onMove(joint: number, target: Vector3): void;
  onEnd(joint: number): void;
  /** A finger held still on `joint` (canvas pixels x, y); the drag has ended first. */
  onLongPress?(joint: number, x: number, y: number): void;
}

/** How long a finger stays still on a joint to make a long press (ms), and how still (CSS px). */
export const LONG_PRESS_MS = 550;
const LONG_PRESS_SLOP = 8;

/** Projects joint `i` to canvas pixels; returns the depth-free distance to (x, y). */
function screenDistance(camera: Camera, canvas: HTMLElement, p: Float32Array, i: number, x: number, y: number): number {
  _p.set(p[3 * i], p[3 * i + 1], p[3 * i + 2]).project(camera);
  if (_p.z < -1 || _p.z > 1) return Infinity;
  const sx = ((_p.x + 1) / 2) * canvas.clientWidth;
  const sy = ((1 - _p.y) / 2) * canvas.clientHeight;
  return Math.hypot(sx - x, sy - y);
}

/** Attaches joint dragging to `canvas`; call `dispose()` to remove the listeners. */
export class JointDrag {
  /** Pick radius in CSS pixels (mouse); fingers and pens get `touchPickRadius`. */
  pickRadius = 14;
  touchPickRadius = 30;
  hovered = -1;
  dragging = -1;
  enabled = true;
  private readonly target = new Vector3();
  private pressTimer = 0;
  private pressFrame = 0;
  /** When the finger of a possible long press landed (event time, ms). */
  private pressStart = 0;
  private readonly pressAt: [number, number] = [0, 0];

  constructor(private readonly canvas: HTMLElement, private camera: Camera, private readonly handlers: JointDragHandlers) {
    canvas.addEventListener('pointerdown', this.down, { capture: true });
    canvas.addEventListener('pointermove', this.move);
    canvas.addEventListener('pointerup', this.up);
    canvas.addEventListener('pointercancel', this.up);
    canvas.addEventListener('pointerleave', this.leave);
    canvas.addEventListener('touchstart', this.touchStart, { passive: false });
  }

  setCamera(camera: Camera): void {
    this.camera = camera;
  }

  /** The joint under canvas pixel (x, y), or -1; `touch`: a finger's larger radius. */
  pick(x: number, y: number, touch = false): number {
    const p = this.handlers.positions();
    let best = -1;
    let bestD = touch ? this.touchPickRadius : this.pickRadius;
    for (let i = 0; i < p.length / 3; i++) {
      const d = screenDistance(this.camera, this.canvas, p, i, x, y);
      if (d < bestD) {
        bestD = d;
        best = i;
      }
    }
    return best;
  }

  private local(e: PointerEvent): [number, number] {
    const r = this.canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  }

  private readonly down = (e: PointerEvent): void => {
    // A second finger is the camera's (pinch, pan), never a second drag.
    if (!this.enabled || e.button !== 0 || !e.isPrimary) return;
    const [x, y] = this.local(e);
    const touch = e.pointerType === 'touch' || e.pointerType === 'pen';
    const joint = this.pick(x, y, touch);
    if (joint < 0) return;
    if (this.handlers.onStart(joint, e) === false) return;
    // Keep OrbitControls (listening on the same canvas) from starting an orbit.
    e.stopImmediatePropagation();
    e.preventDefault();
    this.canvas.setPointerCapture?.(e.pointerId);
    this.dragging = joint;
    const p = this.handlers.positions();
    _p.set(p[3 * joint], p[3 * joint + 1], p[3 * joint + 2]);
    this.camera.getWorldDirection(_n);
    _plane.setFromNormalAndCoplanarPoint(_n, _p);
    if (touch && this.handlers.onLongPress) {
      this.pressAt[0] = x;
      this.pressAt[1] = y;
      this.pressStart = e.timeStamp;
      const id = e.pointerId;
      // Decided at the next frame: moves held back by a busy frame are dispatched before its
      // callbacks, so a finger that moved in time is a drag, not a long press.
      this.pressTimer = window.setTimeout(() => {
        this.pressFrame = requestAnimationFrame(() => {
          this.pressFrame = 0;
          if (this.pressTimer) this.longPress(joint, id);
        });
      }, LONG_PRESS_MS);
    }
  };

  /** A finger still on its joint: the drag ends (nothing moved) and the owner opens its menu. */
  private longPress(joint: number, pointerId: number): void {
    this.cancelPress();
    if (this.dragging !== joint) return;
    this.dragging = -1;
    this.canvas.releasePointerCapture?.(pointerId);
    this.handlers.onEnd(joint);
    this.handlers.onLongPress?.(joint, this.pressAt[0], this.pressAt[1]);
  }

  private cancelPress(): void {
    if (this.pressTimer) clearTimeout(this.pressTimer);
    if (this.pressFrame) cancelAnimationFrame(this.pressFrame);
    this.pressTimer = 0;
    this.pressFrame = 0;
  }

  /** A finger that landed on a joint drags it: the page must not scroll under it. */
  private readonly touchStart = (e: TouchEvent): void => {
    if (this.dragging >= 0 && e.cancelable) e.preventDefault();
  };

  private readonly move = (e: PointerEvent): void => {
    if (!this.enabled) return;
    const [x, y] = this.local(e);
    if (this.dragging < 0) {
      const joint = this.pick(x, y);
      if (joint !== this.hovered) {
        this.hovered = joint;
        this.canvas.style.cursor = joint >= 0 ? 'grab' : '';
        this.handlers.onHover?.(joint);
      }
      return;
    }
    if (this.pressTimer && Math.hypot(x - this.pressAt[0], y - this.pressAt[1]) > LONG_PRESS_SLOP) this.cancelPress();
    _ndc.set((x / this.canvas.clientWidth) * 2 - 1, 1 - (y / this.canvas.clientHeight) * 2);
    _ray.setFromCamera(_ndc, this.camera);
    if (_ray.ray.intersectPlane(_plane, this.target)) {
      this.canvas.style.cursor = 'grabbing';
      this.handlers.onMove(this.dragging, this.target);
    }
  };

  private readonly up = (e: PointerEvent): void => {
    // A busy frame can delay the timer past the finger's lift: the events' own times decide.
    const long = this.pressTimer !== 0 && e.type === 'pointerup' && e.timeStamp - this.pressStart >= LONG_PRESS_MS;
    this.cancelPress();
    if (long && this.dragging >= 0) {
      this.longPress(this.dragging, e.pointerId);
      return;
    }
    if (this.dragging < 0) return;
    const joint = this.dragging;
    this.dragging = -1;
    this.canvas.releasePointerCapture?.(e.pointerId);
    this.canvas.style.cursor = this.hovered >= 0 ? 'grab' : '';
    this.handlers.onEnd(joint);
  };

  private readonly leave = (): void => {
    if (this.dragging < 0 && this.hovered >= 0) {
      this.hovered = -1;
      this.canvas.style.cursor = '';
      this.handlers.onHover?.(-1);
    }
  };

  dispose(): void {
    this.cancelPress();
    this.canvas.removeEventListener('touchstart', this.touchStart);
    this.canvas.removeEventListener('pointerdown', this.down, { capture: true });
    this.canvas.removeEventListener('pointermove', this.move);
    this.canvas.removeEventListener('pointerup', this.up);
    this.canvas.removeEventListener('pointercancel', this.up);
    this.canvas.removeEventListener('pointerleave', this.leave);
  }
}
