// A light pose timeline: poses saved as keyframes (joint positions) and played back by IK, the
// seed's "apply rotations progressively" idea. During each segment every joint but the root
// has a goal that moves linearly from the previous pose to the saved one, solved each frame;
// the root is carried along by translation (it is the fixed point of IK). At the end of a
// segment the goals sit on the saved pose and the solver runs to convergence, so each keyframe
// is reached (to within `tolerance`) before the next one starts.

/** What the timeline drives (the library's `Rig` fits). */
export interface TimelineRig {
  readonly jointNames: readonly string[];
  readonly root: string;
  jointIndex(name: string): number;
  positions(): Float32Array;
  translate(delta: readonly [number, number, number]): void;
  setGoal(name: string, target: readonly [number, number, number]): number;
  setGoalTarget(id: number, target: readonly [number, number, number]): void;
  removeGoal(id: number): void;
  solve(options: { maxSteps?: number; tolerance?: number; stepAngle?: number }): { status: string; error: number };
}

export interface PlaybackOptions {
  /** Seconds from one keyframe to the next (default 1). */
  secondsPerKeyframe?: number;
  /** IK iterations per frame while moving (default 8). */
  stepsPerFrame?: number;
  /** Largest joint distance accepted at a keyframe, metres (default 1e-3). */
  tolerance?: number;
}

const _t: [number, number, number] = [0, 0, 0];

/** Saved poses of one skeleton and their playback. */
export class PoseTimeline {
  private readonly frames: Float32Array[] = [];
  private names: readonly string[] | null = null;
  private rig: TimelineRig | null = null;
  private goals: number[] = [];
  private from: Float32Array | null = null;
  private segment = 0;
  private t = 0;
  private options: Required<PlaybackOptions> = { secondsPerKeyframe: 1, stepsPerFrame: 8, tolerance: 1e-3 };
  /** Largest joint distance (metres) from each keyframe when the last playback reached it. */
  readonly reached: number[] = [];
  /** Called when a keyframe is reached (index, distance in metres). */
  onKeyframe: ((index: number, distance: number) => void) | null = null;

  get count(): number {
    return this.frames.length;
  }

  get playing(): boolean {
    return this.rig !== null;
  }

  /** The keyframe being played towards (-1 when not playing). */
  get current(): number {
    return this.rig ? this.segment : -1;
  }

  /** Saved joint positions of keyframe `i` (x, y, z per joint, metres; a copy). */
  keyframe(i: number): Float32Array {
    const f = this.frames[i];
    if (!f) throw new Error(`there is no keyframe ${i} (${this.frames.length} saved)`);
    return f.slice();
  }

  /**
   * Saves the rig's current pose; returns the keyframe count.
   * @throws Error when the rig's joints differ from those of the keyframes already saved
   */
  save(rig: TimelineRig): number {
    return this.add(rig.positions(), rig.jointNames);
  }

  /**
   * Adds a keyframe from joint positions (x, y, z per joint, metres) of a skeleton whose joints
   * are `jointNames`; returns the keyframe count.
   * @throws Error when the sizes disagree, or the joints differ from those of the keyframes already saved
   */
  add(positions: ArrayLike<number>, jointNames: readonly string[]): number {
    if (positions.length !== 3 * jointNames.length) throw new Error(`a keyframe needs 3 coordinates per joint: ${positions.length} for ${jointNames.length} joints`);
    if (this.names && !sameNames(this.names, jointNames)) throw new Error('this skeleton differs from the one the keyframes were saved on: clear them first');
    this.names = jointNames;
    this.frames.push(Float32Array.from(positions));
    return this.frames.length;
  }

  /** Forgets every keyframe (stops playback). */
  clear(): void {
    this.stop();
    this.frames.length = 0;
    this.names = null;
    this.reached.length = 0;
  }

  /**
   * Plays the keyframes in turn from the rig's current pose; call `update(dt)` every frame.
   * @throws Error without keyframes, or for a rig with other joints
   */
  play(rig: TimelineRig, options: PlaybackOptions = {}): void {
    if (this.frames.length === 0) throw new Error('no keyframes: save a pose first');
    if (!sameNames(this.names!, rig.jointNames)) throw new Error('this skeleton differs from the one the keyframes were saved on');
    this.stop();
    this.options = { ...this.options, ...options };
    this.rig = rig;
    this.reached.length = 0;
    const p = rig.positions();
    const root = rig.jointIndex(rig.root);
    this.goals = rig.jointNames.map((name, j) => (j === root ? -1 : rig.setGoal(name, [p[3 * j]!, p[3 * j + 1]!, p[3 * j + 2]!])));
    this.startSegment(0);
  }

  /** Stops playback where it is and removes the timeline's goals. */
  stop(): void {
    const rig = this.rig;
    this.rig = null;
    if (!rig) return;
    for (const id of this.goals) {
      if (id < 0) continue;
      try {
        rig.removeGoal(id);
      } catch {
        /* the rig was rebuilt */
      }
    }
    this.goals = [];
  }

  private startSegment(i: number): void {
    this.segment = i;
    this.t = 0;
    this.from = this.rig!.positions().slice();
  }

  /** Sets the goals (and the root) at `s` ∈ [0, 1] of the way from `from` to keyframe `to`. */
  private aim(to: Float32Array, s: number): void {
    const rig = this.rig!;
    const from = this.from!;
    const root = rig.jointIndex(rig.root);
    const p = rig.positions();
    for (let k = 0; k < 3; k++) _t[k] = from[3 * root + k]! + s * (to[3 * root + k]! - from[3 * root + k]!) - p[3 * root + k]!;
    rig.translate(_t);
    for (let j = 0; j < this.goals.length; j++) {
      const id = this.goals[j]!;
      if (id < 0) continue;
      for (let k = 0; k < 3; k++) _t[k] = from[3 * j + k]! + s * (to[3 * j + k]! - from[3 * j + k]!);
      rig.setGoalTarget(id, _t);
    }
  }

  /** Advances playback by `dt` seconds; returns true while playing. */
  update(dt: number): boolean {
    const rig = this.rig;
    if (!rig) return false;
    const to = this.frames[this.segment]!;
    this.t = Math.min(1, this.t + dt / Math.max(1e-3, this.options.secondsPerKeyframe));
    // Smoothstep: starts and stops gently at each keyframe.
    const s = this.t * this.t * (3 - 2 * this.t);
    this.aim(to, s);
    if (this.t < 1) {
      rig.solve({ maxSteps: this.options.stepsPerFrame, tolerance: 1e-4, stepAngle: 0.15 });
      return true;
    }
    rig.solve({ maxSteps: 200, tolerance: this.options.tolerance / 20, stepAngle: 0.5 });
    const p = rig.positions();
    let distance = 0;
    for (let j = 0; j < to.length / 3; j++) {
      distance = Math.max(distance, Math.hypot(p[3 * j]! - to[3 * j]!, p[3 * j + 1]! - to[3 * j + 1]!, p[3 * j + 2]! - to[3 * j + 2]!));
    }
    this.reached.push(distance);
    this.onKeyframe?.(this.segment, distance);
    if (this.segment + 1 < this.frames.length) {
      this.startSegment(this.segment + 1);
      return true;
    }
    this.stop();
    return false;
  }
}

function sameNames(a: readonly string[], b: readonly string[]): boolean {
  return a.length === b.length && a.every((n, i) => n === b[i]);
}
