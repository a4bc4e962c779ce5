// Abuse of the app (dist/) in real headless Chromium: 100 presses of Space, one a frame, a
// joint dragged far out of reach and back with real pointer events, 100 character switches,
// repeated window resizes. After each: frames still advance, bones keep their lengths (1e-5
// relative), and the console stays free of errors.
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { useApp, waitFrames as frames } from '../support/app-page.js';

const app = useApp('/abuse/', [480, 320]);
const open = app.open;

/** Largest relative change of a bone length from the rest pose, in the page. */
function worstBone(page: Page): Promise<number> {
  return page.evaluate(() => {
    const rig = window.skeg!.viewer.character!.rig;
    const [p, r, b] = [rig.positions(), rig.restPositions(), rig.bones()];
    const len = (q: ArrayLike<number>, i: number, j: number) => Math.hypot(q[3 * i]! - q[3 * j]!, q[3 * i + 1]! - q[3 * j + 1]!, q[3 * i + 2]! - q[3 * j + 2]!);
    let worst = 0;
    for (let k = 0; k < b.length; k += 2) {
      const l0 = len(r, b[k]!, b[k + 1]!);
      worst = Math.max(worst, Math.abs(len(p, b[k]!, b[k + 1]!) - l0) / l0);
    }
    return worst;
  });
}

describe('the app under abuse', () => {
  it('takes 100 presses of Space, one a frame, and ends standing on its rails', async () => {
    const page = await open();
    const presses = 100;
    const t0 = Date.now();
    // One press a frame (a key mashed, for well over a step of 0.7 s): presses land while it
    // stands, during a step with nothing queued, and with one queued.
    for (let k = 0; k < presses; k++) {
      await page.keyboard.press('Space');
      await page.evaluate(() => new Promise(requestAnimationFrame)); // the next frame (after the app's tick in it)
    }
    const pressing = Date.now() - t0;
    await page.waitForFunction(() => window.skeg!.viewer.character!.state()!.phase === 'standing', null, { timeout: 60_000 });
    const s = await page.evaluate(() => window.skeg!.viewer.character!.state()!);
    console.log(`100 presses in ${pressing} ms: ${s.steps} steps, ${s.dropped} dropped`);
    // 100 frames are at least 1.67 s of walk (at most 60 a second): past two steps' end, so the
    // queue filled again after a queued press became a step.
    expect(s.steps).toBeGreaterThanOrEqual(3);
    expect(s.pending).toBe(0);
    // Each press is counted once (Gait::walk in rust/src/gait.rs): it starts a step when
    // standing, is queued when none is (a queued press becomes a step when the current one
    // ends), or is dropped. Standing, nothing queued: every press is a step or a drop.
    expect(s.steps + s.pending + s.dropped).toBe(presses);
    expect(s.maxRailError).toBeLessThan(1e-4);
    expect(s.maxDip).toBeLessThan(2e-4);
    expect(await worstBone(page)).toBeLessThan(1e-5);
    await frames(page, 3);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('drags a joint far out of reach and back: it stretches, returns under the cursor, bones rigid', async () => {
    const page = await open('?mode=interactive', 560, 380);
    const box = (await page.locator('canvas').boundingBox())!;
    const [sx, sy] = await page.evaluate(() => window.skeg!.viewer.jointScreenPosition('flipperL'));
    await page.mouse.move(box.x + sx, box.y + sy);
    await frames(page, 1);
    await page.mouse.down();
    // To the far corner of the canvas (metres beyond the arm's reach) and back, in 10 moves each way.
    const [fx, fy] = [box.width - 4, 4];
    const path = [...Array.from({ length: 10 }, (_, k) => (k + 1) / 10), ...Array.from({ length: 10 }, (_, k) => 1 - (k + 1) / 10)];
    let farStatus = '';
    for (const [i, t] of path.entries()) {
      await page.mouse.move(box.x + sx + (fx - sx) * t, box.y + sy + (fy - sy) * t);
      await frames(page, 2);
      if (i === 9) {
        await frames(page, 20);
        farStatus = await page.evaluate(() => window.skeg!.viewer.status);
        expect(await worstBone(page)).toBeLessThan(1e-5);
      }
    }
    await frames(page, 30);
    await page.mouse.up();
    await frames(page, 2);
    const back = await page.evaluate(() => window.skeg!.viewer.jointScreenPosition('flipperL'));
    expect(farStatus).toMatch(/unreachable|stalled|moving/);
    expect(Math.hypot(back[0] - sx, back[1] - sy)).toBeLessThan(6);
    expect(await worstBone(page)).toBeLessThan(1e-5);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('switches character 100 times and keeps drawing, WASM memory within 0.5 MB of its size after 9 switches', async () => {
    const page = await open();
    const result = await page.evaluate(async () => {
      const skeg = window.skeg!;
      const names = ['penguin', 'barbapapa', 'noseguy'];
      const bytes = () => skeg.viewer.character!.body.positions().buffer.byteLength;
      let afterFirstRound = 0;
      for (let k = 0; k < 100; k++) {
        await skeg.loadCharacter(names[k % 3]!);
        if (k === 8) afterFirstRound = bytes();
      }
      return { name: skeg.viewer.character!.name, afterFirstRound, end: bytes(), errors: skeg.errors.length };
    });
    console.log(`100 switches: WASM memory ${result.afterFirstRound} bytes after 9, ${result.end} after 100`);
    expect(result.name).toBe('penguin'); // the 100th is names[99 % 3]
    // README: 2.42 MB after 9 switches, 2.69 MB after 100 (allocator growth, not per-switch
    // linear; 20.8 → 24.1 MB with the former fixed buffers); measured now 2.42 → 2.42 MB. The
    // bound is twice the published growth of 0.27 MB (was 1 MB).
    expect(result.end - result.afterFirstRound).toBeLessThan(512 * 1024);
    expect(result.errors).toBe(0);
    await frames(page, 5);
    expect(await worstBone(page)).toBeLessThan(1e-5);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('survives repeated window resizes and draws at the final size', async () => {
    const page = await open();
    for (let k = 0; k < 30; k++) {
      await page.setViewportSize({ width: 200 + ((k * 137) % 700), height: 150 + ((k * 91) % 450) });
      if (k % 3 === 0) await frames(page, 1);
    }
    await page.setViewportSize({ width: 640, height: 400 });
    await frames(page, 10);
    const size = await page.evaluate(() => {
      const c = window.skeg!.viewer.canvas;
      return [c.clientWidth, c.clientHeight, window.skeg!.viewer.times.triangles];
    });
    // The canvas fills the page at its final size; the body whole (BENCHMARKS: the walking
    // penguin is 9 080 triangles; measured 9 068 here). Were: width > 300, triangles > 1 000.
    expect(size.slice(0, 2)).toEqual([640, 400]);
    expect(Math.abs(size[2]! - 9080) / 9080).toBeLessThan(0.03);
    await page.keyboard.press('Space');
    await page.waitForFunction(() => window.skeg!.viewer.character!.state()!.steps >= 1, null, { timeout: 60_000 });
    expect(await worstBone(page)).toBeLessThan(1e-5);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });
});
