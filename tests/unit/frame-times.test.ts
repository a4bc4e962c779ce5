// The animation loop's clock: at a low frame rate every frame advances its whole interval (the
// walk sub-steps it), up to MAX_DT; a longer gap (a background tab) advances MAX_DT.
import { describe, expect, it } from 'vitest';
import { FrameTimer, MAX_DT } from '../../web/src/viewer/frame-times.js';

describe('FrameTimer', () => {
  it('gives 0 for the first frame, then each interval: 1/60 s, 0.2 s at 5 fps, 0.5 s at 2 fps', () => {
    const t = new FrameTimer();
    expect(t.tick(1000)).toBe(0);
    expect(t.tick(1000 + 1000 / 60)).toBeCloseTo(1 / 60, 12);
    expect(t.tick(1200 + 1000 / 60)).toBeCloseTo(0.2, 12);
    expect(t.tick(1700 + 1000 / 60)).toBeCloseTo(0.5, 12);
  });

  it('advances at most MAX_DT (0.5 s) after a long gap, and 0 after a stop', () => {
    const t = new FrameTimer();
    t.tick(0);
    expect(MAX_DT).toBe(0.5);
    expect(t.tick(60_000)).toBe(MAX_DT);
    t.stop();
    expect(t.tick(90_000)).toBe(0);
  });
});
