// The built static site (dist/) in real headless Chromium, served from a nested folder of a
// plain static server: it loads without console errors, renders with WebGL2, and the scene
// computed in Rust each frame is on screen (pixels read back) and moving.
import { fileURLToPath } from 'node:url';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { launch, nonBackgroundPixels, OUTPUT_DIR, type Browser } from '../support/browser.js';
import { serveStatic, type StaticServer } from '../support/static-server.js';

const DIST = fileURLToPath(new URL('../../dist', import.meta.url));
let server: StaticServer;
let browser: Browser;

beforeAll(async () => {
  server = await serveStatic(DIST, '/some/nested/folder/');
  browser = await launch();
});

afterAll(async () => {
  await browser?.close();
  await server?.close();
});

describe('demo page', () => {
  it('renders the Rust-computed skeleton with WebGL2 and no console errors', async () => {
    const page = await browser.newPage();
    await page.goto(server.url, { waitUntil: 'load' });
    await page.waitForFunction(() => (window.skeg?.frames ?? 0) > 10, null, { timeout: 30_000 });

    const a = await page.evaluate(() => window.skeg!.positions());
    await page.waitForTimeout(300);
    const b = await page.evaluate(() => window.skeg!.positions());
    expect(a.length).toBe(27);
    const moved = Math.hypot(a[24] - b[24], a[25] - b[25], a[26] - b[26]);
    expect(moved).toBeGreaterThan(1e-3);

    const pixels = await nonBackgroundPixels(page);
    expect(pixels.webgl2).toBe(true);
    expect(pixels.differing / pixels.total).toBeGreaterThan(0.005);

    // The orange joint spheres are drawn (not only the grid).
    const orange = await page.evaluate(() => {
      const c = document.querySelector('canvas')!;
      const off = new OffscreenCanvas(c.width, c.height);
      const ctx = off.getContext('2d')!;
      ctx.drawImage(c, 0, 0);
      const d = ctx.getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] > 150 && d[i + 1] > 60 && d[i + 1] < 200 && d[i + 2] < 110) n++;
      return n;
    });
    expect(orange).toBeGreaterThan(200);

    await page.screenshot({ path: join(OUTPUT_DIR, 'foundation-demo.png') });
    expect(await page.locator('#fps').textContent()).toMatch(/\d+ fps/);
    expect(browser.errors).toEqual([]);
    await page.close();
  });

  it('follows the canvas size when the window is resized', async () => {
    const page = await browser.newPage(640, 480);
    await page.goto(server.url, { waitUntil: 'load' });
    await page.waitForFunction(() => (window.skeg?.frames ?? 0) > 2, null, { timeout: 30_000 });
    await page.setViewportSize({ width: 500, height: 300 });
    await page.waitForFunction(() => document.querySelector('canvas')!.clientWidth === 500);
    await page.waitForTimeout(200);
    const size = await page.evaluate(() => {
      const c = document.querySelector('canvas')!;
      return { w: c.width / devicePixelRatio, h: c.height / devicePixelRatio };
    });
    expect(size).toEqual({ w: 500, h: 300 });
    expect(browser.errors).toEqual([]);
    await page.close();
  });
});
