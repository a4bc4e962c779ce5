// The undo/redo history of a session: a list of states (character document, pose, root,
// keyframes) and a cursor. Bounded twice: a number of steps and a byte budget; the oldest
// states go first. Equal documents (as JSON text) and equal keyframe lists are stored once and
// shared between steps, so a step of interactive posing costs only its pose (~16 bytes a bone).
// Plain data, no viewer: the viewer's side is session/viewer-history.ts.

/** A pose: the root joint, its position (model space, metres) and every bone's rotation. */
export interface PoseSnapshot {
  root: string;
  rootPosition: [number, number, number];
  /** x, y, z, w per bone (rest-relative unit quaternions), document bone order. */
  rotations: Float32Array;
}

/** Everything undo restores. */
export interface SessionState {
  /** The character document as JSON text (README's character format). */
  document: string;
  pose: PoseSnapshot;
  /** Saved keyframes: joint positions (x, y, z per joint, metres) of the same skeleton. */
  keyframes: readonly Float32Array[];
}

/** A recorded state and the edit that led to it. */
export interface HistoryStep extends SessionState {
  label: string;
}

export interface HistoryLimits {
  /** Undo steps kept (states − 1), at least 1. */
  maxSteps: number;
  /** Bytes the states may take (documents and keyframes counted once), at least 1 kB. */
  maxBytes: number;
}

export const DEFAULT_HISTORY_LIMITS: Readonly<HistoryLimits> = { maxSteps: 200, maxBytes: 8 * 1024 * 1024 };

/** Fixed cost of a step besides its arrays (object headers, label), an estimate in bytes. */
const STEP_OVERHEAD = 160;

/** Values stored once and counted once while some step refers to them. */
class SharedPool<T> {
  private readonly entries = new Map<string, { value: T; refs: number; bytes: number }>();
  bytes = 0;

  constructor(private readonly size: (value: T) => number) {}

  get count(): number {
    return this.entries.size;
  }

  /** The stored value equal to `value` (by `key`), taken once more. */
  take(key: string, value: T): T {
    let e = this.entries.get(key);
    if (!e) {
      e = { value, refs: 0, bytes: this.size(value) };
      this.entries.set(key, e);
      this.bytes += e.bytes;
    }
    e.refs++;
    return e.value;
  }

  release(key: string): void {
    const e = this.entries.get(key);
    if (!e) return;
    if (--e.refs === 0) {
      this.entries.delete(key);
      this.bytes -= e.bytes;
    }
  }

  clear(): void {
    this.entries.clear();
    this.bytes = 0;
  }
}

interface Entry {
  step: HistoryStep;
  keyframesKey: string;
  /** The step's own bytes (its pose), documents and keyframes being shared. */
  bytes: number;
}

function keyframesKey(frames: readonly Float32Array[]): string {
  // Keyframes are few (tens) and small: their text is a fine identity.
  return frames.map((f) => Array.prototype.join.call(f, ',')).join(';');
}

function sameFloats(a: Float32Array, b: Float32Array): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

/** True when two poses are the same, bit for bit. */
export function samePose(a: PoseSnapshot, b: PoseSnapshot): boolean {
  return a.root === b.root && a.rootPosition.every((v, i) => v === b.rootPosition[i]) && sameFloats(a.rotations, b.rotations);
}

/** An undo/redo history of session states, bounded in steps and bytes. */
export class History {
  readonly limits: HistoryLimits;
  private entries: Entry[] = [];
  private cursor = -1;
  private readonly documents = new SharedPool<string>((text) => 2 * text.length);
  private readonly keyframeLists = new SharedPool<readonly Float32Array[]>((f) => f.reduce((n, k) => n + k.byteLength + 16, 0));
  private ownBytes = 0;
  /** States dropped from the old end so far (to stay within the limits). */
  dropped = 0;

  constructor(limits: Partial<HistoryLimits> = {}) {
    const l = { ...DEFAULT_HISTORY_LIMITS, ...limits };
    if (!(Number.isInteger(l.maxSteps) && l.maxSteps >= 1)) throw new Error(`maxSteps must be an integer ≥ 1, got ${l.maxSteps}`);
    if (!(Number.isFinite(l.maxBytes) && l.maxBytes >= 1024)) throw new Error(`maxBytes must be at least 1024, got ${l.maxBytes}`);
    this.limits = l;
  }

  /** The state at the cursor (what the viewer shows after the last edit, undo or redo), or null when empty. */
  get current(): HistoryStep | null {
    return this.entries[this.cursor]?.step ?? null;
  }

  /** Steps that undo can take. */
  get undoSteps(): number {
    return Math.max(0, this.cursor);
  }

  /** Steps that redo can take. */
  get redoSteps(): number {
    return this.entries.length - 1 - this.cursor;
  }

  get canUndo(): boolean {
    return this.cursor > 0;
  }

  get canRedo(): boolean {
    return this.cursor < this.entries.length - 1;
  }

  /** The label of the edit undo would take back (null when none). */
  get undoLabel(): string | null {
    return this.canUndo ? this.entries[this.cursor]!.step.label : null;
  }

  get redoLabel(): string | null {
    return this.canRedo ? this.entries[this.cursor + 1]!.step.label : null;
  }

  /** States kept (undo steps + 1 + redo steps). */
  get length(): number {
    return this.entries.length;
  }

  /** Distinct documents stored (each once, however many steps share it). */
  get documentCount(): number {
    return this.documents.count;
  }

  /** Bytes held: poses, distinct documents (UTF-16) and distinct keyframe lists. */
  get bytes(): number {
    return this.ownBytes + this.documents.bytes + this.keyframeLists.bytes;
  }

  /** The step `i` states back from the cursor (0: the current one), for tests and menus. */
  at(back: number): HistoryStep | null {
    return this.entries[this.cursor - back]?.step ?? null;
  }

  /** Forgets everything and starts from `state` (nothing to undo). */
  reset(state: SessionState, label = 'start'): void {
    this.entries = [];
    this.cursor = -1;
    this.documents.clear();
    this.keyframeLists.clear();
    this.ownBytes = 0;
    this.append(state, label);
  }

  /**
   * Records `state` after the edit `label`: what could be redone is dropped. A state equal to
   * the current one records nothing (a click that moved nothing) and returns false.
   */
  push(state: SessionState, label: string): boolean {
    const cur = this.current;
    if (!cur) {
      this.reset(state, label);
      return true;
    }
    if (cur.document === state.document && samePose(cur.pose, state.pose) && keyframesKey(cur.keyframes) === keyframesKey(state.keyframes)) return false;
    while (this.entries.length > this.cursor + 1) this.remove(this.entries.length - 1);
    this.append(state, label);
    while (this.entries.length > 1 && (this.entries.length - 1 > this.limits.maxSteps || this.bytes > this.limits.maxBytes)) {
      this.remove(0);
      this.dropped++;
    }
    return true;
  }

  /** Moves the cursor one step back; returns the state to show, or null when at the start. */
  undo(): HistoryStep | null {
    if (!this.canUndo) return null;
    return this.entries[--this.cursor]!.step;
  }

  /** Moves the cursor one step forward; returns the state to show, or null when at the end. */
  redo(): HistoryStep | null {
    if (!this.canRedo) return null;
    return this.entries[++this.cursor]!.step;
  }

  private append(state: SessionState, label: string): void {
    const kKey = keyframesKey(state.keyframes);
    const step: HistoryStep = {
      label,
      document: this.documents.take(state.document, state.document),
      // Copies: the caller's arrays may be views or be reused.
      pose: { root: state.pose.root, rootPosition: [...state.pose.rootPosition], rotations: state.pose.rotations.slice() },
      keyframes: this.keyframeLists.take(kKey, state.keyframes.map((k) => k.slice())),
    };
    const bytes = STEP_OVERHEAD + step.pose.rotations.byteLength + 2 * (label.length + step.pose.root.length);
    this.entries.push({ step, keyframesKey: kKey, bytes });
    this.ownBytes += bytes;
    this.cursor = this.entries.length - 1;
  }

  private remove(i: number): void {
    const [e] = this.entries.splice(i, 1);
    if (!e) return;
    this.ownBytes -= e.bytes;
    this.documents.release(e.step.document);
    this.keyframeLists.release(e.keyframesKey);
    if (i <= this.cursor) this.cursor--;
  }
}
