// Clips for export: a character's motion sampled at a fixed rate as the writers take it (every
// bone's rest-relative rotation and the root's position per frame). Each clip is made on a fresh
// character from the document, so exports are reproducible and never disturb what the viewer
// shows: a still pose, "walk N steps" with turns, and keyframes played back by IK.

import { Quaternion } from 'three';
import { Character, type CharacterDocument } from '../character.js';
import type { Rig, SkeletonDocument } from '../rig.js';
import type { ExportClip, ExportSkeleton } from '../io/node-plan.js';
import { PoseTimeline, type PlaybackOptions } from './keyframes.js';

/** Frames per second when none is asked for. */
export const DEFAULT_FPS = 30;
/** More frames than this in one clip are refused (10 minutes at 60 fps). */
export const MAX_CLIP_FRAMES = 36_000;

/** The index in `rig` of the skeleton document's root (its first joint when it names none): where an exported hierarchy starts. */
export function documentRoot(rig: Rig, skeleton: SkeletonDocument): number {
  return rig.jointIndex(skeleton.root ?? rig.jointNames[0]!);
}

/** The skeleton clips of `rig` are sampled on (`skeleton`, its document, names the hierarchy's root). */
export function exportSkeleton(rig: Rig, skeleton: SkeletonDocument): ExportSkeleton {
  return { joints: rig.jointNames, rest: rig.restPositions(), bones: Uint32Array.from(rig.bones()), root: documentRoot(rig, skeleton) };
}

/** Samples `character` for `frames` frames: `advance(f)` moves it to frame f. */
export function sampleClip(character: Character, name: string, fps: number, frames: number, advance: (frame: number) => void): ExportClip {
  checkRate(fps, frames);
  const bones = character.rig.boneCount;
  const root = documentRoot(character.rig, character.document.skeleton);
  const rotations = new Float32Array(frames * bones * 4);
  const roots = new Float32Array(frames * 3);
  for (let f = 0; f < frames; f++) {
    advance(f);
    rotations.set(character.rig.boneRotations(), f * bones * 4);
    roots.set(character.rig.positions().subarray(3 * root, 3 * root + 3), 3 * f);
  }
  return { name, fps, rotations, roots };
}

/** The walk asked for. */
export interface WalkClipOptions {
  fps?: number;
  /** Turn before each step after the first, radians (positive: to the character's left; the gait caps it at 30°). */
  turnPerStep?: number;
  /**
   * Walk on the spot: the root's forward travel is taken out, so an even number of steps
   * loops (its last frame meets its first). Only for straight walks.
   */
  inPlace?: boolean;
}

/**
 * `steps` steps of the character's walk from its rest pose, one after the other without a pause,
 * sampled until it stands again.
 *
 * # Errors
 * Throws for a character without a gait, a step count outside [1, 1000], a turn with `inPlace`,
 * or a bad rate.
 */
export function walkClip(doc: CharacterDocument, steps: number, options: WalkClipOptions = {}): { skeleton: ExportSkeleton; clip: ExportClip } {
  if (!Number.isInteger(steps) || steps < 1 || steps > 1000) throw new Error(`steps must be a whole number in [1, 1000], got ${steps}`);
  const turn = options.turnPerStep ?? 0;
  if (!Number.isFinite(turn)) throw new Error(`the turn per step must be a finite angle, got ${turn}`);
  if (options.inPlace && turn !== 0) throw new Error('a walk on the spot cannot turn: give no turn, or no inPlace');
  const fps = options.fps ?? DEFAULT_FPS;
  const c = Character.fromJSON(doc);
  try {
    if (!c.gait) throw new Error(`${c.name} has no gait in its file: it can be posed but not walked`);
    const seconds = (doc.gait?.stepSeconds ?? 0.7) * (steps + 1) + 1;
    const frames = Math.ceil(seconds * fps);
    checkRate(fps, frames);
    const dt = 1 / fps;
    let pressed = 0;
    let done = -1;
    const skeleton = exportSkeleton(c.rig, c.document.skeleton);
    const clip = sampleClip(c, `walk ${steps} steps`, fps, frames, (f) => {
      if (f === 0) return;
      const s = c.state()!;
      // Keep one step queued until all are pressed: the steps follow each other without a pause.
      if (pressed < steps && s.pending === 0) {
        // Turned while the previous step is under way, the turn goes to the queued step (a turn
        // while standing would be a step of its own, on the spot).
        if (turn !== 0 && pressed > 0) c.turn(turn);
        c.walk();
        pressed++;
      }
      c.tick(dt);
      const after = c.state()!;
      if (done < 0 && after.steps === steps && after.phase === 'standing') done = f;
    });
    if (done < 0) throw new Error(`the walk did not finish ${steps} steps in ${seconds.toFixed(1)} s`);
    const cut = trimClip(clip, c.rig.boneCount, done + 1);
    if (options.inPlace) {
      takeOutTravel(cut);
      closeLoop(cut, c.rig.boneCount);
    }
    return { skeleton, clip: cut };
  } finally {
    c.dispose();
  }
}

/**
 * The keyframes (joint positions, x, y, z per joint, as the viewer's timeline saves them)
 * played back by IK from the first one, `secondsPerKeyframe` apart.
 *
 * # Errors
 * Throws without keyframes, for keyframes of another skeleton, or a bad rate.
 */
export function keyframesClip(doc: CharacterDocument, keyframes: readonly Float32Array[], options: PlaybackOptions & { fps?: number } = {}): { skeleton: ExportSkeleton; clip: ExportClip } {
  if (keyframes.length === 0) throw new Error('no keyframes: save a pose first');
  const fps = options.fps ?? DEFAULT_FPS;
  const c = Character.fromJSON(doc);
  try {
    const n = c.rig.jointCount;
    keyframes.forEach((k, i) => {
      if (k.length !== 3 * n) throw new Error(`keyframe ${i} has ${k.length / 3} joints; ${c.name} has ${n}`);
      if (!k.every(Number.isFinite)) throw new Error(`keyframe ${i} has a NaN or infinite coordinate`);
    });
    const spk = options.secondsPerKeyframe ?? 1;
    if (!(spk > 0 && spk <= 600)) throw new Error(`seconds per keyframe must be in (0, 600], got ${spk}`);
    // Start on the first keyframe (IK to it from the rest pose), then play the others in turn.
    const start = keyframes[0]!;
    const root = c.rig.jointIndex(c.rig.root);
    const p = c.rig.positions();
    c.rig.translate([start[3 * root]! - p[3 * root]!, start[3 * root + 1]! - p[3 * root + 1]!, start[3 * root + 2]! - p[3 * root + 2]!]);
    const goals = c.rig.jointNames.map((name, j) => (j === root ? -1 : c.rig.setGoal(name, [start[3 * j]!, start[3 * j + 1]!, start[3 * j + 2]!])));
    c.rig.solve({ maxSteps: 500, tolerance: 5e-5 });
    for (const id of goals) if (id >= 0) c.rig.removeGoal(id);
    const timeline = new PoseTimeline();
    for (const k of keyframes.slice(1)) timeline.add(k, c.rig.jointNames);
    // One frame per 1/fps while the timeline plays, then the frame where it has reached the last.
    const frames = Math.round(spk * (keyframes.length - 1) * fps) + 3;
    checkRate(fps, frames);
    let end = keyframes.length === 1 ? 1 : -1;
    const skeleton = exportSkeleton(c.rig, c.document.skeleton);
    const clip = sampleClip(c, 'keyframes', fps, frames, (f) => {
      if (end >= 0) return;
      if (f === 0) timeline.play(c.rig, options);
      else if (!timeline.update(1 / fps)) end = f + 1;
    });
    return { skeleton, clip: trimClip(clip, c.rig.boneCount, end < 0 ? frames : end) };
    return { skeleton, clip };
  } finally {
    c.dispose();
  }
}

/** One frame: the rest pose, or the pose given as bone rotations and the document root's position. */
export function stillClip(doc: CharacterDocument, pose?: { rotations: ArrayLike<number>; root: readonly [number, number, number] }): { skeleton: ExportSkeleton; clip: ExportClip } {
  const c = Character.fromJSON(doc);
  try {
    const skeleton = exportSkeleton(c.rig, c.document.skeleton);
    if (pose) {
      c.rig.setRoot(skeleton.joints[skeleton.root]!);
      c.rig.setPose(pose.rotations, pose.root);
    }
    return { skeleton, clip: sampleClip(c, 'pose', DEFAULT_FPS, 1, () => {}) };
  } finally {
    c.dispose();
  }
}

function checkRate(fps: number, frames: number): void {
  if (!(Number.isFinite(fps) && fps >= 1 && fps <= 240)) throw new Error(`fps must be a number in [1, 240], got ${fps}`);
  if (frames > MAX_CLIP_FRAMES) throw new Error(`the clip would have ${frames} frames; the limit is ${MAX_CLIP_FRAMES}`);
}

function trimClip(clip: ExportClip, bones: number, frames: number): ExportClip {
  return { ...clip, rotations: clip.rotations.slice(0, frames * bones * 4), roots: clip.roots.slice(0, frames * 3) };
}

/**
 * Makes the last frame's rotations equal the first's: the small difference an even number of
 * steps leaves (the solver ends each step within its tolerance, not bit-identical) is spread
 * over the clip, q_f ← slerp(1, q_0 · q_last⁻¹, f / last) · q_f.
 */
function closeLoop(clip: ExportClip, bones: number): void {
  const last = clip.roots.length / 3 - 1;
  if (last < 1) return;
  const d = new Quaternion();
  const q = new Quaternion();
  const step = new Quaternion();
  for (let k = 0; k < bones; k++) {
    q.fromArray(clip.rotations, 4 * (last * bones + k));
    d.fromArray(clip.rotations, 4 * k).multiply(q.invert());
    for (let f = 1; f <= last; f++) {
      const o = 4 * (f * bones + k);
      step.identity().slerp(d, f / last);
      q.fromArray(clip.rotations, o).premultiply(step).normalize().toArray(clip.rotations, o);
    }
    // Exactly the first frame's, sign included.
    clip.rotations.copyWithin(4 * (last * bones + k), 4 * k, 4 * k + 4);
  }
}

/** Subtracts the root's travel (and any height change), spread evenly over the clip: the walk stays on the spot. */
function takeOutTravel(clip: ExportClip): void {
  const frames = clip.roots.length / 3;
  const d = [0, 1, 2].map((c) => clip.roots[3 * (frames - 1) + c]! - clip.roots[c]!);
  for (let f = 0; f < frames; f++) {
    const s = frames > 1 ? f / (frames - 1) : 0;
    for (let c = 0; c < 3; c++) clip.roots[3 * f + c] = clip.roots[3 * f + c]! - s * d[c]!;
  }
}
