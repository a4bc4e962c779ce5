// The undo/redo history (web/src/session/history.ts): bounds in steps and bytes, equal
// documents stored once, redo dropped by a new edit. Plain data: no WASM needed.
import { describe, expect, it } from 'vitest';
import { History, type SessionState } from '../../web/src/session/history.js';
import { BUILT_IN_CHARACTERS } from '../../web/src/characters.js';

const PENGUIN = JSON.stringify(BUILT_IN_CHARACTERS.penguin);
const BARBAPAPA = JSON.stringify(BUILT_IN_CHARACTERS.barbapapa);

/** A state of `bones` bones whose first rotation component is `x`. */
function state(x: number, document = PENGUIN, bones = 20, keyframes: Float32Array[] = []): SessionState {
  const rotations = new Float32Array(4 * bones);
  for (let b = 0; b < bones; b++) rotations[4 * b + 3] = 1;
  rotations[0] = x;
  return { document, pose: { root: 'footL', rootPosition: [0.1, 0, x], rotations }, keyframes };
}

describe('History', () => {
  it('undoes to the start and redoes to the end, state by state', () => {
    const h = new History();
    h.reset(state(0), 'load');
    for (let i = 1; i <= 5; i++) expect(h.push(state(i / 10), `drag ${i}`)).toBe(true);
    expect([h.undoSteps, h.redoSteps, h.undoLabel]).toEqual([5, 0, 'drag 5']);
    const back: number[] = [];
    for (let s; (s = h.undo()); ) back.push(s.pose.rotations[0]!);
    expect(back.map((v) => Math.round(v * 10))).toEqual([4, 3, 2, 1, 0]);
    expect(h.undo()).toBeNull();
    expect([h.canUndo, h.canRedo, h.redoLabel]).toEqual([false, true, 'drag 1']);
    const forward: number[] = [];
    for (let s; (s = h.redo()); ) forward.push(s.pose.rotations[0]!);
    expect(forward.map((v) => Math.round(v * 10))).toEqual([1, 2, 3, 4, 5]);
    expect(h.redo()).toBeNull();
  });

  it('a new edit after an undo drops what could be redone', () => {
    const h = new History();
    h.reset(state(0));
    h.push(state(0.1), 'a');
    h.push(state(0.2), 'b');
    h.push(state(0.3), 'c');
    h.undo();
    h.undo();
    expect(h.redoSteps).toBe(2);
    h.push(state(0.9), 'd');
    expect([h.redoSteps, h.undoSteps, h.length, h.canRedo]).toEqual([0, 2, 3, false]);
    expect(h.current!.label).toBe('d');
    expect(h.undo()!.label).toBe('a');
  });

  it('records nothing for a state equal to the current one (a click that moved nothing)', () => {
    const h = new History();
    h.reset(state(0.5));
    expect(h.push(state(0.5), 'click')).toBe(false);
    expect(h.length).toBe(1);
    // One bit of one rotation is a change.
    const s = state(0.5);
    s.pose.rotations[5] = Math.fround(1e-7);
    expect(h.push(s, 'nudge')).toBe(true);
    const r = state(0.5);
    r.pose.root = 'belly';
    expect(h.push(r, 'root')).toBe(true);
    expect(h.length).toBe(3);
  });

  it('stores equal documents once, however many steps share them', () => {
    const h = new History();
    h.reset(state(0));
    for (let i = 1; i <= 100; i++) h.push(state(i / 1000, PENGUIN.slice()), `drag ${i}`);
    expect(h.documentCount).toBe(1);
    const onePose = 4 * 4 * 20;
    // 101 poses and one document: far less than 101 documents.
    expect(h.bytes).toBeLessThan(2 * PENGUIN.length + 101 * (onePose + 400));
    expect(h.bytes).toBeGreaterThan(2 * PENGUIN.length + 101 * onePose);
    h.push(state(1, BARBAPAPA), 'load barbapapa');
    h.push(state(2, BARBAPAPA), 'drag');
    h.push(state(3, PENGUIN), 'load penguin');
    expect(h.documentCount).toBe(2);
  });

  it('keeps at most maxSteps steps, dropping the oldest; its byte count stays under the budget', () => {
    const h = new History({ maxSteps: 200 });
    h.reset(state(0), 'load');
    for (let i = 1; i <= 300; i++) h.push(state(i), `drag ${i}`);
    expect(h.undoSteps).toBe(200);
    expect(h.length).toBe(201);
    expect(h.dropped).toBe(100);
    let oldest = null;
    for (let s; (s = h.undo()); ) oldest = s;
    // The start and the first 99 drags went: the oldest kept is drag 100.
    expect(oldest!.label).toBe('drag 100');
    expect(oldest!.pose.rotations[0]).toBe(100);
    expect(h.bytes).toBeLessThan(h.limits.maxBytes);
  });

  it('keeps within its byte budget by dropping the oldest steps, documents included', () => {
    const budget = 256 * 1024;
    const h = new History({ maxSteps: 10_000, maxBytes: budget });
    h.reset(state(0));
    // Each step a different document (a builder edit) of ~10 kB of text: ~20 kB in UTF-16.
    const docs = Array.from({ length: 60 }, (_, i) => JSON.stringify({ ...BUILT_IN_CHARACTERS.penguin, name: `penguin ${i}`, pad: 'x'.repeat(6000) }));
    for (let i = 0; i < docs.length; i++) {
      h.push(state(i, docs[i]), `edit ${i}`);
      expect(h.bytes).toBeLessThanOrEqual(budget);
    }
    expect(h.dropped).toBe(49);
    expect(h.documentCount).toBe(h.length);
    expect(h.current!.document).toBe(docs[59]);
  });

  it('shares equal keyframe lists and copies what it is given', () => {
    const h = new History();
    const frames = [new Float32Array([1, 2, 3]), new Float32Array([4, 5, 6])];
    h.reset(state(0, PENGUIN, 20, frames));
    h.push(state(1, PENGUIN, 20, frames.map((f) => f.slice())), 'drag');
    expect(h.at(0)!.keyframes).toBe(h.at(1)!.keyframes);
    frames[0]![0] = 99;
    expect(h.current!.keyframes[0]![0]).toBe(1);
    expect(h.push(state(1, PENGUIN, 20, [...frames.map((f) => f.slice()), new Float32Array(3)]), 'keyframe')).toBe(true);
    expect(h.current!.keyframes.length).toBe(3);
  });

  it('refuses limits that cannot hold a history', () => {
    expect(() => new History({ maxSteps: 0 })).toThrow(/maxSteps must be an integer ≥ 1, got 0/);
    expect(() => new History({ maxBytes: 10 })).toThrow(/maxBytes must be at least 1024, got 10/);
  });
});
