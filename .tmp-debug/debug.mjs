import { chromium } from 'playwright-core';
const b = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--headless=new','--no-sandbox','--use-angle=swiftshader','--enable-unsafe-swiftshader'] });
const ctx = await b.newContext({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true, deviceScaleFactor: 1 });
const page = await ctx.newPage();
page.on('console', m => console.log('console', m.text()));
await page.goto(process.argv[2] + '?mode=interactive');
await page.waitForFunction(() => window.skeg?.ready && window.skeg.viewer.frames > 2, null, { timeout: 30000 });
const cdp = await ctx.newCDPSession(page);
const touch = (type, pts) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: pts.map(([x, y], id) => ({ x, y, id })) });
await page.evaluate(() => { for (const t of ['pointerdown','pointerup','pointercancel','touchstart','touchend','contextmenu','click']) window.addEventListener(t, e => console.log(t, e.pointerType ?? '', e.defaultPrevented), true); });
for (const name of ['flipperR', 'head']) {
  const [x, y] = await page.evaluate((n) => window.skeg.viewer.jointScreenPosition(n), name);
  console.log(name, x, y, await page.evaluate(() => matchMedia('(pointer: coarse)').matches));
  await touch('touchStart', [[x, y]]);
  await page.waitForTimeout(900);
  await touch('touchEnd', []);
  await page.waitForTimeout(100);
  console.log('menu', await page.locator('.skeg-joint-menu').isVisible(), await page.locator('.skeg-joint-name').textContent());
  if (name === 'flipperR') await page.locator('button[data-action="pin"]').tap();
  await page.waitForTimeout(100);
}
await b.close();
