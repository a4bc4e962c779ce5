// The app (dist/, served from a nested folder of a plain static server) in real headless
// Chromium with WebGL2 on SwiftShader: it renders the metaball penguin, a joint follows the
// mouse, Space walks one step, holding W walks, N / M switch character and mode. Screenshots
// of each state go to test-output/.
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { nonBackgroundPixels, OUTPUT_DIR } from '../support/browser.js';
import { useApp, waitFrames as frames } from '../support/app-page.js';

const app = useApp('/some/nested/folder/', [720, 480]);
const open = app.open;

function gaitState(page: Page) {
  return page.evaluate(() => window.skeg!.viewer.character!.state()!);
}

describe('the app', () => {
  it('renders the metaball penguin with WebGL2 and no console errors', async () => {
    const page = await open();
    const pixels = await nonBackgroundPixels(page);
    expect(pixels.webgl2).toBe(true);
    expect(pixels.differing / pixels.total).toBeGreaterThan(0.05);
    // Orange feet and beak, black body: the body's vertex colours reached the screen.
    const colours = await page.evaluate(() => {
      const c = document.querySelector('canvas')!;
      const off = new OffscreenCanvas(c.width, c.height);
      const ctx = off.getContext('2d')!;
      ctx.drawImage(c, 0, 0);
      const d = ctx.getImageData(0, 0, c.width, c.height).data;
      let orange = 0;
      let dark = 0;
      // Dark pixels below the top 30 % only: the scene's background is dark up there (measured:
      // 55 440 dark pixels with the body hidden over the whole canvas, 0 below 30 %).
      const below = 4 * c.width * Math.floor(c.height * 0.3);
      for (let i = 0; i < d.length; i += 4) {
        if (d[i]! > 170 && d[i + 1]! > 70 && d[i + 1]! < 170 && d[i + 2]! < 90) orange++;
        if (i >= below && d[i]! < 40 && d[i + 1]! < 40 && d[i + 2]! < 50) dark++;
      }
      return { orange, dark };
    });
    const mesh = await page.evaluate(() => window.skeg!.viewer.times.triangles);
    console.log(`penguin drawn: ${colours.orange} orange pixels, ${colours.dark} dark ones below the top 30 %, ${mesh} triangles`);
    // Measured at 720×480: 899 orange, 8 818 dark (0 and 0 with the body hidden).
    expect(colours.orange).toBeGreaterThan(300);
    expect(colours.dark).toBeGreaterThan(4000);
    // BENCHMARKS.md (app frame time): the walking penguin is 9 080 triangles (measured 9 068 here).
    expect(Math.abs(mesh - 9080) / 9080).toBeLessThan(0.03);
    expect(await page.locator('#fps').textContent()).toMatch(/fps .* IK .* mesh .* render/);
    await page.screenshot({ path: join(OUTPUT_DIR, 'app-walk-mode.png') });
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('drags a joint with the mouse: it follows the cursor and bones keep their lengths', async () => {
    const page = await open('?mode=interactive');
    const before = await page.evaluate(() => {
      const r = window.skeg!.viewer.character!.rig;
      return { positions: Array.from(r.positions()), bones: Array.from(r.bones()), index: r.jointIndex('flipperL') };
    });
    const box = (await page.locator('canvas').boundingBox())!;
    const [sx, sy] = await page.evaluate(() => window.skeg!.viewer.jointScreenPosition('flipperL'));
    await page.mouse.move(box.x + sx, box.y + sy);
    await frames(page, 1);
    expect(await page.evaluate(() => window.skeg!.viewer.status)).toContain('drag a joint');
    await page.mouse.down();
    const [tx, ty] = [sx + 45, sy - 70];
    for (let k = 1; k <= 6; k++) {
      await page.mouse.move(box.x + sx + ((tx - sx) * k) / 6, box.y + sy + ((ty - sy) * k) / 6);
      await frames(page, 1);
    }
    await frames(page, 12);
    await page.screenshot({ path: join(OUTPUT_DIR, 'app-drag.png') });
    await page.mouse.up();
    await frames(page, 2);

    const after = await page.evaluate(() => ({
      screen: window.skeg!.viewer.jointScreenPosition('flipperL'),
      positions: Array.from(window.skeg!.viewer.character!.rig.positions()),
      status: window.skeg!.viewer.status,
    }));
    // The joint ended under the cursor (a few pixels, the IK converges to 0.1 mm).
    expect(Math.hypot(after.screen[0] - tx, after.screen[1] - ty)).toBeLessThan(6);
    const j = before.index;
    const moved = Math.hypot(after.positions[3 * j]! - before.positions[3 * j]!, after.positions[3 * j + 1]! - before.positions[3 * j + 1]!);
    expect(moved).toBeGreaterThan(0.05);
    const length = (p: number[], a: number, b: number) => Math.hypot(p[3 * a]! - p[3 * b]!, p[3 * a + 1]! - p[3 * b + 1]!, p[3 * a + 2]! - p[3 * b + 2]!);
    for (let i = 0; i < before.bones.length; i += 2) {
      const [a, b] = [before.bones[i]!, before.bones[i + 1]!];
      expect(Math.abs(length(after.positions, a, b) - length(before.positions, a, b))).toBeLessThan(1e-5);
    }
    expect(after.status).toMatch(/solver: (converged|moving|stalled|unreachable)/);
    // Releasing keeps the pose.
    await frames(page, 5);
    const kept = await page.evaluate(() => Array.from(window.skeg!.viewer.character!.rig.positions()));
    expect(kept[3 * j]).toBeCloseTo(after.positions[3 * j]!, 6);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('walks one step per press of Space, and continuously while W is held', async () => {
    const page = await open('', 560, 380);
    const start = await gaitState(page);
    expect(start.steps).toBe(0);
    await page.keyboard.press('Space');
    await page.waitForFunction(() => window.skeg!.viewer.character!.state()!.steps >= 1 && window.skeg!.viewer.character!.state()!.phase === 'standing', null, { timeout: 60_000 });
    const one = await gaitState(page);
    const stride = await page.evaluate(() => window.skeg!.viewer.character!.gait!.stride);
    expect(one.steps).toBe(1);
    expect(one.head[2] - start.head[2]).toBeCloseTo(stride / 2, 3);
    expect(one.maxRailError).toBeLessThan(1e-4);
    await page.screenshot({ path: join(OUTPUT_DIR, 'app-one-step.png') });

    await page.keyboard.down('KeyW');
    await page.waitForFunction(() => window.skeg!.viewer.character!.state()!.steps >= 3, null, { timeout: 60_000 });
    const held = await gaitState(page);
    expect(held.walking).toBe(true);
    await page.keyboard.up('KeyW');
    // Let go: no new step starts, the one under way (if any) finishes.
    const released = await gaitState(page);
    expect(released.walking).toBe(false);
    await page.waitForFunction(() => window.skeg!.viewer.character!.state()!.phase === 'standing', null, { timeout: 60_000 });
    const done = await gaitState(page);
    console.log(`W held: ${held.steps} steps when seen walking, ${released.steps} (${released.phase}) when let go, ${done.steps} standing`);
    expect(done.walking).toBe(false);
    expect(done.steps).toBe(released.steps + (released.phase === 'standing' ? 0 : 1));
    expect(done.head[2] - start.head[2]).toBeCloseTo((done.steps * stride) / 2, 3);
    expect(done.maxDip).toBeLessThan(2e-4);
    await page.screenshot({ path: join(OUTPUT_DIR, 'app-walked.png') });
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('switches character (N) and mode (M), keeping settings in the URL', async () => {
    const page = await open('?iso=0.55', 560, 380);
    await page.keyboard.press('KeyN');
    await page.waitForFunction(() => window.skeg!.characterName === 'barbapapa' && window.skeg!.viewer.character!.name === 'barbapapa', null, { timeout: 30_000 });
    await frames(page, 2);
    await page.screenshot({ path: join(OUTPUT_DIR, 'app-barbapapa.png') });
    await page.keyboard.press('KeyN');
    await page.waitForFunction(() => window.skeg!.viewer.character!.name === 'nose guy', null, { timeout: 30_000 });
    await page.keyboard.press('KeyM');
    await frames(page, 2);
    expect(await page.evaluate(() => window.skeg!.viewer.settings.mode)).toBe('interactive');
    await page.screenshot({ path: join(OUTPUT_DIR, 'app-noseguy-interactive.png') });
    const url = new URL(page.url());
    expect(url.searchParams.get('character')).toBe('noseguy');
    expect(url.searchParams.get('mode')).toBe('interactive');
    expect(url.searchParams.get('iso')).toBe('0.55');
    // A shared link restores the state.
    const copy = await open(url.search, 480, 320);
    expect(await copy.evaluate(() => [window.skeg!.viewer.character!.name, window.skeg!.viewer.settings.mode, window.skeg!.viewer.settings.iso])).toEqual(['nose guy', 'interactive', 0.55]);
    expect(app.browser.errors).toEqual([]);
    await copy.close();
    await page.close();
  });

  it('ignores bad URL settings with a visible note and keeps working', async () => {
    const page = await open('?iso=NaN&mode=fly&steps=1e9&character=%3Cscript%3E', 480, 320);
    const note = await page.locator('#error').textContent();
    expect(note).toContain('Ignored URL settings');
    expect(note).toContain('iso=NaN');
    expect(await page.evaluate(() => [window.skeg!.viewer.settings.iso, window.skeg!.viewer.settings.mode, window.skeg!.viewer.character!.name])).toEqual([0.5, 'walk', 'penguin']);
    await page.keyboard.press('Slash');
    expect(await page.locator('.skeg-help').isVisible()).toBe(true);
    await page.screenshot({ path: join(OUTPUT_DIR, 'app-help.png') });
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });
});
