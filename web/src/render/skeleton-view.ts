// The skeleton drawn in three.js: a sphere per joint (one InstancedMesh, colours per state) and
// a line per bone, both updated each frame from views over WASM memory without allocating.

import { Color, Group, InstancedMesh, LineBasicMaterial, LineSegments, Matrix4, MeshStandardMaterial, SphereGeometry } from 'three';
import { DynamicLines } from './dynamic-buffers.js';

const _m = new Matrix4();
const _c = new Color();

/** Colours of a joint by state (sRGB hex). */
export const JOINT_COLORS = {
  normal: 0xffa040,
  hovered: 0xfff07a,
  dragged: 0x6cf0ff,
  selected: 0x7dff8a,
  pinned: 0xff4d6d,
  root: 0xb388ff,
} as const;

export type JointState = keyof typeof JOINT_COLORS;

/** Joint spheres + bone lines for a skeleton of at most `maxJoints` joints. */
export class SkeletonView {
  readonly group = new Group();
  readonly joints: InstancedMesh;
  private readonly lines: DynamicLines;
  private readonly states: JointState[];
  private count = 0;

  constructor(readonly maxJoints: number, jointRadius = 0.03) {
    this.joints = new InstancedMesh(
      new SphereGeometry(1, 20, 14),
      new MeshStandardMaterial({ color: 0xffffff, roughness: 0.4, metalness: 0.0, depthTest: false, transparent: true, opacity: 0.95 }),
      maxJoints,
    );
    this.joints.renderOrder = 2;
    this.joints.frustumCulled = false;
    this.joints.count = 0;
    this.radius = jointRadius;
    this.lines = new DynamicLines(maxJoints, maxJoints);
    const bones = new LineSegments(this.lines.geometry, new LineBasicMaterial({ color: 0xf5f7ff, depthTest: false, transparent: true, opacity: 0.9 }));
    bones.renderOrder = 1;
    bones.frustumCulled = false;
    this.states = new Array<JointState>(maxJoints).fill('normal');
    for (let i = 0; i < maxJoints; i++) this.joints.setColorAt(i, _c.setHex(JOINT_COLORS.normal));
    this.group.add(bones, this.joints);
  }

  /** Radius of the joint spheres, metres. */
  radius: number;

  /** Number of joints currently shown. */
  get jointCount(): number {
    return this.count;
  }

  /** Sets the state (colour) of joint `i`. */
  setState(i: number, state: JointState): void {
    if (i < 0 || i >= this.maxJoints || this.states[i] === state) return;
    this.states[i] = state;
    this.joints.setColorAt(i, _c.setHex(JOINT_COLORS[state]));
    this.joints.instanceColor!.needsUpdate = true;
  }

  /** Resets every joint to the normal state. */
  clearStates(): void {
    for (let i = 0; i < this.maxJoints; i++) this.setState(i, 'normal');
  }

  /** Uploads joint positions (3 floats each) and bones (index pairs). */
  update(positions: Float32Array, bones: Uint32Array): void {
    this.count = Math.min(this.maxJoints, positions.length / 3);
    const r = this.radius;
    for (let i = 0; i < this.count; i++) {
      _m.makeScale(r, r, r).setPosition(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
      this.joints.setMatrixAt(i, _m);
    }
    this.joints.count = this.count;
    this.joints.instanceMatrix.needsUpdate = true;
    this.lines.update(positions.subarray(0, this.count * 3), bones);
  }

  dispose(): void {
    this.joints.geometry.dispose();
    (this.joints.material as MeshStandardMaterial).dispose();
    this.joints.dispose();
    this.lines.dispose();
  }
}
