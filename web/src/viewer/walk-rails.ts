// The walk's rails: the two lines the feet are planned on, drawn as segments ±4 m along the
// walking direction around the head (so they seem endless), just above the floor.

import { BufferGeometry, Float32BufferAttribute, LineBasicMaterial, LineSegments, type Vector3 } from 'three';
import type { GaitState } from '../gait.js';

/** Metres of rail drawn before and after the head. */
const REACH = 4;
/** Metres above the floor (no z-fighting with the grid). */
const LIFT = 0.003;

export class WalkRails {
  readonly object: LineSegments;
  private readonly positions = new Float32Array(12);
  private readonly material = new LineBasicMaterial({ color: 0xffd27a, transparent: true, opacity: 0.75 });

  constructor() {
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new Float32BufferAttribute(this.positions, 3));
    this.object = new LineSegments(geometry, this.material);
    this.object.frustumCulled = false;
  }

  /** Places both rails from the walk's state (read by `Gait.readState`) around `head`. */
  update(s: GaitState, head: Vector3): void {
    const d = s.rails.direction;
    this.place(0, s.rails.left, d[0], d[2], head);
    this.place(1, s.rails.right, d[0], d[2], head);
    this.object.geometry.getAttribute('position').needsUpdate = true;
  }

  dispose(): void {
    this.object.geometry.dispose();
    this.material.dispose();
  }

  private place(k: number, point: readonly number[], dx: number, dz: number, head: Vector3): void {
    const along = (head.x - point[0]!) * dx + (head.z - point[2]!) * dz;
    for (let e = 0; e < 2; e++) {
      const t = along + (e === 0 ? -REACH : REACH);
      const w = 6 * k + 3 * e;
      this.positions[w] = point[0]! + t * dx;
      this.positions[w + 1] = point[1]! + LIFT;
      this.positions[w + 2] = point[2]! + t * dz;
    }
  }
}
