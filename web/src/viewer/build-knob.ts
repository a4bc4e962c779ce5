// The size knob of the selected ball in build mode: pressing near it and dragging sets the
// ball's radius (the distance from the joint to the pointer on the camera-facing plane through
// the joint is the ball's surface radius). Listens before the joint dragging does, so a press
// on the knob never grows a bone or orbits the camera.

import { Plane, Raycaster, Vector2, Vector3, type Camera } from 'three';
import { surfaceRadius, type BuildHandles } from './build-handles.js';

const _p = new Vector3();
const _hit = new Vector3();
const _n = new Vector3();
const _ndc = new Vector2();
const _ray = new Raycaster();
/** How near the knob (CSS pixels) a press grabs it. */
const PICK = 12;

export interface BuildKnobHost {
  /** The joint whose ball may be sized now (the selection in build mode), or null. */
  selected(): string | null;
  /** The body's iso value (the surface radius of a ball depends on it). */
  iso(): number;
  /** A new support radius for `name`'s ball; `final` once, when the drag ends with a change. */
  size(name: string, radius: number, final: boolean): void;
}

export class BuildKnob {
  private sizing: { pointer: number; name: string; changed: boolean } | null = null;
  private readonly plane = new Plane();
  private readonly center = new Vector3();

  constructor(private readonly canvas: HTMLElement, private readonly camera: Camera, private readonly handles: BuildHandles, private readonly host: BuildKnobHost) {
    canvas.addEventListener('pointerdown', this.down, { capture: true });
    canvas.addEventListener('pointermove', this.move);
    canvas.addEventListener('pointerup', this.up);
    canvas.addEventListener('pointercancel', this.up);
  }
  /** A pointer is sizing a ball now. */
  get dragging(): boolean {
    return this.sizing !== null;
  }


  /** The knob on the canvas (CSS pixels), or null when no ball is selected. */
  screenPosition(): [number, number] | null {
    const k = this.handles.knobPosition;
    if (this.host.selected() === null || Number.isNaN(k.x)) return null;
    _p.copy(k).project(this.camera);
    return [((_p.x + 1) / 2) * this.canvas.clientWidth, ((1 - _p.y) / 2) * this.canvas.clientHeight];
  }

  private local(e: PointerEvent): [number, number] {
    const r = this.canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  }

  private near(e: PointerEvent): boolean {
    const k = this.screenPosition();
    const [x, y] = this.local(e);
    return k !== null && Math.hypot(k[0] - x, k[1] - y) <= PICK;
  }

  private readonly down = (e: PointerEvent): void => {
    const name = this.host.selected();
    if (e.button !== 0 || name === null || !this.near(e)) return;
    e.stopImmediatePropagation();
    e.preventDefault();
    this.canvas.setPointerCapture?.(e.pointerId);
    this.sizing = { pointer: e.pointerId, name, changed: false };
    this.handles.selectedCenter(this.center);
    this.camera.getWorldDirection(_n);
    this.plane.setFromNormalAndCoplanarPoint(_n, this.center);
  };

  private readonly move = (e: PointerEvent): void => {
    const s = this.sizing;
    if (!s || e.pointerId !== s.pointer) {
      if (!s && this.near(e)) this.canvas.style.cursor = 'ew-resize';
      return;
    }
    const [x, y] = this.local(e);
    _ndc.set((x / this.canvas.clientWidth) * 2 - 1, 1 - (y / this.canvas.clientHeight) * 2);
    _ray.setFromCamera(_ndc, this.camera);
    if (!_ray.ray.intersectPlane(this.plane, _hit)) return;
    s.changed = true;
    this.host.size(s.name, _hit.distanceTo(this.center) / surfaceRadius(1, this.host.iso()), false);
  };

  private readonly up = (e: PointerEvent): void => {
    const s = this.sizing;
    if (!s || e.pointerId !== s.pointer) return;
    this.sizing = null;
    this.canvas.releasePointerCapture?.(e.pointerId);
    if (s.changed) this.host.size(s.name, 0, true);
  };

  dispose(): void {
    this.canvas.removeEventListener('pointerdown', this.down, { capture: true });
    this.canvas.removeEventListener('pointermove', this.move);
    this.canvas.removeEventListener('pointerup', this.up);
    this.canvas.removeEventListener('pointercancel', this.up);
  }
}
