// The app's viewer (its own WebGL canvas) after a lost context, in real Chromium: frames go on
// while it is lost (nothing is drawn), and once restored three.js rebuilds its GPU state and
// the viewer draws again: the character's pixels come back.
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { nonBackgroundPixels } from '../support/browser.js';
import { useApp } from '../support/app-page.js';

const app = useApp('/ctx/');

/**
 * The penguin's own pixels on the app's canvas: orange (feet, beak) anywhere, and black (its
 * body) below the top 30 %, where the scene's background is dark too. With the body hidden
 * both are 0 (nonBackgroundPixels counts the floor and sky as well: 288 000 of 345 600 without
 * the body, 285 574 with it).
 */
function penguinPixels(page: Page): Promise<{ orange: number; dark: number }> {
  return page.evaluate(() => {
    const c = window.skeg!.viewer.canvas;
    const off = new OffscreenCanvas(c.width, c.height);
    const ctx = off.getContext('2d')!;
    ctx.drawImage(c, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const below = 4 * c.width * Math.floor(c.height * 0.3);
    let [orange, dark] = [0, 0];
    for (let i = 0; i < d.length; i += 4) {
      if (d[i]! > 170 && d[i + 1]! > 70 && d[i + 1]! < 170 && d[i + 2]! < 90) orange++;
      if (i >= below && d[i]! < 40 && d[i + 1]! < 40 && d[i + 2]! < 50) dark++;
    }
    return { orange, dark };
  });
}

describe('a lost WebGL context', () => {
  it('is recovered: after restoreContext the app draws the character again', async () => {
    const page = await app.open();
    const before = await penguinPixels(page);
    expect(before.orange).toBeGreaterThan(300);
    expect(before.dark).toBeGreaterThan(4000);
    await page.evaluate(() => {
      const gl = window.skeg!.viewer.stage.renderer.getContext();
      (window as any).loseExt = gl.getExtension('WEBGL_lose_context');
      (window as any).loseExt.loseContext();
    });
    await page.waitForFunction(() => window.skeg!.viewer.stage.surface.contextLost);
    const lostAt = await page.evaluate(() => window.skeg!.viewer.frames);
    await page.waitForFunction((n) => window.skeg!.viewer.frames > n + 3, lostAt);
    await page.evaluate(() => (window as any).loseExt.restoreContext());
    await page.waitForFunction(() => !window.skeg!.viewer.stage.surface.contextLost);
    const restoredAt = await page.evaluate(() => window.skeg!.viewer.frames);
    await page.waitForFunction((n) => window.skeg!.viewer.frames > n + 3, restoredAt);
    expect((await nonBackgroundPixels(page)).webgl2).toBe(true);
    const after = await penguinPixels(page);
    console.log(`penguin pixels: orange ${before.orange} → ${after.orange}, dark ${before.dark} → ${after.dark} (before the loss → after the restore)`);
    // The same penguin as before the loss (measured: the same counts, 899 and 8 818).
    expect(Math.abs(after.orange - before.orange) / before.orange).toBeLessThan(0.03);
    expect(Math.abs(after.dark - before.dark) / before.dark).toBeLessThan(0.03);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  }, 120_000);
});
