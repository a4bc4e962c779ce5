// The camera: orbiting (OrbitControls on the stage), framing a character, the fixed views and
// zoom of the keys, and the walk mode's follow, which drifts the orbit target after the head.

import { Vector3 } from 'three';
import type { Stage } from './stage.js';

const _v = new Vector3();
/** Share of the way to the head the orbit target moves per frame while following. */
const FOLLOW_RATE = 0.08;

export class CameraRig {
  private followRate = FOLLOW_RATE;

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
  }

  /** Puts the camera at (x, y, z) metres from the orbit target. */
  view(x: number, y: number, z: number): void {
    this.stage.camera.position.copy(this.stage.controls.target).add(_v.set(x, y, z));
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
