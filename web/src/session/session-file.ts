// A session state as JSON text: what autosave writes to localStorage and what a share link
// carries (compressed). `{ format: 'skeg-session', version: 1, character, pose, keyframes }`,
// numbers as JavaScript prints them (an f32 prints and reads back exactly). Reading checks the
// shape and says what is wrong; the character itself is checked when the viewer builds it.

import type { SessionState } from './history.js';

export const SESSION_FORMAT = 'skeg-session';
export const SESSION_VERSION = 1;

/** The JSON text of a state (`keyframes: false` leaves them out, as a share link does). */
export function sessionToJson(state: SessionState, { keyframes = true } = {}): string {
  return JSON.stringify({
    format: SESSION_FORMAT,
    version: SESSION_VERSION,
    character: JSON.parse(state.document) as unknown,
    pose: { root: state.pose.root, rootPosition: state.pose.rootPosition, rotations: Array.from(state.pose.rotations) },
    keyframes: keyframes ? state.keyframes.map((k) => Array.from(k)) : [],
  });
}

function numbers(v: unknown, what: string, multipleOf: number): Float32Array {
  if (!Array.isArray(v) || v.length % multipleOf !== 0 || !v.every((x) => typeof x === 'number' && Number.isFinite(x))) {
    throw new Error(`${what} must be a list of finite numbers (${multipleOf} per item)`);
  }
  return Float32Array.from(v as number[]);
}

/**
 * The state in a session's JSON text.
 * @throws Error saying what is wrong (not JSON, not a Skeg session, a newer version, a bad pose)
 */
export function sessionFromJson(text: string): SessionState {
  let data: unknown;
  try {
    data = JSON.parse(text);
  } catch {
    throw new Error('it is not JSON');
  }
  const d = data as Record<string, unknown> | null;
  if (d === null || typeof d !== 'object' || d.format !== SESSION_FORMAT) throw new Error(`it is not a Skeg session (no "format": "${SESSION_FORMAT}")`);
  if (d.version !== SESSION_VERSION) throw new Error(`it is a Skeg session of version ${String(d.version)}; this page reads version ${SESSION_VERSION}`);
  if (d.character === null || typeof d.character !== 'object') throw new Error('it has no character');
  const pose = d.pose as Record<string, unknown> | null;
  if (pose === null || typeof pose !== 'object' || typeof pose.root !== 'string') throw new Error('its pose has no root joint');
  const rootPosition = numbers(pose.rootPosition, 'pose.rootPosition', 3);
  if (rootPosition.length !== 3) throw new Error('pose.rootPosition must be 3 numbers');
  const frames = d.keyframes ?? [];
  if (!Array.isArray(frames)) throw new Error('keyframes must be a list');
  return {
    document: JSON.stringify(d.character),
    pose: { root: pose.root, rootPosition: [rootPosition[0]!, rootPosition[1]!, rootPosition[2]!], rotations: numbers(pose.rotations, 'pose.rotations', 4) },
    keyframes: frames.map((f, i) => numbers(f, `keyframe ${i + 1}`, 3)),
  };
}
