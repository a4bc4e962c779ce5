// The last seconds of what a character did (dragged, walked, played), kept as a clip: every
// bone's rotation and the root joint's position sampled at a fixed rate into ring buffers sized
// once per character, so recording allocates nothing per frame.

import type { ExportClip } from '../io/node-plan.js';

/** What the recorder reads each frame (the library's `Rig` fits). */
export interface RecordedRig {
  readonly boneCount: number;
  boneRotations(): Float32Array;
  positions(): Float32Array;
}

export class PoseRecorder {
  private rotations = new Float32Array(0);
  private roots = new Float32Array(0);
  private bones = -1;
  private root = 0;
  private frames = 0;
  private next = 0;
  private clock = 0;
  private samples = 0;

  /** Keeps the last `seconds` at `fps` frames per second. */
  constructor(readonly seconds = 10, readonly fps = 30) {
    if (!(seconds > 0 && fps > 0 && seconds * fps <= 36_000)) throw new Error(`a recording keeps 1 to 36000 frames: ${seconds} s at ${fps} fps`);
  }

  /** Frames sampled since the last reset (kept or already dropped). */
  get taken(): number {
    return this.samples;
  }

  /** Frames kept now. */
  get length(): number {
    return this.frames;
  }

  /** Forgets what was recorded; the next `record` starts a new take of a rig whose root joint (the exported hierarchy's) is `root`. */
  reset(root = 0): void {
    this.frames = 0;
    this.next = 0;
    this.clock = 0;
    this.samples = 0;
    this.bones = -1;
    this.root = root;
  }

  /** Advances by `dt` seconds, sampling the rig's pose at each 1/fps boundary crossed (at most one per call). */
  record(rig: RecordedRig, dt: number): void {
    if (this.bones !== rig.boneCount) {
      const capacity = Math.round(this.seconds * this.fps);
      this.bones = rig.boneCount;
      if (this.rotations.length !== capacity * 4 * this.bones) this.rotations = new Float32Array(capacity * 4 * this.bones);
      if (this.roots.length !== capacity * 3) this.roots = new Float32Array(capacity * 3);
      this.frames = 0;
      this.next = 0;
      this.clock = 1 / this.fps; // the first call samples
    }
    this.clock += dt;
    if (this.clock < 1 / this.fps) return;
    this.clock %= 1 / this.fps;
    const capacity = this.roots.length / 3;
    // No subarray views: nothing allocated per frame.
    this.rotations.set(rig.boneRotations(), this.next * 4 * this.bones);
    const p = rig.positions();
    for (let c = 0; c < 3; c++) this.roots[3 * this.next + c] = p[3 * this.root + c]!;
    this.next = (this.next + 1) % capacity;
    this.frames = Math.min(capacity, this.frames + 1);
    this.samples++;
  }

  /**
   * The recorded frames, oldest first, as a clip (copies).
   * @throws Error when nothing has been recorded
   */
  clip(name = `last ${this.seconds} s`): ExportClip {
    if (this.frames === 0) throw new Error('nothing recorded yet: move the character first');
    const capacity = this.roots.length / 3;
    const start = (this.next - this.frames + capacity) % capacity;
    const rotations = new Float32Array(this.frames * 4 * this.bones);
    const roots = new Float32Array(this.frames * 3);
    for (let f = 0; f < this.frames; f++) {
      const k = (start + f) % capacity;
      rotations.set(this.rotations.subarray(k * 4 * this.bones, (k + 1) * 4 * this.bones), f * 4 * this.bones);
      roots.set(this.roots.subarray(3 * k, 3 * k + 3), 3 * f);
    }
    return { name, fps: this.fps, rotations, roots };
  }
}
