// The IK rig: a skeleton solved in Rust (damped least squares), posed by goals on named joints.
// Positions, bone rotations and bones are views over WASM memory, never copies.

import { RawRig } from '../../rust/pkg/skeg.js';
import { GOAL_KIND, SOLVE_STATUS, SOLVER_SETTINGS } from './generated/layout.js';
import { f32View, u32View, wasmExports, type WasmView } from './wasm.js';

/** A point in model space (metres): `[x, y, z]` or anything with `x`, `y`, `z` (a three.js Vector3). */
export type Vec3Like = readonly [number, number, number] | { readonly x: number; readonly y: number; readonly z: number };

/** One joint of a skeleton document. */
export interface JointDocument {
  /** Unique, non-empty. */
  name: string;
  /** Rest position, metres, model space (y up). */
  position: readonly [number, number, number];
  /**
   * Optional limit on the bones pivoting here (radians): `cone` = largest angle between a bone
   * and its reference direction (swing), `twist` = largest roll about the bone itself (±); or
   * a `hinge` (knee, elbow) instead of both.
   */
  limit?: { cone?: number; twist?: number; hinge?: HingeLimit };
}

/**
 * A one-axis joint: the bones pivoting at the joint turn, relative to the bone that ends at it
 * (listed as `[parent, joint]`), only about `axis` (model space at rest, turning with that
 * bone), by an angle in [`min`, `max`] radians (right-handed about the axis; 0 = rest).
 */
export interface HingeLimit {
  axis: readonly [number, number, number];
  min: number;
  max: number;
}

/** The JSON skeleton document (README, "Skeleton file format"). */
export interface SkeletonDocument {
  name?: string;
  joints: readonly JointDocument[];
  /** Pairs of joint names; their order is the bone order of `bones()` and `boneRotations()`. */
  bones: readonly (readonly [string, string])[];
  /** The initial root (default: the first joint). */
  root?: string;
}

/** Equality, or one-sided: the joint's coordinate ≥ (`atLeast`) or ≤ (`atMost`) the target's, per selected axis. */
export type GoalKind = 'equality' | 'atLeast' | 'atMost';

export interface GoalOptions {
  /** The constrained axes: `'xyz'` (default), `'y'`, `'xz'`, or `['x', 'z']`. */
  axes?: string | readonly ('x' | 'y' | 'z')[];
  /** Relative importance when goals conflict, > 0 (default 1). */
  weight?: number;
  /** Default `'equality'`. */
  kind?: GoalKind;
  /** How many bones up from the joint the goal may turn, like Blender's IK chain length (0 or absent: all to the root). */
  chain?: number;
}

export type SolveStatus = 'converged' | 'stalled' | 'unreachable' | 'maxSteps';

export interface SolveOptions {
  /** Iteration budget (default 10); `Infinity` = until within tolerance or no more progress. */
  maxSteps?: number;
  /** Metres (default 1e-3). */
  tolerance?: number;
  /** Largest joint rotation per iteration, radians (default 0.5; 0.1 for smooth motion). */
  stepAngle?: number;
}

export interface SolveResult {
  status: SolveStatus;
  /** Iterations taken. */
  steps: number;
  /** Largest goal error at the end, metres. */
  error: number;
}

export interface StepResult {
  /** Largest goal error after the step, metres. */
  error: number;
  /** Largest joint rotation applied, radians (≤ settings.stepAngle). */
  maxRotation: number;
}

/** Solver settings (see README, "Rig API"). */
export interface SolverSettings {
  /** Largest joint rotation per `step()`, radians (0.1). */
  stepAngle: number;
  /** Far targets are taken at most this far per iteration, metres (0.4 × rest-pose size). */
  targetStep: number;
  /** Damping λ = max(dampingMin, dampingGain × |error|) (0.3). */
  dampingGain: number;
  /** Metres (1e-3). */
  dampingMin: number;
  /** Pull towards the rest pose in the goals' null space, per iteration (0.05; 0 = off). */
  restGain: number;
}

const STATUS: Record<number, SolveStatus> = {
  [SOLVE_STATUS.CONVERGED]: 'converged',
  [SOLVE_STATUS.STALLED]: 'stalled',
  [SOLVE_STATUS.UNREACHABLE]: 'unreachable',
  [SOLVE_STATUS.MAX_STEPS]: 'maxSteps',
};
const KIND: Record<GoalKind, number> = { equality: GOAL_KIND.EQUALITY, atLeast: GOAL_KIND.AT_LEAST, atMost: GOAL_KIND.AT_MOST };

function xyz(v: Vec3Like, what: string): [number, number, number] {
  if (Array.isArray(v) && v.length === 3) return [v[0], v[1], v[2]];
  if (v !== null && typeof v === 'object' && 'x' in v) return [v.x, v.y, v.z];
  throw new TypeError(`${what} must be [x, y, z] or {x, y, z}`);
}

function axisBits(axes: GoalOptions['axes']): number {
  const letters = axes === undefined ? 'xyz' : typeof axes === 'string' ? axes : axes.join('');
  let bits = 0;
  for (const c of letters.toLowerCase()) {
    const bit = c === 'x' ? 1 : c === 'y' ? 2 : c === 'z' ? 4 : -1;
    if (bit < 0) throw new Error(`axes must be letters among x, y, z, got '${letters}'`);
    bits |= bit;
  }
  if (bits === 0) throw new Error('axes must name at least one of x, y, z');
  return bits;
}

/** A posable skeleton: goals on named joints, solved in WASM. Call `dispose()` when done. */
export class Rig {
  private raw: RawRig | null;
  /** Joint names, by joint index (fixed for the rig's life). */
  readonly jointNames: readonly string[];
  private readonly indexOf: Map<string, number>;
  private readonly positionsView: WasmView<Float32Array>;
  private readonly rotationsView: WasmView<Float32Array>;
  private readonly bonesView: WasmView<Uint32Array>;

  private constructor(raw: RawRig) {
    this.raw = raw;
    this.jointNames = Object.freeze(raw.jointNames());
    this.indexOf = new Map(this.jointNames.map((n, i) => [n, i]));
    this.positionsView = f32View(() => this.live().positionsPtr(), () => this.live().positionsLen());
    this.rotationsView = f32View(() => this.live().boneRotationsPtr(), () => this.live().boneRotationsLen());
    this.bonesView = u32View(() => this.live().bonesPtr(), () => this.live().bonesLen());
  }

  /**
   * A rig from a skeleton document (object or JSON text).
   * @throws Error with the validation message (e.g. "bone 'a'–'b' has zero length …")
   */
  static fromJSON(doc: SkeletonDocument | string): Rig {
    wasmExports();
    if (typeof doc !== 'string' && (doc === null || typeof doc !== 'object')) {
      throw new TypeError('fromJSON needs a skeleton document object or its JSON text');
    }
    return new Rig(RawRig.fromJSON(typeof doc === 'string' ? doc : JSON.stringify(doc)));
  }

  /**
   * The original's constructor: an n × n adjacency matrix (truthy at [i][j] = bone i → j; rows
   * of numbers or booleans, or one flat row-major array) and n positions (`[x, y, z]` each, or
   * flat). Joints are named `j0` … `j{n-1}`; the root is `j0`.
   * @throws Error on mismatched sizes or an invalid skeleton
   */
  static fromAdjacency(
    adjacency: ArrayLike<ArrayLike<number | boolean>> | ArrayLike<number | boolean>,
    positions: ArrayLike<number> | ArrayLike<ArrayLike<number>>,
  ): Rig {
    wasmExports();
    const flatPositions: number[] = [];
    for (let i = 0; i < positions.length; i++) {
      const p = positions[i];
      if (typeof p === 'number') flatPositions.push(p);
      else {
        if (p.length !== 3) throw new Error(`position ${i} must have 3 coordinates, got ${p.length}`);
        flatPositions.push(p[0], p[1], p[2]);
      }
    }
    const n = flatPositions.length / 3;
    const cells: (number | boolean)[] = [];
    for (let i = 0; i < adjacency.length; i++) {
      const row = adjacency[i];
      if (typeof row === 'number' || typeof row === 'boolean') cells.push(row);
      else {
        if (row.length !== n) throw new Error(`adjacency row ${i} has ${row.length} entries, expected ${n}`);
        for (let j = 0; j < row.length; j++) cells.push(row[j]);
      }
    }
    const matrix = Uint8Array.from(cells, (c) => (c ? 1 : 0));
    return new Rig(RawRig.fromAdjacency(matrix, Float32Array.from(flatPositions)));
  }

  private live(): RawRig {
    if (!this.raw) throw new Error('this Rig was disposed');
    return this.raw;
  }

  private index(name: string): number {
    const i = this.indexOf.get(name);
    if (i === undefined) throw new Error(`there is no joint named '${name}'`);
    return i;
  }

  get name(): string {
    return this.live().name;
  }

  get jointCount(): number {
    return this.live().jointCount;
  }

  get boneCount(): number {
    return this.live().boneCount;
  }

  /** The index of a joint, or -1. */
  jointIndex(name: string): number {
    return this.indexOf.get(name) ?? -1;
  }

  /** The current root joint's name. */
  get root(): string {
    return this.jointNames[this.live().root];
  }

  /** Makes `name` the fixed point of later motions; the pose does not change. */
  setRoot(name: string): void {
    this.live().setRoot(name);
  }

  /**
   * Sets the goal of joint `name` (one per joint and kind: a second call replaces the target and
   * options, keeping the id). Returns the goal's id.
   * @throws Error for an unknown joint, bad axes/kind, non-finite target or bad weight (nothing changes)
   */
  setGoal(name: string, target: Vec3Like, options: GoalOptions = {}): number {
    const [x, y, z] = xyz(target, 'target');
    const kind = KIND[options.kind ?? 'equality'];
    if (kind === undefined) throw new Error(`goal kind must be 'equality', 'atLeast' or 'atMost', got '${String(options.kind)}'`);
    return this.live().setGoal(name, x, y, z, axisBits(options.axes), options.weight ?? 1, kind, options.chain ?? 0);
  }

  /** Moves an existing goal's target (per-frame dragging). */
  setGoalTarget(id: number, target: Vec3Like): void {
    const [x, y, z] = xyz(target, 'target');
    this.live().setGoalTarget(id, x, y, z);
  }

  /** Removes one goal by id. */
  removeGoal(id: number): void {
    this.live().removeGoal(id);
  }

  /** Removes every goal. */
  clearGoals(): void {
    this.live().clearGoals();
  }

  get goalCount(): number {
    return this.live().goalCount;
  }

  /** One elementary move (no joint turns more than `settings.stepAngle`). */
  step(): StepResult {
    const raw = this.live();
    const error = raw.step();
    return { error, maxRotation: raw.lastMaxRotation };
  }

  /** Iterates until converged, out of steps or out of progress (the original's `move`). */
  solve(options: SolveOptions = {}): SolveResult {
    const raw = this.live();
    const status = raw.solve(options.maxSteps ?? 10, options.tolerance ?? 1e-3, options.stepAngle ?? 0.5);
    return { status: STATUS[status]!, steps: raw.lastSteps, error: raw.lastError };
  }

  /** The largest goal error now, metres. */
  get error(): number {
    return this.live().error;
  }

  get settings(): SolverSettings {
    const s = this.live().settings();
    const S = SOLVER_SETTINGS;
    return { stepAngle: s[S.STEP_ANGLE]!, targetStep: s[S.TARGET_STEP]!, dampingGain: s[S.DAMPING_GAIN]!, dampingMin: s[S.DAMPING_MIN]!, restGain: s[S.REST_GAIN]! };
  }

  /** Changes some solver settings. @throws Error for a value out of range (nothing changes) */
  setSettings(settings: Partial<SolverSettings>): void {
    const s = { ...this.settings, ...settings };
    this.live().setSettings(s.stepAngle, s.targetStep, s.dampingGain, s.dampingMin, s.restGain);
  }

  /** Moves the whole skeleton, root included. */
  translate(delta: Vec3Like): void {
    const [x, y, z] = xyz(delta, 'delta');
    this.live().translate(x, y, z);
  }

  /**
   * Every bone's mobility (document bone order): the weights of the damped least squares, how
   * readily each bone turns (1 by default; stiffness is the inverse).
   */
  get mobility(): Float64Array {
    return this.live().mobility();
  }

  /** Sets every bone's mobility (one per bone, in [1e-6, 1e6]). @throws Error naming the fault; nothing changes */
  setMobility(mobility: ArrayLike<number>): void {
    this.live().setMobility(Float64Array.from(mobility));
  }

  /** Mobilities that make a drag move the nearest joints first (each bone's: 1 / the joints it carries from the current root). */
  naturalMobility(): Float64Array {
    return this.live().naturalMobility();
  }

  /** Back to the rest pose; the root stays where it is. */
  resetPose(): void {
    this.live().resetPose();
  }

  /** Sets the pose from bone rotations (x, y, z, w per bone) and the root's position. */
  setPose(rotations: ArrayLike<number>, rootPosition: Vec3Like): void {
    const [x, y, z] = xyz(rootPosition, 'rootPosition');
    // Per frame while a clip plays: a Float32Array crosses as it is, without a copy here.
    this.live().setPose(rotations instanceof Float32Array ? rotations : Float32Array.from(rotations), x, y, z);
  }

  /** Joint positions, x, y, z per joint (metres): a view into WASM memory, valid until the next call into WASM. */
  positions(): Float32Array {
    return this.positionsView.get();
  }

  /** Bone rotations, x, y, z, w per bone (rest-relative unit quaternions): a view into WASM memory. */
  boneRotations(): Float32Array {
    return this.rotationsView.get();
  }

  /** Bones as joint index pairs, in document order whatever the root: a view into WASM memory. */
  bones(): Uint32Array {
    return this.bonesView.get();
  }

  /** Rest positions, x, y, z per joint (a fresh copy). */
  restPositions(): Float32Array {
    return this.live().restPositions();
  }

  /** One joint's current position (a copy). */
  jointPosition(name: string): [number, number, number] {
    const i = this.index(name);
    const p = this.positions();
    return [p[3 * i], p[3 * i + 1], p[3 * i + 2]];
  }

  /** Frees the WASM object; the rig is unusable afterwards. Safe to call twice. */
  /** @internal The WASM object, for the library's other wrappers (gait.ts). */
  static rawOf(rig: Rig): RawRig {
    return rig.live();
  }

  dispose(): void {
    this.raw?.free();
    this.raw = null;
  }
}

/** @internal The WASM object behind a Rig (used by Gait, which drives the same rig). */
export function rawRigOf(rig: Rig): RawRig {
  return Rig.rawOf(rig);
}
