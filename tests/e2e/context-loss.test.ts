// The app's viewer (its own WebGL canvas) after a lost context, in real Chromium: frames go on
// while it is lost (nothing is drawn), and once restored three.js rebuilds its GPU state and
// the viewer draws again: the character's pixels come back.
import { describe, expect, it } from 'vitest';
import { nonBackgroundPixels } from '../support/browser.js';
import { useApp } from '../support/app-page.js';

const app = useApp('/ctx/');

describe('a lost WebGL context', () => {
  it('is recovered: after restoreContext the app draws the character again', async () => {
    const page = await app.open();
    const before = await nonBackgroundPixels(page);
    expect(before.differing / before.total).toBeGreaterThan(0.02);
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
    const after = await nonBackgroundPixels(page);
    expect(after.webgl2).toBe(true);
    // The same scene as before the loss, give or take antialiasing.
    expect(after.differing / after.total).toBeGreaterThan(0.02);
    expect(Math.abs(after.differing - before.differing) / before.differing).toBeLessThan(0.1);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  }, 120_000);
});
