// Touch and phones, in real headless Chromium emulating a phone (390×844, touch, mobile
// viewport), with real touch events through the DevTools protocol (Input.dispatchTouchEvent):
// a finger drags a joint, a long press opens its menu (pin, make root), the toolbar walks and
// switches mode, a pinch zooms, two fingers pan, one finger orbits; on the example page a
// vertical swipe over an embedded viewer scrolls the page, unless the finger is on a joint.
import { join } from 'node:path';
import type { CDPSession, Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { useApp, useRepoSite, waitFrames as frames } from '../support/app-page.js';
import { OUTPUT_DIR } from '../support/browser.js';
import { LONG_PRESS_MS } from '../../web/src/controls/joint-drag.js';

const app = useApp('/touch/', [390, 844], { mobile: true });
const site = useRepoSite('/site/');

type Point = [number, number];

/** Fingers on the screen (page CSS pixels), one touch event of `type`. */
async function touch(cdp: CDPSession, type: 'touchStart' | 'touchMove' | 'touchEnd', points: Point[]): Promise<void> {
  await cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points.map(([x, y], id) => ({ x, y, id, radiusX: 4, radiusY: 4, force: 1 })) });
}

/**
 * Moves fingers from `from` to `to` in `n` steps, `wait(1)` after each touchMove and
 * `wait(10)` before they lift (the IK catches up); `wait` counts the app's frames by default.
 */
async function slide(page: Page, cdp: CDPSession, from: Point[], to: Point[], n = 8, wait = (k: number) => frames(page, k)): Promise<void> {
  await touch(cdp, 'touchStart', from);
  for (let k = 1; k <= n; k++) {
    await touch(cdp, 'touchMove', from.map(([x, y], i) => [x + ((to[i]![0] - x) * k) / n, y + ((to[i]![1] - y) * k) / n]));
    await wait(1);
  }
  await wait(10);
  await touch(cdp, 'touchEnd', []);
}

/** Waits until the element `id`'s viewer has drawn `n` more frames. */
async function elementFrames(page: Page, id: string, n: number): Promise<void> {
  const start = await page.evaluate((id) => (document.getElementById(id) as any).viewerInstance.frames as number, id);
  await page.waitForFunction(([id, target]) => (document.getElementById(id as string) as any).viewerInstance.frames >= (target as number), [id, start + n], { timeout: 60_000 });
}

const jointAt = (page: Page, name: string) => page.evaluate((n) => window.skeg!.viewer.jointScreenPosition(n), name);
const position = (page: Page, name: string) => page.evaluate((n) => {
  const c = window.skeg!.viewer.character!;
  const j = c.rig.jointIndex(n);
  return Array.from(c.rig.positions().slice(3 * j, 3 * j + 3));
}, name);
const cameraDistance = (page: Page) => page.evaluate(() => {
  const { camera, controls } = window.skeg!.viewer.stage;
  return camera.position.distanceTo(controls.target);
});
const gap = (a: number[], b: number[]) => Math.hypot(a[0]! - b[0]!, a[1]! - b[1]!, a[2]! - b[2]!);

describe('touch on a phone (the app at 390×844)', () => {
  it('a finger drags a joint; a long press opens its menu, which pins it and makes a root', async () => {
    const page = await app.open('?mode=interactive');
    const cdp = await page.context().newCDPSession(page);
    await page.screenshot({ path: join(OUTPUT_DIR, 'touch-app-interactive.png') });

    // Drag: the flipper follows the finger 50 px to the side.
    const before = await position(page, 'flipperL');
    const [x, y] = await jointAt(page, 'flipperL');
    // Moves of 15 px (past the long press's 8 px at once: the events of a busy page come
    // slowly), then frames for the IK to reach the finger before it lifts.
    await slide(page, cdp, [[x, y]], [[x + 52, y - 30]], 4, (k) => (k > 1 ? frames(page, k) : Promise.resolve()));
    await frames(page, 20);
    const after = await position(page, 'flipperL');
    expect(gap(before, after)).toBeGreaterThan(0.04);

    // A finger a little off the joint (20 px: within the touch radius, outside the mouse's) still picks it.
    const pinned = await page.evaluate(() => window.skeg!.viewer.pins.size);
    expect(pinned).toBe(0);
    const [fx, fy] = await jointAt(page, 'flipperR');
    // Held still (a long press, LONG_PRESS_MS): the menu opens while the finger is down, and stays once it lifts.
    const menu = page.locator('.skeg-joint-menu');
    const pressed = Date.now();
    await touch(cdp, 'touchStart', [[fx + 20, fy]]);
    await menu.waitFor({ state: 'visible', timeout: 30_000 });
    const held = Date.now() - pressed;
    await touch(cdp, 'touchEnd', []);
    console.log(`long press: the menu opened ${held} ms after the finger landed (LONG_PRESS_MS ${LONG_PRESS_MS})`);
    expect(held).toBeGreaterThanOrEqual(LONG_PRESS_MS);
    expect(await menu.isVisible()).toBe(true);
    expect(await menu.locator('.skeg-joint-name').textContent()).toBe('flipperR');
    await page.screenshot({ path: join(OUTPUT_DIR, 'touch-app-joint-menu.png') });
    await menu.locator('button[data-action="pin"]').tap();
    expect(await menu.isVisible()).toBe(false);
    const pins = await page.evaluate(() => [...window.skeg!.viewer.pins.keys()].map((j) => window.skeg!.viewer.character!.rig.jointNames[j]));
    expect(pins).toEqual(['flipperR']);
    expect(await page.locator('.skeg-announcer').textContent()).toContain('pinned flipperR');

    // Make root, by the same menu on another joint.
    const [hx, hy] = await jointAt(page, 'head');
    await touch(cdp, 'touchStart', [[hx, hy]]);
    await menu.waitFor({ state: 'visible', timeout: 30_000 });
    await touch(cdp, 'touchEnd', []);
    expect(await menu.isVisible()).toBe(true);
    expect(await menu.locator('.skeg-joint-name').textContent()).toBe('head');
    await menu.locator('button[data-action="root"]').tap();
    expect(await page.evaluate(() => window.skeg!.viewer.character!.rig.root)).toBe('head');
    await page.close();
  });

  it('the toolbar walks one step, walks on and turns, switches mode and character; help opens by its button', async () => {
    const page = await app.open();
    await page.screenshot({ path: join(OUTPUT_DIR, 'touch-app-walk.png') });
    const steps = () => page.evaluate(() => window.skeg!.viewer.character!.state()!.steps);
    const bar = page.locator('#toolbar');
    expect(await bar.isVisible()).toBe(true);
    expect(await steps()).toBe(0);
    await bar.getByRole('button', { name: 'Step: one walk step' }).tap();
    await expect.poll(steps, { timeout: 60_000 }).toBe(1);

    const heading = () => page.evaluate(() => window.skeg!.viewer.character!.state()!.heading);
    await bar.getByRole('button', { name: 'Turn left 15°' }).tap();
    await bar.getByRole('button', { name: 'Go: walk continuously' }).tap();
    expect(await bar.getByRole('button', { name: 'Go: walk continuously' }).getAttribute('aria-pressed')).toBe('true');
    await expect.poll(steps, { timeout: 60_000 }).toBeGreaterThanOrEqual(3);
    expect(await heading()).toBeCloseTo((15 * Math.PI) / 180, 3);
    await bar.getByRole('button', { name: 'Go: walk continuously' }).tap();
    expect(await page.evaluate(() => window.skeg!.viewer.settings.autoWalk)).toBe(false);

    const pose = bar.getByRole('button', { name: 'Pose: interactive mode (drag joints)' });
    await pose.tap();
    expect(await page.evaluate(() => window.skeg!.viewer.settings.mode)).toBe('interactive');
    expect(await pose.getAttribute('aria-pressed')).toBe('true');
    await bar.getByRole('button', { name: 'Next character' }).tap();
    await expect.poll(() => page.evaluate(() => window.skeg!.characterName)).toBe('barbapapa');

    await bar.getByRole('button', { name: 'Help: keys and gestures' }).tap();
    expect(await page.locator('.skeg-help').isVisible()).toBe(true);
    await page.screenshot({ path: join(OUTPUT_DIR, 'touch-app-help.png') });
    await page.locator('.skeg-help-close').tap();
    expect(await page.locator('.skeg-help').isVisible()).toBe(false);
    await page.close();
  });

  it('a pinch zooms, two fingers pan, one finger on empty space orbits', async () => {
    const page = await app.open('?mode=interactive');
    const cdp = await page.context().newCDPSession(page);
    const far = await cameraDistance(page);
    // Fingers apart: closer (OrbitControls dollies by the ratio of the finger distances).
    await slide(page, cdp, [[340, 560], [340, 620]], [[340, 440], [340, 740]]);
    await frames(page, 10);
    const near = await cameraDistance(page);
    console.log(`pinch: camera distance ${far.toFixed(3)} → ${near.toFixed(3)} m`);
    // The fingers 60 px apart, then 300: the distance divided by 5 (measured 0.1999; was < 0.7).
    expect(near / far).toBeCloseTo(0.2, 2);

    const target = () => page.evaluate(() => window.skeg!.viewer.stage.controls.target.toArray());
    const t0 = await target();
    // Above the toolbar (two rows of 44 px buttons, from y = 733) and the folded panel (y ≈ 700).
    await slide(page, cdp, [[40, 640], [120, 640]], [[140, 580], [220, 580]]);
    await frames(page, 10);
    const panned = gap(t0, await target());
    console.log(`two-finger pan: target moved ${(panned * 1000).toFixed(1)} mm`);
    expect(panned).toBeGreaterThan(0.02); // measured 49.9 mm

    const azimuth = () => page.evaluate(() => window.skeg!.viewer.stage.controls.getAzimuthalAngle());
    const a0 = await azimuth();
    await slide(page, cdp, [[60, 640]], [[260, 640]]);
    await frames(page, 10);
    const turned = Math.abs((await azimuth()) - a0);
    // OrbitControls turns 2π per canvas height dragged: 1.489 rad for 200 px (measured 1.470; was > 0.3).
    const expected = (2 * Math.PI * 200) / 844;
    console.log(`one-finger orbit: azimuth ${turned.toFixed(3)} rad for 200 px (2π·200/844 = ${expected.toFixed(3)})`);
    expect(Math.abs(turned - expected) / expected).toBeLessThan(0.1);
    await page.close();
  });
});

describe('touch on a page with embedded viewers (examples/embed.html at 390×844)', () => {
  it('a vertical swipe over a viewer scrolls the page; a finger on a joint drags it instead', async () => {
    const page = await app.browser.newPage(390, 844);
    await page.goto(site.url + 'examples/embed.html', { waitUntil: 'load' });
    await page.waitForFunction(() => ['left', 'right'].every((id) => (document.getElementById(id) as any)?.viewerInstance?.frames > 2), null, { timeout: 60_000 });
    const cdp = await page.context().newCDPSession(page);
    const box = (await page.locator('#left').boundingBox())!;
    expect(box.width).toBeGreaterThan(300); // one column on a phone
    await page.screenshot({ path: join(OUTPUT_DIR, 'touch-embed.png'), fullPage: true });
    const scrollY = () => page.evaluate(() => window.scrollY);
    expect(await scrollY()).toBe(0);
    // Empty space near the viewer's left edge, upwards: the page scrolls.
    const x = box.x + 20;
    await slide(page, cdp, [[x, box.y + box.height - 20]], [[x, box.y + 40]], 10, async () => undefined);
    await expect.poll(scrollY).toBeGreaterThan(100);
    console.log(`swipe over a viewer: scrollY 0 → ${await scrollY()}`);

    // The interactive viewer (nose guy): a finger on its hand drags the hand, the page stays.
    const right = page.locator('#right');
    await right.scrollIntoViewIfNeeded();
    const rbox = (await right.boundingBox())!;
    const hand = await page.evaluate(() => (document.getElementById('right') as any).viewerInstance.jointScreenPosition('handR') as [number, number]);
    const handPos = () => page.evaluate(() => {
      const rig = (document.getElementById('right') as any).character.rig;
      const j = rig.jointIndex('handR');
      return Array.from(rig.positions().slice(3 * j, 3 * j + 3) as Float32Array);
    });
    const y0 = await scrollY();
    const before = await handPos();
    const [hx, hy] = [rbox.x + hand[0], rbox.y + hand[1]];
    await slide(page, cdp, [[hx, hy]], [[hx, hy - 60]], 4, (k) => (k > 1 ? elementFrames(page, 'right', k) : Promise.resolve()));
    expect(await scrollY()).toBe(y0);
    expect(gap(before, await handPos())).toBeGreaterThan(0.03);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });
});
