// Takes a screenshot of the built site (dist/) in headless Chromium:
//   npx tsx scripts/screenshot.ts "?mode=walk" out.png [wait ms] [keys to press, comma-separated]
import { fileURLToPath } from 'node:url';
import { launch } from '../tests/support/browser.js';
import { serveStatic } from '../tests/support/static-server.js';

const [query = '', out = 'test-output/screenshot.png', wait = '1500', keys = ''] = process.argv.slice(2);
const server = await serveStatic(fileURLToPath(new URL('../dist', import.meta.url)), '/');
const browser = await launch();
try {
  const page = await browser.newPage(1100, 700);
  await page.goto(server.url + query);
  await page.waitForFunction(() => window.skeg?.ready === true, null, { timeout: 30_000 });
  for (const k of keys.split(',').filter(Boolean)) {
    await page.keyboard.press(k);
    await page.waitForTimeout(900);
  }
  await page.waitForTimeout(Number(wait));
  await page.screenshot({ path: out });
  console.log('saved', out, 'errors:', browser.errors);
} finally {
  await browser.close();
  await server.close();
}
