// Autosave: the history's current state (character, pose, keyframes) in localStorage, written
// a moment after each change (debounced) and at once when the page is hidden, read back when
// the app starts. Nothing is kept for a built-in character at rest without keyframes (nothing
// to lose), so a fresh start stays fresh. A corrupt or foreign entry is reported and ignored.

import { BUILT_IN_CHARACTERS } from '../characters.js';
import type { SessionState } from './history.js';
import { sessionFromJson, sessionToJson } from './session-file.js';

export const AUTOSAVE_KEY = 'skeg.session';

/** What `load` found. */
export type AutosaveRead = { state: SessionState } | { error: string } | null;

const BUILT_IN_TEXTS = new Set(Object.values(BUILT_IN_CHARACTERS).map((doc) => JSON.stringify(doc)));

/** True for a state worth no autosave: a built-in character in its rest pose, no keyframes. */
export function isPristine(state: SessionState): boolean {
  if (state.keyframes.length > 0 || !BUILT_IN_TEXTS.has(state.document)) return false;
  const r = state.pose.rotations;
  for (let b = 0; b < r.length; b += 4) if (r[b] !== 0 || r[b + 1] !== 0 || r[b + 2] !== 0 || r[b + 3] !== 1) return false;
  const doc = JSON.parse(state.document) as { skeleton: { root?: string; joints: { name: string; position: number[] }[] } };
  const joints = doc.skeleton.joints;
  if (state.pose.root !== (doc.skeleton.root ?? joints[0]?.name)) return false;
  const rest = joints.find((j) => j.name === state.pose.root)?.position;
  return !!rest && rest.every((v, i) => Math.fround(v) === state.pose.rootPosition[i]);
}

export interface AutosaveOptions {
  /** Where (default: `localStorage`). */
  storage?: Storage;
  key?: string;
  /** Milliseconds from the last change to the write (default 400). */
  delay?: number;
  /** A write failed (storage full or off): reported once per message. */
  onError?(message: string): void;
}

export class Autosave {
  private readonly storage: Storage | null;
  private readonly key: string;
  private readonly delay: number;
  private timer: ReturnType<typeof setTimeout> | null = null;
  private pending: (() => SessionState | null) | null = null;
  private lastError = '';
  /** Writes so far (entries written or removed). */
  writes = 0;

  constructor(private readonly options: AutosaveOptions = {}) {
    this.storage = options.storage ?? (typeof localStorage === 'undefined' ? null : localStorage);
    this.key = options.key ?? AUTOSAVE_KEY;
    this.delay = options.delay ?? 400;
  }

  /** The saved state, an error saying why the entry cannot be used, or null when there is none. */
  load(): AutosaveRead {
    let text: string | null;
    try {
      text = this.storage?.getItem(this.key) ?? null;
    } catch (e) {
      return { error: `the saved session could not be read (${e instanceof Error ? e.message : String(e)})` };
    }
    if (text === null) return null;
    try {
      return { state: sessionFromJson(text) };
    } catch (e) {
      return { error: `the saved session was ignored: ${e instanceof Error ? e.message : String(e)}` };
    }
  }

  /** Writes `read()`'s state after the delay (later calls within it replace the earlier). */
  schedule(read: () => SessionState | null): void {
    this.pending = read;
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = setTimeout(() => this.flush(), this.delay);
  }

  /** Writes a scheduled state now (page hidden, tests). */
  flush(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
    const read = this.pending;
    this.pending = null;
    if (read) this.write(read());
  }

  /** Forgets the saved session (and any scheduled write). */
  clear(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
    this.pending = null;
    this.write(null);
  }

  private write(state: SessionState | null): void {
    if (!this.storage) return;
    try {
      if (state === null || isPristine(state)) this.storage.removeItem(this.key);
      else this.storage.setItem(this.key, sessionToJson(state));
      this.writes++;
      this.lastError = '';
    } catch (e) {
      const message = `autosave failed: ${e instanceof Error ? e.message : String(e)}`;
      if (message !== this.lastError) this.options.onError?.(message);
      this.lastError = message;
    }
  }
}
