// A drag to a point the chain cannot reach: the status says "out of reach" and how far once the
// solve has settled (before: "solver: moving" for as long as the mouse was held); and a drag on
// an imported character's default limb chain grows the chain when its target lies beyond the
// limb's reach (before: RobotExpressive's 3-bone arm stopped 0.1 m short of a point straight
// above its shoulder). Real Chromium, the real app, a real mouse drag and the robot made by others.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { OUTPUT_DIR } from '../support/browser.js';
import { useApp, waitFrames as frames } from '../support/app-page.js';

const app = useApp('/reach/', [720, 480]);

describe('out of reach', () => {
  it('a mouse drag far beyond the penguin\'s reach settles and says "out of reach" and how far', async () => {
    const page = await app.open('?mode=interactive');
    const box = (await page.locator('canvas').boundingBox())!;
    const [sx, sy] = await page.evaluate(() => window.skeg!.viewer.jointScreenPosition('flipperL'));
    await page.mouse.move(box.x + sx, box.y + sy);
    await frames(page, 1);
    await page.mouse.down();
    // To the canvas' far corner: metres away from a penguin 1.2 m tall.
    const [tx, ty] = [box.width - 10, 10];
    for (let k = 1; k <= 8; k++) {
      await page.mouse.move(box.x + sx + ((tx - sx) * k) / 8, box.y + sy + ((ty - sy) * k) / 8);
      await frames(page, 1);
    }
    // Held still: the solve settles within a second or so of frames.
    const start = await page.evaluate(() => window.skeg!.viewer.frames);
    await page.waitForFunction(() => window.skeg!.viewer.status.startsWith('out of reach'), null, { timeout: 60_000 });
    const settledAfter = (await page.evaluate(() => window.skeg!.viewer.frames)) - start;
    const status = await page.evaluate(() => window.skeg!.viewer.status);
    await page.screenshot({ path: join(OUTPUT_DIR, 'reach-out-of-reach.png') });
    await page.mouse.up();
    const mm = Number(/stopped ([\d.]+) mm short/.exec(status)?.[1]);
    console.log(`penguin flipper dragged to the corner: "${status}", said ${settledAfter} frames after the mouse stopped`);
    expect(settledAfter).toBeLessThan(120);
    // The corner is over half a metre beyond the flipper's reach.
    expect(mm).toBeGreaterThan(300);
    expect(app.browser.errors).toEqual([]);
  });
});

describe('the default chain grows to reach', () => {
  it('RobotExpressive\'s palm dragged straight above its shoulder, 0.1 m beyond its arm\'s reach, reaches the target', async () => {
    const page = await app.open('?mode=interactive');
    const errorsBefore = await page.evaluate(() => window.skeg!.io.errors.length);
    const bytes = readFileSync(new URL('../assets/RobotExpressive.glb', import.meta.url));
    await page.setInputFiles('#import-file', { name: 'RobotExpressive.glb', mimeType: 'model/gltf-binary', buffer: bytes });
    await page.waitForFunction(() => window.skeg!.viewer.character?.name === 'RobotExpressive', null, { timeout: 60_000 });
    expect(await page.evaluate(() => window.skeg!.io.errors.length)).toBe(errorsBefore);
    const result = await page.evaluate(async () => {
      const viewer = window.skeg!.viewer;
      const c = viewer.character!;
      const j = c.rig.jointIndex('Palm2.L');
      // The default palm chain: 3 bones up to the shoulder. Straight above the shoulder, 0.1 m
      // farther than those bones reach when straight.
      const at = (n: string) => c.rig.jointPosition(n);
      const chain = ['Palm2.L', 'LowerArm.L', 'UpperArm.L', 'Shoulder.L'];
      let reach = 0;
      for (let i = 0; i + 1 < chain.length; i++) reach += Math.hypot(...at(chain[i]!).map((x, k) => x - at(chain[i + 1]!)[k]!) as [number, number, number]);
      const s = at('Shoulder.L');
      const target = { x: s[0], y: s[1] + reach + 0.1, z: s[2] };
      // The pointer's own drag path (posing.grab / moveTo), as a mouse drag calls it.
      const posing = (viewer as unknown as { posing: { grab(j: number): boolean; moveTo(j: number, t: typeof target): void; end(): void } }).posing;
      posing.grab(j);
      posing.moveTo(j, target);
      const start = viewer.frames;
      await new Promise<void>((resolve) => {
        const wait = () => (viewer.frames > start + 90 ? resolve() : requestAnimationFrame(wait));
        wait();
      });
      const q = c.rig.jointPosition('Palm2.L');
      const status = viewer.status;
      posing.end();
      return { error: Math.hypot(q[0] - target.x, q[1] - target.y, q[2] - target.z), status, reach };
    });
    await page.screenshot({ path: join(OUTPUT_DIR, 'reach-robot-arm-up.png') });
    console.log(`RobotExpressive palm 0.1 m beyond its 3-bone arm (${result.reach.toFixed(3)} m) straight above the shoulder: ${(result.error * 1000).toFixed(3)} mm from the target; "${result.status}"`);
    expect(result.error).toBeLessThan(1e-3);
    expect(result.status).not.toMatch(/out of reach/);
    expect(app.browser.errors).toEqual([]);
  });
});
