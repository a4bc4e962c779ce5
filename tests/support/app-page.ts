// The demo app (dist/) under test in real Chromium: serving it and launching the browser for a
// test file, opening it in a page and waiting on its frame counter. Shared by the app's
// browser tests.
import { fileURLToPath } from 'node:url';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll } from 'vitest';
import { launch, type Browser, type LaunchOptions } from './browser.js';
import { serveStatic, type StaticServer } from './static-server.js';

const DIST = fileURLToPath(new URL('../../dist', import.meta.url));

/** A test file's app: dist/ on a static server and a Chromium, both up between its hooks. */
export interface AppUnderTest {
  readonly browser: Browser;
  readonly server: StaticServer;
  /** Opens the app at `query` in a new page (closing the one an earlier `open` left) and waits until it has drawn a few frames. */
  open(query?: string, width?: number, height?: number): Promise<Page>;
}

/**
 * Serves dist/ under `prefix` and launches Chromium in this file's `beforeAll`, closing both in
 * its `afterAll`. Call at the top level of a test file; `size` is the default page size.
 */
export function useApp(prefix: string, [width, height]: [number, number] = [720, 480], launchOptions: LaunchOptions = {}): AppUnderTest {
  let server: StaticServer | undefined;
  let browser: Browser | undefined;
  const opened = new Set<Page>();
  beforeAll(async () => {
    server = await serveStatic(DIST, prefix);
    browser = await launch(launchOptions);
  });
  afterAll(async () => {
    await browser?.close();
    await server?.close();
  });
  const up = <T>(what: T | undefined, name: string): T => {
    if (what === undefined) throw new Error(`the ${name} is not up: use it inside a test`);
    return what;
  };
  return {
    get browser() {
      return up(browser, 'browser');
    },
    get server() {
      return up(server, 'server');
    },
    async open(query = '', w = width, h = height) {
      // One app page at a time: a page an earlier test left open would go on autosaving (its
      // debounced writes race this page's start), so it is closed first (its last write then
      // lands before this page clears the autosave).
      for (const page of opened) if (!page.isClosed()) await page.close();
      opened.clear();
      const page = await openApp(up(browser, 'browser'), up(server, 'server'), query, w, h);
      opened.add(page);
      return page;
    },
  };
}

/** Opens the app at `query` and waits until it has drawn a few frames. */
async function openApp(browser: Browser, server: StaticServer, query = '', width = 720, height = 480): Promise<Page> {
  const page = await browser.newPage(width, height);
  // Each page a test opens starts as in a fresh profile, without the autosave an earlier page
  // of the same file left (web/src/session/autosave.ts); a reload of this page keeps its own.
  await page.addInitScript(() => {
    if (sessionStorage.getItem('skeg-test-page') === null) {
      sessionStorage.setItem('skeg-test-page', '1');
      localStorage.removeItem('skeg.session');
    }
  });
  await page.goto(server.url + query, { waitUntil: 'load' });
  await page.waitForFunction(() => window.skeg?.ready === true && window.skeg.viewer.frames > 2, null, { timeout: 30_000 });
  return page;
}

/** Waits until the app's viewer has drawn `n` more frames. */
export async function waitFrames(page: Page, n: number): Promise<void> {
  const start = await page.evaluate(() => window.skeg!.viewer.frames);
  await page.waitForFunction((target) => window.skeg!.viewer.frames >= target, start + n, { timeout: 60_000 });
}

const REPO = fileURLToPath(new URL('../..', import.meta.url));

/**
 * Serves the repository folder (the example page and dist-lib/) under `prefix` between this
 * test file's hooks; `url` is its base, ending in '/'.
 */
export function useRepoSite(prefix: string): { readonly url: string } {
  let server: StaticServer | undefined;
  beforeAll(async () => {
    server = await serveStatic(REPO, prefix);
  });
  afterAll(async () => {
    await server?.close();
  });
  return {
    get url() {
      if (!server) throw new Error('the site is not up: use it inside a test');
      return server.url;
    },
  };
}
