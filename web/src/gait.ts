// The walk: a TS wrapper over RawGait, driving the Rig it was built for. Its state is read
// through a view over a WASM-owned f64 buffer (no allocation per frame).

import { RawGait } from '../../rust/pkg/skeg.js';
import { rawRigOf, type Rig } from './rig.js';
import { f64View, wasmExports, type WasmView } from './wasm.js';

/** The `gait` part of a character file (README, "Character file format"). */
export interface GaitDocument {
  leftFoot: string;
  rightFoot: string;
  head: string;
  /** A joint ahead of the head (beak, nose) that turns the body towards the heading. */
  front?: string;
  /** Metres per step of the moving foot (default 0.2). */
  stride?: number;
  /** Height of the foot's arc, metres (default 0.05). */
  lift?: number;
  /** Seconds per step (default 0.7). */
  stepSeconds?: number;
}

export type GaitPhase = 'standing' | 'swing' | 'shift';

/** A snapshot of the walk. */
export interface GaitState {
  phase: GaitPhase;
  /** 0 to 1 through the phase. */
  progress: number;
  /** Radians from +z towards +x. */
  heading: number;
  steps: number;
  /** Steps queued behind the current one (0 or 1). */
  pending: number;
  /** Presses dropped while a step was already queued. */
  dropped: number;
  walking: boolean;
  support: 'left' | 'right';
  head: [number, number, number];
  /** Largest dip of the head below its height at a step's start, metres. */
  maxDip: number;
  /** Largest distance of a foot from its rail at a step's end, metres. */
  maxRailError: number;
  /** A point on each rail and their common direction. */
  rails: { left: [number, number, number]; right: [number, number, number]; direction: [number, number, number] };
}

const PHASES: GaitPhase[] = ['standing', 'swing', 'shift'];

/** The walk of a biped over a `Rig`. */
export class Gait {
  private raw: RawGait | null;
  private readonly stateView: WasmView<Float64Array>;

  /**
   * @param rig the rig to walk, standing in its rest pose (its root becomes the left foot)
   * @throws Error naming the unknown joint or the bad number
   */
  constructor(readonly rig: Rig, doc: GaitDocument) {
    wasmExports();
    for (const key of ['stride', 'lift', 'stepSeconds'] as const) {
      const v = doc[key];
      // JSON has no NaN: it would arrive as null and silently mean "default".
      if (v !== undefined && !(typeof v === 'number' && Number.isFinite(v))) throw new Error(`gait: ${key} must be a finite number, got ${String(v)}`);
    }
    this.raw = new RawGait(rawRigOf(rig), JSON.stringify(doc));
    this.stateView = f64View(() => this.live().statePtr(), () => this.live().stateLen());
  }

  private live(): RawGait {
    if (!this.raw) throw new Error('this Gait was disposed');
    return this.raw;
  }

  /** One step now, or queued when a step is under way (at most one waits). */
  walk(): void {
    this.live().walk(rawRigOf(this.rig));
  }

  /** Continuous walking on or off (a step under way always finishes). */
  setWalking(on: boolean): void {
    this.live().setWalking(rawRigOf(this.rig), on);
  }

  /** Turns by `angle` radians (positive: to the walker's left), at most 30° per step. */
  turn(angle: number): void {
    this.live().turn(rawRigOf(this.rig), angle);
  }

  /** Advances the walk by `dt` seconds and solves the rig. */
  tick(dt: number): void {
    this.live().tick(rawRigOf(this.rig), dt);
  }

  /** Finishes the current and queued steps at once. */
  finish(): void {
    this.live().finish(rawRigOf(this.rig));
  }

  get stride(): number {
    return this.live().stride;
  }

  set stride(metres: number) {
    this.live().setStride(metres);
  }

  /** Seconds per step. */
  setStepSeconds(seconds: number): void {
    this.live().setStepSeconds(seconds);
  }

  /** Indices of the left foot, right foot and head. */
  joints(): [number, number, number] {
    const j = this.live().joints();
    return [j[0]!, j[1]!, j[2]!];
  }

  /** The raw state buffer (see {@link GaitState} for the decoded form): no allocation. */
  stateBuffer(): Float64Array {
    return this.stateView.get();
  }

  /** A decoded snapshot of the walk (allocates a small object: not for every frame). */
  state(): GaitState {
    const s = this.stateView.get();
    return {
      phase: PHASES[s[0]!] ?? 'standing',
      progress: s[1]!,
      heading: s[2]!,
      steps: s[3]!,
      pending: s[4]!,
      dropped: s[5]!,
      walking: s[6] === 1,
      support: s[7] === 0 ? 'left' : 'right',
      head: [s[8]!, s[9]!, s[10]!],
      maxDip: s[11]!,
      maxRailError: s[12]!,
      rails: { left: [s[13]!, s[14]!, s[15]!], right: [s[16]!, s[17]!, s[18]!], direction: [s[19]!, s[20]!, s[21]!] },
    };
  }

  /**
   * Fills `out` with the walk's state, as `state()` decodes it, without allocating: `out.head`
   * and the `out.rails` points are written in place (for the frame loop).
   */
  readState(out: GaitState): GaitState {
    const s = this.stateView.get();
    out.phase = PHASES[s[0]!] ?? 'standing';
    out.progress = s[1]!;
    out.heading = s[2]!;
    out.steps = s[3]!;
    out.pending = s[4]!;
    out.dropped = s[5]!;
    out.walking = s[6] === 1;
    out.support = s[7] === 0 ? 'left' : 'right';
    for (let i = 0; i < 3; i++) {
      out.head[i] = s[8 + i]!;
      out.rails.left[i] = s[13 + i]!;
      out.rails.right[i] = s[16 + i]!;
      out.rails.direction[i] = s[19 + i]!;
    }
    out.maxDip = s[11]!;
    out.maxRailError = s[12]!;
    return out;
  }

  dispose(): void {
    this.raw?.free();
    this.raw = null;
  }
}
