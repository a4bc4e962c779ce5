// Frame timing: the animation loop's frame time and rate, and the split of each update into
// IK, mesh and render, as exponential moving averages the app shows and benchmarks read.

/** Frame-time split in milliseconds (exponential moving averages). */
export interface FrameTimes {
  ik: number;
  mesh: number;
  render: number;
  frame: number;
  fps: number;
  triangles: number;
}

/** Weight of a new update's split (the first one is taken whole). */
const SPLIT_RATE = 0.1;
/** Weight of a new frame interval. */
const FRAME_RATE = 0.05;
/**
 * Longest step of the animation (seconds): a frame at 2 fps advances its whole interval (the
 * walk sub-steps it in Rust, at most 30 sub-ticks of 1/60 s: gait's MAX_TICK); a longer gap, a
 * tab in the background, advances this much and does not fling the walk.
 */
export const MAX_DT = 0.5;

export class FrameTimer {
  readonly times: FrameTimes = { ik: 0, mesh: 0, render: 0, frame: 0, fps: 0, triangles: 0 };
  private lastTime = -1;

  /** An animation frame at `now` (ms): the seconds to advance (0 for the first frame after a start). */
  tick(now: number): number {
    const dt = this.lastTime < 0 ? 0 : Math.min(MAX_DT, (now - this.lastTime) / 1000);
    if (this.lastTime >= 0) {
      this.times.frame += FRAME_RATE * (now - this.lastTime - this.times.frame);
      this.times.fps = 1000 / Math.max(1e-3, this.times.frame);
    }
    this.lastTime = now;
    return dt;
  }

  /** The loop stopped: the next `tick` starts afresh. */
  stop(): void {
    this.lastTime = -1;
  }

  /** One update's marks (ms): started, IK done, mesh done, rendered. */
  record(first: boolean, t0: number, t1: number, t2: number, t3: number, triangles: number): void {
    const a = first ? 1 : SPLIT_RATE;
    const t = this.times;
    t.ik += a * (t1 - t0 - t.ik);
    t.mesh += a * (t2 - t1 - t.mesh);
    t.render += a * (t3 - t2 - t.render);
    t.triangles = triangles;
  }
}
