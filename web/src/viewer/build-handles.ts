// What the builder shows over the body: each joint's ball as a see-through sphere of the size
// it would have alone (its surface radius), the selected one as a bright wire sphere with a
// knob on its right-hand edge (drag it to size the ball), so the balls can be grabbed, sized
// and counted even inside the blended body. Rebuilt after each edit; only the knob follows the
// camera, placed just before it is drawn.

import { Color, Group, InstancedMesh, Matrix4, Mesh, MeshBasicMaterial, SphereGeometry, Vector3, type Camera } from 'three';

const _m = new Matrix4();
const _c = new Color();
const _right = new Vector3();
const PLAIN = 0xdff0ff;
const HOVERED = 0xfff07a;
const SELECTED = 0x6cf0ff;
/** The knob's radius in metres. */
const KNOB = 0.022;

/** A lone polynomial ball's surface radius for support radius `r` at `iso` (README, "Body API"). */
export function surfaceRadius(r: number, iso: number): number {
  return r * Math.sqrt(Math.max(0, 1 - Math.cbrt(Math.min(1, iso))));
}

const overlay = (color: number, opacity: number, wireframe = false) =>
  new MeshBasicMaterial({ color, transparent: true, opacity, depthTest: false, depthWrite: false, wireframe });

export class BuildHandles {
  readonly object = new Group();
  /** Where the knob is drawn (model space), updated as the camera moves; NaN when hidden. */
  readonly knobPosition = new Vector3(NaN, NaN, NaN);
  private readonly balls: InstancedMesh;
  private readonly selection: Mesh;
  private readonly knob: Mesh;
  private readonly center = new Vector3();
  private radius = 0;

  constructor(readonly maxJoints: number) {
    this.balls = new InstancedMesh(new SphereGeometry(1, 24, 16), overlay(0xffffff, 0.14), maxJoints);
    this.balls.frustumCulled = false;
    this.balls.count = 0;
    this.selection = new Mesh(new SphereGeometry(1, 16, 10), overlay(SELECTED, 0.35, true));
    this.knob = new Mesh(new SphereGeometry(KNOB, 12, 8), overlay(SELECTED, 0.95));
    for (const [o, order] of [[this.balls, 1], [this.selection, 3], [this.knob, 4]] as const) {
      o.renderOrder = order;
      o.frustumCulled = false;
    }
    // The knob sits on the selected ball's edge to the camera's right, wherever the camera is.
    this.knob.onBeforeRender = (_r, _s, camera: Camera) => {
      _right.setFromMatrixColumn(camera.matrixWorld, 0).normalize();
      this.knobPosition.copy(this.center).addScaledVector(_right, this.radius);
      this.knob.position.copy(this.knobPosition);
      this.knob.updateMatrixWorld();
    };
    this.object.add(this.balls, this.selection, this.knob);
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
      this.balls.setMatrixAt(i, _m);
      this.balls.setColorAt(i, _c.setHex(i === hovered ? HOVERED : PLAIN));
    }
    this.balls.count = n;
    this.balls.instanceMatrix.needsUpdate = true;
    if (this.balls.instanceColor) this.balls.instanceColor.needsUpdate = true;
    const on = selected >= 0 && selected < n;
    this.selection.visible = on;
    this.knob.visible = on;
    if (!on) {
      this.knobPosition.set(NaN, NaN, NaN);
      return;
    }
    this.radius = Math.max(radii[selected]!, 0.015);
    this.center.set(positions[3 * selected]!, positions[3 * selected + 1]!, positions[3 * selected + 2]!);
    this.selection.position.copy(this.center);
    this.selection.scale.setScalar(this.radius);
  }

  /** The selected ball's centre (model space) into `out`. */
  selectedCenter(out: Vector3): Vector3 {
    return out.copy(this.center);
  }

  dispose(): void {
    for (const m of [this.balls, this.selection, this.knob]) {
      m.geometry.dispose();
      (m.material as MeshBasicMaterial).dispose();
    }
    this.balls.dispose();
  }
}
