// Dragging joints with the pointer: picks the joint nearest the cursor on screen (within a few
// pixels of its sphere), then moves a target on the camera-facing plane through that joint.
// The owner turns targets into IK goals; orbiting is switched off while a joint is held.
// Fingers get a larger pick radius, and a finger held still on a joint is a long press (the
// owner's joint menu) instead of a drag; a finger on a joint also keeps the page from scrolling.
// A finger (or pen) lifted before then without moving is a tap (the owner selects the joint; a
// tap on empty space, -1). Tap, drag and long press are decided by the pointer events' own
// times and positions, never by frames: a long press that a busy page's late events prove
// wrong (the finger had moved or lifted in time) is taken back.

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
  /**
   * The plane a drag of `joint` moves on, into `out`; false (or absent): the camera-facing plane
   * through the joint. The builder drags on the axis plane the camera faces.
   */
  dragPlane?(joint: number, camera: Camera, out: Plane): boolean;
  onEnd(joint: number): void;
  /** A finger held still on `joint` (canvas pixels x, y); the drag has ended first. */
  onLongPress?(joint: number, x: number, y: number): void;
  /**
   * The last long press is taken back: events that came late show its finger had moved (a drag,
   * which goes on: `onStart` is called again) or lifted (a tap) within LONG_PRESS_MS.
   */
  onLongPressCancel?(joint: number): void;
  /** A finger or pen lifted where it landed, before a long press: on `joint`, or -1 on empty space. */
  onTap?(joint: number): void;
}

/** How long a finger stays still on a joint to make a long press (ms), and how still (CSS px). */
export const LONG_PRESS_MS = 550;
export const LONG_PRESS_SLOP = 8;

/** A finger's press: where and when (event time, ms) it landed, on which joint (-1: none). */
interface Press {
  pointer: number;
  joint: number;
  x: number;
  y: number;
  time: number;
  /** It moved beyond LONG_PRESS_SLOP: a drag (or an orbit), neither a tap nor a long press. */
  moved: boolean;
  /** The long press has been made (the owner's menu is open). */
  long: boolean;
}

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
  /** The primary finger or pen down now, or null (a mouse never makes one). */
  private press: Press | null = null;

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
    // A second finger is the camera's (pinch, pan), never a second drag, nor a tap of the first.
    if (!e.isPrimary) {
      if (this.press && !this.press.long) this.press.moved = true;
      this.cancelTimer();
      return;
    }
    if (!this.enabled || e.button !== 0) return;
    const [x, y] = this.local(e);
    const touch = e.pointerType === 'touch' || e.pointerType === 'pen';
    this.cancelTimer();
    this.press = null;
    const joint = this.pick(x, y, touch);
    // A finger on empty space orbits (OrbitControls); lifted where it landed, it is a tap.
    if (joint < 0) {
      if (touch && this.handlers.onTap) this.press = { pointer: e.pointerId, joint: -1, x, y, time: e.timeStamp, moved: false, long: false };
      return;
    }
    if (this.handlers.onStart(joint, e) === false) return;
    // Keep OrbitControls (listening on the same canvas) from starting an orbit.
    e.stopImmediatePropagation();
    e.preventDefault();
    this.canvas.setPointerCapture?.(e.pointerId);
    this.grabPlane(joint);
    if (!touch) return;
    this.press = { pointer: e.pointerId, joint, x, y, time: e.timeStamp, moved: false, long: false };
    // The timer only says when to look, and the look waits for the next frame: moves held back
    // by a busy page are dispatched before its callbacks, so `longPress` checks the events seen
    // by then (a late move that still proves it wrong takes it back).
    if (this.handlers.onLongPress) {
      this.pressTimer = window.setTimeout(() => {
        this.pressTimer = 0;
        this.pressFrame = requestAnimationFrame(() => {
          this.pressFrame = 0;
          this.longPress();
        });
      }, LONG_PRESS_MS);
    }
  };

  /** Starts dragging `joint` on the camera-facing plane through it. */
  private grabPlane(joint: number): void {
    this.dragging = joint;
    if (this.handlers.dragPlane?.(joint, this.camera, _plane)) return;
    const p = this.handlers.positions();
    _p.set(p[3 * joint], p[3 * joint + 1], p[3 * joint + 2]);
    this.camera.getWorldDirection(_n);
    _plane.setFromNormalAndCoplanarPoint(_n, _p);
  }

  /**
   * A finger still on its joint since it landed: the drag ends (nothing moved) and the owner
   * opens its menu. Provisional: a move or lift that happened in time but comes later takes it back.
   */
  private longPress(): void {
    this.cancelTimer();
    const press = this.press;
    if (!press || press.moved || press.long || press.joint < 0 || this.dragging !== press.joint) return;
    press.long = true;
    this.dragging = -1;
    this.handlers.onEnd(press.joint);
    this.handlers.onLongPress?.(press.joint, press.x, press.y);
  }

  /** Takes the long press back: the menu closes. */
  private unLongPress(press: Press): void {
    press.long = false;
    this.handlers.onLongPressCancel?.(press.joint);
  }

  private cancelTimer(): void {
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
    const press = this.press;
    if (press && press.pointer === e.pointerId && !press.moved) {
      // When did it first leave the slop? The moves a slow frame coalesced into this one say.
      const moved = this.movedAt(press, e);
      if (moved !== null) {
        // Moved before it was a long press (by the event's own time, however late it came): a drag.
        if (press.long && moved - press.time < LONG_PRESS_MS) {
          this.unLongPress(press);
          if (this.handlers.onStart(press.joint, e) !== false) this.grabPlane(press.joint);
        }
        if (!press.long) {
          press.moved = true;
          this.cancelTimer();
        }
      }
    }
    if (this.dragging < 0) {
      const joint = this.pick(x, y);
      if (joint !== this.hovered) {
        this.hovered = joint;
        this.canvas.style.cursor = joint >= 0 ? 'grab' : '';
        this.handlers.onHover?.(joint);
      }
      return;
    }
    _ndc.set((x / this.canvas.clientWidth) * 2 - 1, 1 - (y / this.canvas.clientHeight) * 2);
    _ray.setFromCamera(_ndc, this.camera);
    if (_ray.ray.intersectPlane(_plane, this.target)) {
      this.canvas.style.cursor = 'grabbing';
      this.handlers.onMove(this.dragging, this.target);
    }
  };

  /** The time of the first of `e`'s (coalesced) moves beyond LONG_PRESS_SLOP from where `press` landed, or null. */
  private movedAt(press: Press, e: PointerEvent): number | null {
    const r = this.canvas.getBoundingClientRect();
    const moves = e.getCoalescedEvents?.() ?? [];
    for (const m of moves.length > 0 ? moves : [e]) {
      if (Math.hypot(m.clientX - r.left - press.x, m.clientY - r.top - press.y) > LONG_PRESS_SLOP) return m.timeStamp;
    }
    return null;
  }

  private readonly up = (e: PointerEvent): void => {
    const press = this.press && this.press.pointer === e.pointerId ? this.press : null;
    const ours = this.dragging >= 0 || (press !== null && press.joint >= 0);
    if (press) {
      this.press = null;
      this.cancelTimer();
    }
    // Still where it landed: held for LONG_PRESS_MS (by the events' times) a long press, else a tap.
    const still = press !== null && !press.moved && e.type === 'pointerup';
    const held = still && e.timeStamp - press.time >= LONG_PRESS_MS;
    if (still && held && !press.long && press.joint >= 0 && this.handlers.onLongPress) {
      this.press = press; // the timer came late: the lift's time decides
      this.longPress();
      this.press = null;
    } else if (still && !held && press.long) this.unLongPress(press); // lifted in time: a tap
    if (this.dragging >= 0) {
      const joint = this.dragging;
      this.dragging = -1;
      this.canvas.style.cursor = this.hovered >= 0 ? 'grab' : '';
      this.handlers.onEnd(joint);
    }
    if (ours) this.canvas.releasePointerCapture?.(e.pointerId);
    if (still && !held && this.enabled) this.handlers.onTap?.(press.joint);
  };

  private readonly leave = (): void => {
    if (this.dragging < 0 && this.hovered >= 0) {
      this.hovered = -1;
      this.canvas.style.cursor = '';
      this.handlers.onHover?.(-1);
    }
  };

  dispose(): void {
    this.cancelTimer();
    this.canvas.removeEventListener('touchstart', this.touchStart);
    this.canvas.removeEventListener('pointerdown', this.down, { capture: true });
    this.canvas.removeEventListener('pointermove', this.move);
    this.canvas.removeEventListener('pointerup', this.up);
    this.canvas.removeEventListener('pointercancel', this.up);
    this.canvas.removeEventListener('pointerleave', this.leave);
  }
}
