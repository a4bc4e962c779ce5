// The demo app (dist/) under test in real Chromium: serving it and launching the browser for a
// test file, opening it in a page and waiting on its frame counter; and the repository (the
// element's example pages, dist-lib/) served the same way. Shared by the browser tests.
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
  const hooks = useServedBrowser(DIST, prefix, {}, launchOptions);
  const opened = new Set<Page>();
  return {
    get browser() {
      return hooks.browser();
    },
    get server() {
      return hooks.server();
    },
    async open(query = '', w = width, h = height) {
      // One app page at a time: a page an earlier test left open would go on autosaving (its
      // debounced writes race this page's start), so it is closed first (its last write then
      // lands before this page clears the autosave).
      for (const page of opened) if (!page.isClosed()) await page.close();
      opened.clear();
      const page = await openApp(hooks.browser(), hooks.server(), query, w, h);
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

/** The repository on a static server for a test file, and the file's Chromium when asked for. */
export interface RepoSite {
  /** The site's base URL, ending in '/'. */
  readonly url: string;
  /** Chromium, launched in the same hooks when `useRepoSite` was given `browser`. */
  readonly browser: Browser;
}

export interface RepoSiteOptions {
  /** Launch a Chromium too (with these options when an object). */
  browser?: boolean | LaunchOptions;
  /** Response headers of every file (e.g. a Content-Security-Policy). */
  headers?: Record<string, string>;
}

/**
 * Serves the repository folder (the example pages and dist-lib/) under `prefix` between this
 * test file's hooks, and launches Chromium in them when `options.browser` is set.
 */
export function useRepoSite(prefix: string, options: RepoSiteOptions = {}): RepoSite {
  const launchOptions = options.browser === undefined || options.browser === false ? null : options.browser === true ? {} : options.browser;
  const hooks = useServedBrowser(REPO, prefix, options.headers ?? {}, launchOptions);
  return {
    get url() {
      return hooks.server().url;
    },
    get browser() {
      if (!launchOptions) throw new Error(`useRepoSite('${prefix}') has no browser: pass { browser: true }`);
      return hooks.browser();
    },
  };
}

/**
 * `root` served under `prefix` and (unless `launchOptions` is null) a Chromium, both up in the
 * calling test file's `beforeAll` and closed in its `afterAll`; the getters throw outside tests.
 */
function useServedBrowser(root: string, prefix: string, headers: Record<string, string>, launchOptions: LaunchOptions | null): { server(): StaticServer; browser(): Browser } {
  let server: StaticServer | undefined;
  let browser: Browser | undefined;
  beforeAll(async () => {
    server = await serveStatic(root, prefix, headers);
    if (launchOptions) browser = await launch(launchOptions);
  });
  afterAll(async () => {
    await browser?.close();
    await server?.close();
  });
  const up = <T>(what: T | undefined, name: string): T => {
    if (what === undefined) throw new Error(`the ${name} is not up: use it inside a test`);
    return what;
  };
  return { server: () => up(server, 'server'), browser: () => up(browser, 'browser') };
}
