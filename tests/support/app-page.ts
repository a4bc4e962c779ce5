// Opening the demo app in a page and waiting on its frame counter: shared by the app's
// browser tests.
import type { Page } from 'playwright-core';
import type { Browser } from './browser.js';
import type { StaticServer } from './static-server.js';

/** Opens the app at `query` and waits until it has drawn a few frames. */
export async function openApp(browser: Browser, server: StaticServer, query = '', width = 720, height = 480): Promise<Page> {
  const page = await browser.newPage(width, height);
  await page.goto(server.url + query, { waitUntil: 'load' });
  await page.waitForFunction(() => window.skeg?.ready === true && window.skeg.viewer.frames > 2, null, { timeout: 30_000 });
  return page;
}

/** Waits until the app's viewer has drawn `n` more frames. */
export async function waitFrames(page: Page, n: number): Promise<void> {
  const start = await page.evaluate(() => window.skeg!.viewer.frames);
  await page.waitForFunction((target) => window.skeg!.viewer.frames >= target, start + n, { timeout: 60_000 });
}
