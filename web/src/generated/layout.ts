// Generated from rust/src/wasm/layout.rs and rust/src/limits.rs: do not edit. Regenerate with
// `SKEG_WRITE_LAYOUT=1 cargo test --manifest-path rust/Cargo.toml --lib layout`
// (`cargo test` fails while this file and the Rust definitions disagree).

/** The walk's state, `RawGait.statePtr` / `stateLen`, refreshed by every call that moves the walk; 22 elements (f64). */
export const GAIT_STATE = {
  /** The phase, a `GAIT_PHASE` code. */
  PHASE: 0,
  /** 0 to 1 through the phase. */
  PROGRESS: 1,
  /** Radians from +z towards +x. */
  HEADING: 2,
  /** Steps completed. */
  STEPS: 3,
  /** Steps queued behind the current one (0 or 1). */
  PENDING: 4,
  /** Presses dropped while a step was already queued. */
  DROPPED: 5,
  /** 1 while walking continuously, else 0. */
  WALKING: 6,
  /** The supporting foot, a `GAIT_SUPPORT` code. */
  SUPPORT: 7,
  /** The head joint: x, y, z (metres, model space); 3 elements from here. */
  HEAD: 8,
  /** Largest dip of the head below its height at a step's start, metres. */
  MAX_DIP: 11,
  /** Largest distance of a foot from its rail at a step's end, metres. */
  MAX_RAIL_ERROR: 12,
  /** A point on the left foot's rail: x, y, z (metres); 3 elements from here. */
  RAIL_LEFT: 13,
  /** A point on the right foot's rail: x, y, z (metres); 3 elements from here. */
  RAIL_RIGHT: 16,
  /** The rails' common direction: x, y, z (unit vector); 3 elements from here. */
  RAIL_DIRECTION: 19,
  /** Number of elements. */
  LEN: 22,
} as const;

/** The walk's joints (joint indices): `RawGait.joints()`; 3 elements (u32). */
export const GAIT_JOINTS = {
  /** The left foot. */
  LEFT_FOOT: 0,
  /** The right foot. */
  RIGHT_FOOT: 1,
  /** The head. */
  HEAD: 2,
  /** Number of elements. */
  LEN: 3,
} as const;

/** The solver settings, `RawRig.settings()`, and the order of the arguments of `RawRig.setSettings`; 5 elements (f64). */
export const SOLVER_SETTINGS = {
  /** Largest joint rotation per step, radians. */
  STEP_ANGLE: 0,
  /** Far targets are taken at most this far per iteration, metres. */
  TARGET_STEP: 1,
  /** Damping λ = max(dampingMin, dampingGain × |error|). */
  DAMPING_GAIN: 2,
  /** Metres. */
  DAMPING_MIN: 3,
  /** Pull towards the rest pose in the goals' null space, per iteration. */
  REST_GAIN: 4,
  /** Number of elements. */
  LEN: 5,
} as const;

/** The last grid, `RawBody.gridStats()`; 7 elements (f32). */
export const GRID_STATS = {
  /** Cells along x, y, z; 3 elements from here. */
  CELLS: 0,
  /** Cell size, metres. */
  CELL_SIZE: 3,
  /** Bricks in the grid box. */
  BRICKS: 4,
  /** Bricks some source's support reaches. */
  TOUCHED: 5,
  /** Bricks whose field was evaluated (not skipped by the bound). */
  EVALUATED: 6,
  /** Number of elements. */
  LEN: 7,
} as const;

/** One part of a mesh made in parts, `RawBody.partRange(p)`; 4 elements (u32). */
export const PART_RANGE = {
  /** The part's first vertex. */
  FIRST_VERTEX: 0,
  /** Its vertex count. */
  VERTICES: 1,
  /** Its first triangle. */
  FIRST_TRIANGLE: 2,
  /** Its triangle count. */
  TRIANGLES: 3,
  /** Number of elements. */
  LEN: 4,
} as const;

/** The walk's phase, in `GAIT_STATE.PHASE`. */
export const GAIT_PHASE = {
  /** Both feet down, not walking. */
  STANDING: 0,
  /** A foot moves along its arc. */
  SWING: 1,
  /** The weight shifts to the foot that landed. */
  SHIFT: 2,
} as const;

/** The supporting foot, in `GAIT_STATE.SUPPORT`. */
export const GAIT_SUPPORT = {
  /** The left foot. */
  LEFT: 0,
  /** The right foot. */
  RIGHT: 1,
} as const;

/** A goal's kind, the last argument of `RawRig.setGoal`. */
export const GOAL_KIND = {
  /** The joint's coordinates equal the target's. */
  EQUALITY: 0,
  /** Each selected coordinate ≥ the target's. */
  AT_LEAST: 1,
  /** Each selected coordinate ≤ the target's. */
  AT_MOST: 2,
} as const;

/** How a solve ended, returned by `RawRig.solve`. */
export const SOLVE_STATUS = {
  /** Every goal within tolerance. */
  CONVERGED: 0,
  /** No more progress. */
  STALLED: 1,
  /** Some goal is out of reach. */
  UNREACHABLE: 2,
  /** Out of steps. */
  MAX_STEPS: 3,
} as const;

/** Limits shared with the Rust core (rust/src/limits.rs). */
export const LIMITS = {
  /** The largest character file accepted, in bytes of JSON text (8 MiB). */
  MAX_CHARACTER_BYTES: 8388608,
  /** Vertex capacity a body's mesh may grow to unless asked otherwise: 131 072 (36 bytes each, 4.5 MiB). */
  DEFAULT_MAX_VERTICES: 131072,
  /** Triangle capacity a body's mesh may grow to unless asked otherwise: 262 144 (12 bytes each, 3 MiB). */
  DEFAULT_MAX_TRIANGLES: 262144,
} as const;
