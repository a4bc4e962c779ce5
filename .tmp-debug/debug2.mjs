import { chromium } from 'playwright-core';
const b = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--headless=new','--no-sandbox','--use-angle=swiftshader','--enable-unsafe-swiftshader'] });
const ctx = await b.newContext({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true, deviceScaleFactor: 1 });
const page = await ctx.newPage();
await page.goto(process.argv[2] + '?mode=interactive');
await page.waitForFunction(() => window.skeg?.ready && window.skeg.viewer.frames > 2, null, { timeout: 30000 });
const cdp = await ctx.newCDPSession(page);
const touch = (type, pts) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: pts.map(([x, y], id) => ({ x, y, id })) });
const show = async (label) => console.log(label, JSON.stringify(await page.evaluate(() => {
  const v = window.skeg.viewer; const o = {};
  for (const n of ['head', 'flipperL', 'flipperR', 'hip']) o[n] = v.jointScreenPosition(n).map(Math.round);
  o.cam = v.stage.camera.position.toArray().map(x => +x.toFixed(2)); o.t = v.stage.controls.target.toArray().map(x => +x.toFixed(2));
  o.canvas = [v.canvas.clientWidth, v.canvas.clientHeight, innerWidth, innerHeight, visualViewport.scale];
  return o;
})));
await show('start');
page.on('console', m => console.log('console', m.text()));
await page.evaluate(() => { for (const t of ['pointerdown','pointermove','pointerup','pointercancel','touchmove']) window.addEventListener(t, e => console.log(t, e.pointerType ?? '', e.clientX ?? e.touches?.[0]?.clientX, e.clientY ?? '', e.defaultPrevented), true); });
const [x, y] = await page.evaluate((n) => window.skeg.viewer.jointScreenPosition(n), 'flipperL');
await touch('touchStart', [[x, y]]);
for (let k = 1; k <= 8; k++) { await touch('touchMove', [[x + 50 * k / 8, y - 30 * k / 8]]); await page.waitForTimeout(30); }
await touch('touchEnd', []);
await page.waitForTimeout(500);
await show('after drag');
console.log(await page.evaluate(() => window.skeg.viewer.status));
await b.close();
