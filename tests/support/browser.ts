// Real headless Chromium for the browser tests: the system's Chromium (SKEG_CHROME_PATH, or
// chromium on PATH) driven by playwright-core, WebGL2 through SwiftShader, a fresh profile,
// no background networking, no sandbox (tests run as root). Console errors are collected.
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium, type BrowserContext, type Page } from 'playwright-core';

export const OUTPUT_DIR = join(process.cwd(), 'test-output');

function chromePath(): string {
  if (process.env.SKEG_CHROME_PATH) return process.env.SKEG_CHROME_PATH;
  for (const name of ['chromium', 'chromium-browser', 'google-chrome']) {
    try {
      return execFileSync('which', [name], { encoding: 'utf8', timeout: 10_000 }).trim();
    } catch {
      /* try the next name */
    }
  }
  throw new Error('no Chromium found: run `npm run setup:browser` or set SKEG_CHROME_PATH');
}

export const CHROMIUM_ARGS = [
  '--headless=new', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--disable-quic', '--disable-default-apps', '--mute-audio',
];

export interface Browser {
  context: BrowserContext;
  /** Console errors, page errors and failed requests seen so far, across pages. */
  errors: string[];
  newPage(width?: number, height?: number): Promise<Page>;
  close(): Promise<void>;
}

/** `mobile`: a phone (390×844, touch, mobile viewport); `reducedMotion`: the media feature. */
export interface LaunchOptions {
  mobile?: boolean;
  reducedMotion?: 'reduce' | 'no-preference';
}

export async function launch(options: LaunchOptions = {}): Promise<Browser> {
  const profile = mkdtempSync(join(tmpdir(), 'skeg-chromium-'));
  mkdirSync(OUTPUT_DIR, { recursive: true });
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromePath(),
    headless: true,
    args: CHROMIUM_ARGS,
    viewport: options.mobile ? { width: 390, height: 844 } : { width: 960, height: 640 },
    ...(options.mobile ? { hasTouch: true, isMobile: true, deviceScaleFactor: 1 } : {}),
    ...(options.reducedMotion ? { reducedMotion: options.reducedMotion } : {}),
  });
  const errors: string[] = [];
  const watch = (page: Page) => {
    page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
    page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
    page.on('requestfailed', (r) => errors.push(`requestfailed: ${r.url()} ${r.failure()?.errorText ?? ''}`));
    page.on('response', (r) => { if (r.status() >= 400) errors.push(`http ${r.status()}: ${r.url()}`); });
  };
  context.pages().forEach(watch);
  context.on('page', watch);
  return {
    context,
    errors,
    async newPage(width = 960, height = 640) {
      const page = await context.newPage();
      await page.setViewportSize({ width, height });
      return page;
    },
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/** Reads the page's canvas back: how many pixels differ from the background colour. */
export async function nonBackgroundPixels(page: Page, selector = 'canvas'): Promise<{ total: number; differing: number; webgl2: boolean }> {
  return page.evaluate(async (sel) => {
    const canvas = document.querySelector(sel) as HTMLCanvasElement;
    const webgl2 = !!canvas && typeof WebGL2RenderingContext !== 'undefined' && (canvas.getContext('webgl2') instanceof WebGL2RenderingContext);
    const bitmap = await createImageBitmap(canvas);
    const off = new OffscreenCanvas(bitmap.width, bitmap.height);
    const ctx = off.getContext('2d')!;
    ctx.drawImage(bitmap, 0, 0);
    const { data } = ctx.getImageData(0, 0, bitmap.width, bitmap.height);
    const [r0, g0, b0] = [data[0], data[1], data[2]]; // a corner: background
    let differing = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (Math.abs(data[i] - r0) + Math.abs(data[i + 1] - g0) + Math.abs(data[i + 2] - b0) > 30) differing++;
    }
    return { total: data.length / 4, differing, webgl2 };
  }, selector);
}
