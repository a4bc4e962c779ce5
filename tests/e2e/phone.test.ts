// A phone's first hour, in real headless Chromium emulating one (390×844, touch, mobile
// viewport) with real touch events through the DevTools protocol (Input.dispatchTouchEvent):
// every toolbar button is a fingertip's 44 × 44 CSS px or more and none overlaps another (the
// app's and the element's); a tap on a joint selects it (coloured as selected) and the
// toolbar's Pin and Root act on it, a tap on empty space lets go; a slow finger drag, on
// empty space or on a joint, never turns into a long press, at full speed or with the CPU
// throttled 6× (the events' times decide, not frames). Screenshots: test-output/phone-*.png.
import { join } from 'node:path';
import type { CDPSession, Locator, Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { useApp, useRepoSite, waitFrames } from '../support/app-page.js';
import { OUTPUT_DIR } from '../support/browser.js';

const app = useApp('/phone/', [390, 844], { mobile: true });
const site = useRepoSite('/site/');

type Point = [number, number];
type Box = { x: number; y: number; width: number; height: number };

/**
 * One touch event of `type` with fingers at `points` (page CSS pixels), stamped with the time it
 * is sent, as a touch screen stamps its events when the finger moves: without a `timestamp`
 * the browser stamps each when it gets to it, and it gets to the next only once the page has
 * taken the last (at 390×844 on SwiftShader, 16 moves sent 45 ms apart were stamped over 4.5 s).
 * Not awaited by a caller that paces the moves itself.
 */
function touch(cdp: CDPSession, type: 'touchStart' | 'touchMove' | 'touchEnd', points: Point[]): Promise<unknown> {
  return cdp.send('Input.dispatchTouchEvent', { type, timestamp: Date.now() / 1000, touchPoints: points.map(([x, y], id) => ({ x, y, id, radiusX: 4, radiusY: 4, force: 1 })) });
}

const sleep = (ms: number) => new Promise((r) => setTimeout(r, ms));

/** A tap: a finger lands on `p` and lifts 60 ms later. */
async function tap(cdp: CDPSession, p: Point): Promise<void> {
  const down = touch(cdp, 'touchStart', [p]);
  await sleep(60);
  await Promise.all([down, touch(cdp, 'touchEnd', [])]);
}

/**
 * A slow finger drag as a hand makes it: lands on `from`, moves `step` px to the right every
 * `every` ms (wall-clock, whatever the page is doing: the moves are not paced by its frames or
 * acknowledgements), `n` times, then lifts.
 */
async function slowDrag(cdp: CDPSession, [x, y]: Point, step: number, every: number, n: number): Promise<void> {
  await touch(cdp, 'touchStart', [[x, y]]);
  const sent: Promise<unknown>[] = [];
  for (let k = 1; k <= n; k++) {
    await sleep(every);
    sent.push(touch(cdp, 'touchMove', [[x + step * k, y]]));
  }
  await sleep(every);
  sent.push(touch(cdp, 'touchEnd', []));
  await Promise.all(sent);
}

const jointAt = (page: Page, name: string) => page.evaluate((n) => window.skeg!.viewer.jointScreenPosition(n), name);
const center = (b: Box): Point => [b.x + b.width / 2, b.y + b.height / 2];
const overlap = (a: Box, b: Box) => a.x < b.x + b.width - 0.5 && b.x < a.x + a.width - 0.5 && a.y < b.y + b.height - 0.5 && b.y < a.y + a.height - 0.5;

/** Every visible button of `bar`: its box; each at least 44 × 44, inside the viewport, none over another. */
async function checkButtons(bar: Locator, label: string): Promise<Box[]> {
  const buttons = bar.locator('button');
  const boxes: Box[] = [];
  for (let i = 0; i < (await buttons.count()); i++) {
    if (await buttons.nth(i).isVisible()) boxes.push((await buttons.nth(i).boundingBox())!);
  }
  const rows = new Set(boxes.map((b) => Math.round(b.y))).size;
  const sizes = boxes.map((b) => `${b.width.toFixed(0)}×${b.height.toFixed(0)}`).join(' ');
  console.log(`${label}: ${boxes.length} buttons in ${rows} row(s): ${sizes}`);
  for (const b of boxes) {
    expect(b.width).toBeGreaterThanOrEqual(44);
    expect(b.height).toBeGreaterThanOrEqual(44);
    expect(b.x).toBeGreaterThanOrEqual(0);
    expect(b.x + b.width).toBeLessThanOrEqual(390);
    expect(b.y + b.height).toBeLessThanOrEqual(844);
  }
  for (let i = 0; i < boxes.length; i++) for (let j = i + 1; j < boxes.length; j++) expect(overlap(boxes[i]!, boxes[j]!), `${label}: buttons ${i} and ${j} overlap`).toBe(false);
  return boxes;
}

/** Counts, in the page, the frames on which the joint menu was shown (what a user could see). */
async function watchMenu(page: Page): Promise<() => Promise<number>> {
  await page.evaluate(() => {
    const w = window as unknown as { menuFrames: number };
    w.menuFrames = 0;
    const menu = document.querySelector<HTMLElement>('.skeg-joint-menu')!;
    const look = () => {
      if (!menu.hidden) w.menuFrames++;
      requestAnimationFrame(look);
    };
    requestAnimationFrame(look);
  });
  return () => page.evaluate(() => (window as unknown as { menuFrames: number }).menuFrames);
}

describe('the toolbar on a phone', () => {
  it('every button of the app\'s toolbar is 44 × 44 px or more, none overlapping, with or without a joint selected; the panel clears it', async () => {
    const page = await app.open('?mode=interactive');
    const bar = page.locator('#toolbar');
    const plain = await checkButtons(bar, 'app toolbar');
    await page.screenshot({ path: join(OUTPUT_DIR, 'phone-toolbar.png') });
    await page.evaluate(() => window.skeg!.viewer.keyPosing.select(1)); // a joint selected: Pin and Root show
    await expect.poll(() => bar.locator('button[data-action="pin"]').isVisible()).toBe(true);
    const selected = await checkButtons(bar, 'app toolbar, a joint selected');
    expect(selected.length).toBe(plain.length + 2);
    await page.screenshot({ path: join(OUTPUT_DIR, 'phone-toolbar-selected.png') });
    // The folded settings panel sits above the toolbar, not over it.
    const panel = (await page.locator('.lil-gui.lil-root').boundingBox())!;
    const toolbar = (await bar.boundingBox())!;
    expect(overlap(panel, toolbar)).toBe(false);
    expect(app.browser.errors).toEqual([]);
  });

  it('every button of the element\'s toolbar (examples/embed.html) is 44 × 44 px or more, none overlapping', async () => {
    const page = await app.browser.newPage(390, 844);
    await page.goto(site.url + 'examples/embed.html', { waitUntil: 'load' });
    await page.waitForFunction(() => ['left', 'right'].every((id) => (document.getElementById(id) as any)?.viewerInstance?.frames > 2), null, { timeout: 60_000 });
    for (const id of ['left', 'right']) {
      const bar = page.locator(`#${id} .skeg-toolbar`);
      await bar.scrollIntoViewIfNeeded();
      expect(await bar.isVisible()).toBe(true); // a coarse pointer: shown by default
      await checkButtons(bar, `element #${id} toolbar`);
    }
    await page.locator('#right').screenshot({ path: join(OUTPUT_DIR, 'phone-element-toolbar.png') });
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });
});

describe('the help on a phone', () => {
  it('opens from the toolbar with the touch gestures first and open, ends above the toolbar, its targets 44 px tall', async () => {
    const page = await app.open('?mode=interactive');
    const cdp = await page.context().newCDPSession(page);
    const bar = page.locator('#toolbar');
    await tap(cdp, center((await bar.getByRole('button', { name: 'Help: keys and gestures' }).boundingBox())!));
    await expect.poll(() => page.locator('.skeg-help').isVisible()).toBe(true);
    const groups = await page.evaluate(() => [...document.querySelectorAll<HTMLDetailsElement>('.skeg-help-group')].map((g) => [g.dataset.group, g.open]));
    // Touch first and open, with the mode's group (interactive: Pose); the rest folded.
    expect(groups).toEqual([['touch', true], ['walk', false], ['pose', true], ['build', false], ['view', false], ['file', false]]);
    expect(await page.locator('.skeg-help-group[data-group="touch"]').innerText()).toMatch(/tap a joint/);
    const help = (await page.locator('.skeg-help').boundingBox())!;
    const toolbar = (await bar.boundingBox())!;
    console.log(`help on a phone: ${help.width.toFixed(0)}×${help.height.toFixed(0)} px, bottom ${(help.y + help.height).toFixed(0)}, toolbar top ${toolbar.y.toFixed(0)}`);
    expect(help.y + help.height).toBeLessThanOrEqual(toolbar.y);
    for (const selector of ['.skeg-help-group summary', '.skeg-help-close', '.skeg-help-search']) {
      const targets = page.locator(selector);
      for (let i = 0; i < (await targets.count()); i++) expect((await targets.nth(i).boundingBox())!.height, selector).toBeGreaterThanOrEqual(44);
    }
    await page.screenshot({ path: join(OUTPUT_DIR, 'phone-help.png') });
    await tap(cdp, center((await page.locator('.skeg-help-close').boundingBox())!));
    await expect.poll(() => page.locator('.skeg-help').isVisible()).toBe(false);
    expect(app.browser.errors).toEqual([]);
  });
});

describe('a tap on a joint', () => {
  it('selects it (coloured as selected); the toolbar\'s Pin and Root act on it; a tap on empty space lets go', async () => {
    const page = await app.open('?mode=interactive');
    const cdp = await page.context().newCDPSession(page);
    const bar = page.locator('#toolbar');
    const pin = bar.locator('button[data-action="pin"]');
    const root = bar.locator('button[data-action="root"]');
    expect(await pin.isVisible()).toBe(false); // nothing selected: no joint buttons

    await tap(cdp, await jointAt(page, 'flipperR'));
    await expect.poll(() => page.evaluate(() => window.skeg!.viewer.selection?.joint ?? null)).toBe('flipperR');
    const state = () => page.evaluate(() => {
      const v = window.skeg!.viewer as unknown as { skeleton: { states: string[] }; character: { rig: { jointIndex(n: string): number } } };
      return v.skeleton.states[v.character.rig.jointIndex('flipperR')];
    });
    expect(await state()).toBe('selected');
    expect(await pin.isVisible()).toBe(true);
    expect(await bar.locator('.skeg-toolbar-joint-name').textContent()).toBe('flipperR');
    expect(await page.locator('.skeg-joint-menu').isVisible()).toBe(false); // a tap is no long press
    await waitFrames(page, 2);
    await page.screenshot({ path: join(OUTPUT_DIR, 'phone-joint-selected.png') });

    await tap(cdp, center((await pin.boundingBox())!));
    const pins = () => page.evaluate(() => [...window.skeg!.viewer.pins.keys()].map((j) => window.skeg!.viewer.character!.rig.jointNames[j]));
    expect(await pins()).toEqual(['flipperR']);
    expect(await pin.getAttribute('aria-pressed')).toBe('true');
    expect(await page.locator('.skeg-announcer').textContent()).toContain('pinned flipperR');

    await tap(cdp, center((await root.boundingBox())!));
    expect(await page.evaluate(() => window.skeg!.viewer.character!.rig.root)).toBe('flipperR');
    expect(await root.getAttribute('aria-pressed')).toBe('true');

    // A tap on empty space (the top left corner, far from the penguin) lets go of the selection.
    await tap(cdp, [30, 300]);
    await expect.poll(() => page.evaluate(() => window.skeg!.viewer.selection)).toBe(null);
    expect(await pin.isVisible()).toBe(false);
    expect(await pins()).toEqual(['flipperR']); // the pin stays
    expect(app.browser.errors).toEqual([]);
  });
});

describe('a slow finger drag is no long press', () => {
  for (const throttle of [1, 6]) {
    it(`on empty space and on a joint, moves 3 px every 45 ms over 720 ms (CPU ${throttle}×)`, async () => {
      const page = await app.open('?mode=interactive');
      const cdp = await page.context().newCDPSession(page);
      const menuFrames = await watchMenu(page);
      await cdp.send('Emulation.setCPUThrottlingRate', { rate: throttle });
      try {
        // Empty space, low on the left: one finger orbits.
        await slowDrag(cdp, [40, 640], 3, 45, 16);
        await waitFrames(page, 3);
        expect(await menuFrames()).toBe(0);
        // On a joint: the flipper follows the finger, and no menu opens.
        const before = await page.evaluate(() => Array.from(window.skeg!.viewer.character!.rig.positions()));
        await slowDrag(cdp, await jointAt(page, 'flipperL'), 3, 45, 16);
        await waitFrames(page, 3);
        const frames = await menuFrames();
        const moved = await page.evaluate((b) => {
          const c = window.skeg!.viewer.character!;
          const j = c.rig.jointIndex('flipperL');
          const p = c.rig.positions();
          return Math.hypot(p[3 * j]! - b[3 * j]!, p[3 * j + 1]! - b[3 * j + 1]!, p[3 * j + 2]! - b[3 * j + 2]!);
        }, before);
        console.log(`slow drags at CPU ${throttle}×: the menu shown on ${frames} frames; the flipper moved ${(moved * 1000).toFixed(0)} mm`);
        expect(frames).toBe(0);
        expect(await page.locator('.skeg-joint-menu').isVisible()).toBe(false);
        expect(moved).toBeGreaterThan(0.02);
      } finally {
        await cdp.send('Emulation.setCPUThrottlingRate', { rate: 1 });
      }
      expect(app.browser.errors).toEqual([]);
    });
  }
});
