// What the builder shows over the body: each joint's ball as a see-through sphere of the size
// it would have alone (its surface radius), the selected one brighter, so the balls can be
// grabbed, sized and counted even inside the blended body. Rebuilt after each edit, not per frame.

import { Color, InstancedMesh, Matrix4, MeshBasicMaterial, SphereGeometry } from 'three';

const _m = new Matrix4();
const _c = new Color();
const PLAIN = 0x9fd4ff;
const SELECTED = 0x6cf0ff;
const HOVERED = 0xfff07a;

/** A lone polynomial ball's surface radius for support radius `r` at `iso` (README, "Body API"). */
export function surfaceRadius(r: number, iso: number): number {
  return r * Math.sqrt(Math.max(0, 1 - Math.cbrt(Math.min(1, iso))));
}

export class BuildHandles {
  readonly object: InstancedMesh;

  constructor(readonly maxJoints: number) {
    this.object = new InstancedMesh(
      new SphereGeometry(1, 24, 16),
      new MeshBasicMaterial({ color: 0xffffff, transparent: true, opacity: 0.16, depthTest: false, depthWrite: false }),
      maxJoints,
    );
    this.object.renderOrder = 1;
    this.object.frustumCulled = false;
    this.object.count = 0;
    this.object.visible = false;
  }

  /**
   * Places the balls: `positions` (x, y, z per joint), `radii` (surface radius per joint, 0: no
   * ball), the selected and hovered joints (-1: none).
   */
  update(positions: ArrayLike<number>, radii: readonly number[], selected: number, hovered: number): void {
    const n = Math.min(radii.length, this.maxJoints);
    for (let i = 0; i < n; i++) {
      const r = Math.max(radii[i]!, 0.015);
      _m.makeScale(r, r, r).setPosition(positions[3 * i]!, positions[3 * i + 1]!, positions[3 * i + 2]!);
      this.object.setMatrixAt(i, _m);
      this.object.setColorAt(i, _c.setHex(i === selected ? SELECTED : i === hovered ? HOVERED : PLAIN));
    }
    this.object.count = n;
    this.object.instanceMatrix.needsUpdate = true;
    if (this.object.instanceColor) this.object.instanceColor.needsUpdate = true;
  }

  dispose(): void {
    this.object.geometry.dispose();
    (this.object.material as MeshBasicMaterial).dispose();
    this.object.dispose();
  }
}
