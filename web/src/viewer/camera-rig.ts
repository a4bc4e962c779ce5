// The camera: orbiting (OrbitControls on the stage), framing a character, the fixed views and
// zoom of the keys, and the walk mode's follow, which drifts the orbit target after the head.

import { Vector3, type Box3 } from 'three';
import type { Stage } from './stage.js';

const _v = new Vector3();
const _c = new Vector3();
const _s = new Vector3();
/** Share of the way to the head the orbit target moves per frame while following. */
const FOLLOW_RATE = 0.08;

export class CameraRig {
  private followRate = FOLLOW_RATE;
  /** The camera's distance from the orbit target when the character was last framed (0: never). */
  private framedDistance = 0;

  constructor(private readonly stage: Stage) {}

  /** Reduced motion: the orbit stops when the pointer does and the follow keeps up at once. */
  set reducedMotion(on: boolean) {
    this.stage.controls.enableDamping = !on;
    this.followRate = on ? 1 : FOLLOW_RATE;
  }

  /** Orbiting by pointer on or off. */
  set enabled(on: boolean) {
    this.stage.controls.enabled = on;
  }

  /**
   * Frames a character whose head is at `head` (or the empty stage when null) and whose joints
   * span `size` metres at most (the view backs off for characters larger than the built-in ones,
   * about 1 m).
   */
  frame(head: Vector3 | null, size = 1): void {
    const { camera, controls } = this.stage;
    if (head) controls.target.set(head.x, Math.max(0.35, head.y * 0.55), head.z);
    else controls.target.set(0, 0.35, 0);
    camera.position.copy(controls.target).add(_v.set(1.5, 0.75, 2.1).multiplyScalar(Math.max(1, size)));
    controls.update();
    this.framedDistance = camera.position.distanceTo(controls.target);
  }

  /**
   * Frames a character as `frame` does, backed off and re-aimed so that `box` (what it draws,
   * world metres) fits in the view with a margin: a head mesh above the top joint, a tail
   * beyond the last joint, stay in view.
   */
  frameBox(head: Vector3 | null, size: number, box: Box3): void {
    this.frame(head, size);
    if (box.isEmpty() || !Number.isFinite(box.min.x + box.min.y + box.min.z + box.max.x + box.max.y + box.max.z)) return;
    const { camera, controls } = this.stage;
    const centre = box.getCenter(_c);
    const radius = 0.5 * box.getSize(_s).length();
    // The sphere round the box fits the narrower of the two fields of view, 10 % to spare.
    const vertical = (camera.fov * Math.PI) / 360;
    const horizontal = Math.atan(Math.tan(vertical) * this.stage.freeAspect);
    const fit = (1.1 * radius) / Math.sin(Math.min(vertical, horizontal));
    const offset = _v.copy(camera.position).sub(controls.target);
    const distance = Math.max(offset.length(), fit);
    // Aimed at the box's middle (the framing's own target is below a tall head, and at the head
    // of a long body: a fox seen side on reached past the view's edge).
    controls.target.set(centre.x, Math.max(controls.target.y, centre.y), centre.z);
    camera.position.copy(controls.target).add(offset.setLength(distance));
    controls.update();
    this.framedDistance = distance;
  }

  /**
   * Puts the camera at (x, y, z) metres from the orbit target, or farther along that direction
   * when the character's framing stood farther back (a tall character stays whole in the fixed views).
   */
  view(x: number, y: number, z: number): void {
    _v.set(x, y, z);
    _v.setLength(Math.max(_v.length(), this.framedDistance));
    this.stage.camera.position.copy(this.stage.controls.target).add(_v);
  }

  /** Moves the camera towards the orbit target (`factor` < 1) or away from it. */
  zoom(factor: number): void {
    const target = this.stage.controls.target;
    this.stage.camera.position.sub(target).multiplyScalar(factor).add(target);
  }

  /** One frame of following: target and camera move a share of the way to above `head`. */
  follow(head: Vector3): void {
    const target = this.stage.controls.target;
    _v.set(head.x, target.y, head.z).sub(target).multiplyScalar(this.followRate);
    target.add(_v);
    this.stage.camera.position.add(_v);
  }
}
