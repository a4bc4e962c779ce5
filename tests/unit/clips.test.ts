// Clips made for export on fresh characters through the real WASM build: a walk of N steps
// (with turns, or on the spot looping), keyframes reached by IK, a still pose; bad requests
// refused with a message.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { Character, parseCharacter } from '../../web/src/character.js';
import { keyframesClip, stillClip, walkClip } from '../../web/src/anim/clips.js';
import { loadSkeg } from '../support/wasm-node.js';

const doc = (name: string) => parseCharacter(readFileSync(new URL(`../../public/characters/${name}.json`, import.meta.url), 'utf8'));

/** Largest difference between two frames' bone rotations (as 1 − |dot|, sign-free) and root positions (metres). */
function frameGap(clip: { rotations: Float32Array; roots: Float32Array }, bones: number, a: number, b: number): { rotation: number; root: number } {
  let rotation = 0;
  for (let k = 0; k < bones; k++) {
    let dot = 0;
    for (let c = 0; c < 4; c++) dot += clip.rotations[4 * (a * bones + k) + c]! * clip.rotations[4 * (b * bones + k) + c]!;
    rotation = Math.max(rotation, 1 - Math.abs(dot));
  }
  const root = Math.hypot(...[0, 1, 2].map((c) => clip.roots[3 * a + c]! - clip.roots[3 * b + c]!));
  return { rotation, root };
}

beforeAll(loadSkeg);

describe('walk clips', () => {
  it.each(['penguin', 'barbapapa', 'noseguy'])('%s: 8 steps end standing N/2 strides ahead, without a pause between steps', (name) => {
    const d = doc(name);
    const { skeleton, clip } = walkClip(d, 8, { fps: 30 });
    const frames = clip.roots.length / 3;
    const stepSeconds = d.gait!.stepSeconds ?? 0.7;
    // 8 steps back to back (8 × stepSeconds at 30 fps: 168, 216, 144 frames), plus the frames to settle.
    expect(frames).toBe({ penguin: 169, barbapapa: 225, noseguy: 145 }[name]);
    expect(frames / 30).toBeGreaterThan(8 * stepSeconds);
    expect(skeleton.joints[skeleton.root]).toBe(d.skeleton.root ?? d.skeleton.joints[0]!.name);
    const bones = skeleton.bones.length / 2;
    // Rotations and roots are finite unit quaternions and real positions throughout.
    for (let f = 0; f < frames; f++) {
      // (measured: within 3.0e-8, f32)
      for (let k = 0; k < bones; k++) expect(Math.abs(Math.hypot(...clip.rotations.subarray(4 * (f * bones + k), 4 * (f * bones + k) + 4)) - 1)).toBeLessThan(1e-7);
    }
    // The root (a foot, or the body) has travelled 4 strides forward (+z) in all (measured: within 2.6e-8 m).
    const travel = clip.roots[3 * (frames - 1) + 2]! - clip.roots[2]!;
    expect(Math.abs(travel - 4 * d.gait!.stride!)).toBeLessThan(1e-7);
  });

  it('penguin on the spot, 2 and 4 steps: the last frame meets the first (the clip loops)', () => {
    for (const steps of [2, 4]) {
      const { skeleton, clip } = walkClip(doc('penguin'), steps, { inPlace: true });
      const gap = frameGap(clip, skeleton.bones.length / 2, 0, clip.roots.length / 3 - 1);
      expect(gap).toEqual({ root: 0, rotation: 0 });
    }
  });

  it('turns: 7 steps turning 15° before each step after the first head 90° to the left', () => {
    const d = doc('penguin');
    const { clip } = walkClip(d, 7, { turnPerStep: (15 * Math.PI) / 180 });
    const c = Character.fromJSON(d);
    const frames = clip.roots.length / 3;
    const bones = c.rig.boneCount;
    c.rig.setPose(clip.rotations.subarray(4 * bones * (frames - 1), 4 * bones * frames), [clip.roots[3 * frames - 3]!, clip.roots[3 * frames - 2]!, clip.roots[3 * frames - 1]!]);
    // The beak points along the heading: left of +z by 90° is +x.
    const beak = c.rig.jointPosition('beak');
    const head = c.rig.jointPosition('head');
    const heading = Math.atan2(beak[0] - head[0], beak[2] - head[2]);
    // Measured: 0.015 rad short.
    expect(Math.abs(heading - Math.PI / 2)).toBeLessThan(0.04);
    c.dispose();
  });

  it('refuses what cannot be walked, with a message', () => {
    expect(() => walkClip(doc('penguin'), 0)).toThrow('steps must be a whole number in [1, 1000], got 0');
    expect(() => walkClip(doc('penguin'), 2.5)).toThrow('steps must be a whole number in [1, 1000], got 2.5');
    expect(() => walkClip(doc('penguin'), 2, { fps: 0 })).toThrow('fps must be a number in [1, 240], got 0');
    expect(() => walkClip(doc('penguin'), 2, { inPlace: true, turnPerStep: 0.1 })).toThrow('a walk on the spot cannot turn');
    const { gait: _, ...still } = doc('penguin');
    expect(() => walkClip(still, 2)).toThrow(/has no gait in its file/);
  });
});

describe('keyframes and still clips', () => {
  it('penguin: two saved poses are reached at their times within 0.015 mm', () => {
    const d = doc('penguin');
    const c = Character.fromJSON(d);
    const first = Float32Array.from(c.rig.positions());
    c.rig.setGoal('flipperL', [0.3, 0.6, 0.1]);
    c.rig.solve({ maxSteps: 100 });
    const second = Float32Array.from(c.rig.positions());
    c.dispose();
    const { skeleton, clip } = keyframesClip(d, [first, second], { fps: 30, secondsPerKeyframe: 0.5 });
    const frames = clip.roots.length / 3;
    // 0.5 s from the first keyframe to the second at 30 fps: 15 + 3 frames planned (clips.ts), trimmed to 17 once reached.
    expect(frames).toBe(17);
    // Replay the last frame on a rig: the flipper is where the second keyframe put it.
    const r = Character.fromJSON(d);
    r.rig.setRoot(skeleton.joints[skeleton.root]!);
    const bones = r.rig.boneCount;
    r.rig.setPose(clip.rotations.subarray(4 * bones * (frames - 1)), [clip.roots[3 * frames - 3]!, clip.roots[3 * frames - 2]!, clip.roots[3 * frames - 1]!]);
    const p = r.rig.positions();
    let worst = 0;
    for (let j = 0; j < p.length / 3; j++) worst = Math.max(worst, Math.hypot(p[3 * j]! - second[3 * j]!, p[3 * j + 1]! - second[3 * j + 1]!, p[3 * j + 2]! - second[3 * j + 2]!));
    // Measured: 5.5e-6 m.
    expect(worst).toBeLessThan(1.5e-5);
    r.dispose();
    expect(() => keyframesClip(d, [])).toThrow('no keyframes: save a pose first');
    expect(() => keyframesClip(d, [new Float32Array(6)])).toThrow(/keyframe 0 has 2 joints; penguin has \d+/);
  });

  it('a still clip is one frame of the rest pose', () => {
    const { clip } = stillClip(doc('noseguy'));
    expect(clip.roots.length).toBe(3);
    expect(Array.from(clip.rotations)).toEqual(Array.from({ length: clip.rotations.length }, (_, i) => (i % 4 === 3 ? 1 : 0)));
  });
});
