// The walk: a TS wrapper over RawGait, driving the Rig it was built for. Its state is read
// through a view over a WASM-owned f64 buffer, by the names of its layout (GAIT_STATE,
// generated from the Rust definition); `readState` fills a caller's object (no allocation).

import { RawGait } from '../../rust/pkg/skeg.js';
import { GAIT_JOINTS, GAIT_PHASE, GAIT_STATE, GAIT_SUPPORT } from './generated/layout.js';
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
  /**
   * Where the character faces in its rest pose: radians from +z towards +x (default 0, +z; π
   * for a character modelled facing −z). The walk starts that way.
   */
  heading?: number;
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

const PHASES: Record<number, GaitPhase> = { [GAIT_PHASE.STANDING]: 'standing', [GAIT_PHASE.SWING]: 'swing', [GAIT_PHASE.SHIFT]: 'shift' };

/** Copies the 3 numbers of `s` from `offset` into `out` (mutated, not replaced). */
function read3(s: Float64Array, offset: number, out: [number, number, number]): void {
  out[0] = s[offset]!;
  out[1] = s[offset + 1]!;
  out[2] = s[offset + 2]!;
}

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
    for (const key of ['stride', 'lift', 'stepSeconds', 'heading'] as const) {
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
    return [j[GAIT_JOINTS.LEFT_FOOT]!, j[GAIT_JOINTS.RIGHT_FOOT]!, j[GAIT_JOINTS.HEAD]!];
  }

  /** A decoded snapshot of the walk (a new object: in a frame loop, use {@link Gait.readState}). */
  state(): GaitState {
    const zero = (): [number, number, number] => [0, 0, 0];
    const out: GaitState = { phase: 'standing', progress: 0, heading: 0, steps: 0, pending: 0, dropped: 0, walking: false, support: 'left', head: zero(), maxDip: 0, maxRailError: 0, rails: { left: zero(), right: zero(), direction: zero() } };
    return this.readState(out);
  }

  /**
   * Fills `out` with the walk's state and returns it, allocating nothing: the fields are
   * assigned and the arrays `head`, `rails.left`, `rails.right`, `rails.direction` are written
   * in place (make `out` once, e.g. with {@link Gait.state}, and pass it every frame).
   */
  readState(out: GaitState): GaitState {
    const s = this.stateView.get();
    out.phase = PHASES[s[GAIT_STATE.PHASE]!] ?? 'standing';
    out.progress = s[GAIT_STATE.PROGRESS]!;
    out.heading = s[GAIT_STATE.HEADING]!;
    out.steps = s[GAIT_STATE.STEPS]!;
    out.pending = s[GAIT_STATE.PENDING]!;
    out.dropped = s[GAIT_STATE.DROPPED]!;
    out.walking = s[GAIT_STATE.WALKING] === 1;
    out.support = s[GAIT_STATE.SUPPORT] === GAIT_SUPPORT.LEFT ? 'left' : 'right';
    read3(s, GAIT_STATE.HEAD, out.head);
    out.maxDip = s[GAIT_STATE.MAX_DIP]!;
    out.maxRailError = s[GAIT_STATE.MAX_RAIL_ERROR]!;
    read3(s, GAIT_STATE.RAIL_LEFT, out.rails.left);
    read3(s, GAIT_STATE.RAIL_RIGHT, out.rails.right);
    read3(s, GAIT_STATE.RAIL_DIRECTION, out.rails.direction);
    return out;
  }

  dispose(): void {
    this.raw?.free();
    this.raw = null;
  }
}

/** A walk state for `Gait.readState` to fill (e.g. once per frame, without allocating). */
export function emptyGaitState(): GaitState {
  return {
    phase: 'standing', progress: 0, heading: 0, steps: 0, pending: 0, dropped: 0, walking: false, support: 'left',
    head: [0, 0, 0], maxDip: 0, maxRailError: 0, rails: { left: [0, 0, 0], right: [0, 0, 0], direction: [0, 0, 1] },
  };
}
