// Browser soak of the app (dist/) in real headless Chromium: thousands of frames driven from
// page.evaluate (viewer.update(1/60) in a loop, the rAF loop stopped, so it runs as fast as the
// machine allows), walking then dragging; WASM memory (memory.buffer.byteLength) must not grow
// after warm-up, the JS heap (CDP Runtime.getHeapUsage after a forced GC) must stay within a
// small bound, and bones keep their lengths. SKEG_SOAK_FRAMES sets the count (long run).
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import type { Browser } from '../support/browser.js';
import { useApp } from '../support/app-page.js';

const FRAMES = Number(process.env.SKEG_SOAK_FRAMES ?? 1000);
const app = useApp('/soak/');

/** Drives `n` frames of 1/60 s in the page; in interactive mode a goal follows a loop out of reach and back. */
function drive(page: Page, n: number, from: number): Promise<number> {
  return page.evaluate(
    ({ n, from }) => {
      const v = window.skeg!.viewer;
      const rig = v.character!.rig;
      const goal = v.settings.mode === 'interactive' ? rig.setGoal('flipperL', rig.jointPosition('flipperL')) : -1;
      for (let f = from; f < from + n; f++) {
        if (goal >= 0) {
          const t = (f / 600) * 2 * Math.PI;
          rig.setGoalTarget(goal, [0.3 + 0.9 * Math.sin(t), 0.6 + 0.7 * Math.sin(2 * t), 0.6 * Math.cos(t)]);
        }
        v.update(1 / 60);
      }
      if (goal >= 0) rig.removeGoal(goal);
      return v.frames;
    },
    { n, from },
  );
}

async function memory(page: Page, cdp: Awaited<ReturnType<Browser['context']['newCDPSession']>>) {
  await cdp.send('HeapProfiler.collectGarbage');
  const heap = await cdp.send('Runtime.getHeapUsage');
  const wasm = await page.evaluate(() => window.skeg!.viewer.character!.body.positions().buffer.byteLength);
  return { heap: heap.usedSize, wasm };
}

describe('browser soak', () => {
  it(`draws ${FRAMES} frames walking and ${FRAMES} dragging with WASM memory flat and the JS heap bounded`, async () => {
    const page = await app.browser.newPage(200, 150); // small: SwiftShader renders on the CPU
    await page.goto(app.server.url + '?mode=walk', { waitUntil: 'load' });
    await page.waitForFunction(() => window.skeg?.ready === true && window.skeg.viewer.frames > 2, null, { timeout: 30_000 });
    const cdp = await page.context().newCDPSession(page);
    await page.evaluate(() => {
      const v = window.skeg!.viewer;
      v.stop();
      v.applySettings({ autoWalk: true });
    });
    await drive(page, 200, 0); // warm-up: buffers, views, shaders
    const start = await memory(page, cdp);
    const frames0 = await page.evaluate(() => window.skeg!.viewer.frames);
    for (let done = 0; done < FRAMES; done += 500) await drive(page, Math.min(500, FRAMES - done), done);
    const walked = await memory(page, cdp);
    const [steps, stepSeconds] = await page.evaluate(() => [window.skeg!.viewer.character!.state()!.steps, window.skeg!.viewer.character!.document.gait!.stepSeconds!]);
    await page.evaluate(() => window.skeg!.viewer.applySettings({ mode: 'interactive', autoWalk: false }));
    await drive(page, 200, 0);
    const dragStart = await memory(page, cdp);
    for (let done = 0; done < FRAMES; done += 500) await drive(page, Math.min(500, FRAMES - done), done);
    const dragged = await memory(page, cdp);
    const result = await page.evaluate(() => {
      const v = window.skeg!.viewer;
      const rig = v.character!.rig;
      const [p, r, b] = [rig.positions(), rig.restPositions(), rig.bones()];
      const len = (q: ArrayLike<number>, i: number, j: number) => Math.hypot(q[3 * i]! - q[3 * j]!, q[3 * i + 1]! - q[3 * j + 1]!, q[3 * i + 2]! - q[3 * j + 2]!);
      let worst = 0;
      for (let k = 0; k < b.length; k += 2) worst = Math.max(worst, Math.abs(len(p, b[k]!, b[k + 1]!) - len(r, b[k]!, b[k + 1]!)) / len(r, b[k]!, b[k + 1]!));
      return { frames: v.frames, worst, triangles: v.times.triangles, errors: window.skeg!.errors.length };
    });
    console.log(`browser soak: ${result.frames - frames0} frames (${steps} walk steps), WASM ${start.wasm} → ${walked.wasm} → ${dragged.wasm} bytes, JS heap ${(start.heap / 1e6).toFixed(2)} → ${(walked.heap / 1e6).toFixed(2)} MB walking, ${(dragStart.heap / 1e6).toFixed(2)} → ${(dragged.heap / 1e6).toFixed(2)} MB dragging, worst bone ${result.worst.toExponential(2)}, ${result.triangles} triangles`);
    // Frames of exactly 1/60 s with the rAF loop stopped: the counts are exact (were ≥ 2 200
    // frames and > 20.8 steps). Walking from the first driven frame, 200 + FRAMES of them, a
    // step ending every stepSeconds (0.7 s): 28 steps for 1 000 frames, as README says.
    expect(result.frames - frames0).toBe(2 * FRAMES + 200);
    expect(steps).toBe(Math.floor((200 + FRAMES) / 60 / stepSeconds));
    expect(walked.wasm).toBe(start.wasm);
    expect(dragged.wasm).toBe(dragStart.wasm);
    // README: +0.30 MB walking and +0.07 MB dragging (measured +0.32 and +0.03 here): bounds
    // 2.5× and 3× those (were 2 MB each).
    expect(walked.heap - start.heap).toBeLessThan(0.75e6);
    expect(dragged.heap - dragStart.heap).toBeLessThan(0.2e6);
    expect(result.worst).toBeLessThan(1e-5);
    // The whole body still meshed (BENCHMARKS: 9 120 triangles posing; was > 1 000).
    expect(result.triangles).toBeGreaterThan(8000);
    expect(result.errors).toBe(0);
    await page.evaluate(() => window.skeg!.viewer.start()); // the app's own loop again
    expect(app.browser.errors).toEqual([]);
    await page.close();
  }, 600_000);

  it('reports a WASM trap in the IK and mesh steps once each and keeps drawing', async () => {
    const page = await app.browser.newPage(320, 240);
    await page.goto(app.server.url, { waitUntil: 'load' });
    await page.waitForFunction(() => window.skeg?.ready === true && window.skeg.viewer.frames > 2, null, { timeout: 30_000 });
    const report = await page.evaluate(() => {
      const v = window.skeg!.viewer;
      const c = v.character!;
      const RigClass = c.rig.constructor as unknown as { rawOf(r: typeof c.rig): { step(): number } };
      const RawRig = RigClass.rawOf(c.rig).constructor as { prototype: { step(): number } };
      const [polygonize, tick] = [c.polygonize, c.tick];
      // The shipped module has no test hook: a real trap comes from a rig method called on a
      // forged object whose address lies beyond WASM memory (reading its borrow flag traps).
      const forged = Object.create(RawRig.prototype, { __wbg_ptr: { value: 0xfffffff0 } }) as { step(): number };
      const trap = () => RawRig.prototype.step.call(forged);
      // A trap inside WASM in the IK step and in the mesh step, for 3 frames.
      let [meshLeft, ikLeft] = [3, 3];
      c.polygonize = function (this: typeof c, ...args: Parameters<typeof polygonize>) {
        if (meshLeft-- > 0) trap();
        return polygonize.apply(this, args);
      };
      c.tick = function (this: typeof c, dt: number) {
        if (ikLeft-- > 0) trap();
        return tick.call(this, dt);
      };
      const before = v.frames;
      return { before, triangles: v.times.triangles };
    });
    const start = report.before;
    await page.waitForFunction((target) => window.skeg!.viewer.frames >= target, start + 10, { timeout: 90_000 });
    const after = await page.evaluate(() => ({ errors: window.skeg!.errors.slice(), shown: document.getElementById('error')!.textContent, triangles: window.skeg!.viewer.times.triangles }));
    // One report per step for three failing frames, with a message that says what happened.
    const message = 'internal error in the Skeg WASM module (RuntimeError: memory access out of bounds) during RawRig.step';
    expect(after.errors).toEqual([message, `${message}; the viewer keeps the last good frame`]);
    expect(after.shown).toContain('internal error in the Skeg WASM module');
    console.log(`after the traps: ${after.triangles} triangles`);
    expect(after.triangles).toBeGreaterThan(8000); // meshing again after the traps, the whole body (was > 1 000)
    // The module stays usable: switching character builds new WASM objects that draw.
    await page.evaluate(() => window.skeg!.loadCharacter('barbapapa'));
    await page.waitForFunction(() => window.skeg!.viewer.character!.name === 'barbapapa' && window.skeg!.viewer.times.triangles > 1000, null, { timeout: 60_000 });
    expect(app.browser.errors).toEqual([]);
    await page.close();
  }, 180_000);
});
