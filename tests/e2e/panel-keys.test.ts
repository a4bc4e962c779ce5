// The app's keys after a click on the settings panel, in real headless Chromium with real mouse
// and keyboard events (page.mouse, page.keyboard): a click on a lil-gui button or checkbox leaves
// the focus on it, and lil-gui stops key events from bubbling out of its controllers, so keys
// listened for on their way up did nothing until a click on empty canvas. They are read on their
// way down now (web/app/main.ts): whatever a click left focused, the keys work, unless the focus
// is in a text field, which keeps its keys; a click on a panel button and then Space is one walk
// step, not the step plus a second press of that button.
import type { Locator, Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { useApp, waitFrames } from '../support/app-page.js';

const app = useApp('/panel-keys/', [960, 640]);

/** A click with the mouse in the middle of `target` (as a user's: pointer events, focus). */
async function click(page: Page, target: Locator): Promise<void> {
  const box = (await target.boundingBox())!;
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
}

const mode = (page: Page) => page.evaluate(() => window.skeg!.viewer.settings.mode);
const focused = (page: Page) => page.evaluate(() => {
  const e = document.activeElement;
  return e instanceof HTMLInputElement ? `INPUT ${e.type}` : (e?.tagName ?? '');
});
const capsules = (page: Page) => page.evaluate(() => window.skeg!.viewer.build.capsules);
const cameraY = (page: Page) => page.evaluate(() => window.skeg!.viewer.stage.camera.position.y - window.skeg!.viewer.stage.controls.target.y);
const steps = (page: Page) => page.evaluate(() => window.skeg!.viewer.character!.state()?.steps ?? -1);
/** Waits until the walk has made `n` steps and stands. */
const stepped = (page: Page, n: number) => page.waitForFunction((k) => {
  const s = window.skeg!.viewer.character!.state()!;
  return s.steps >= k && s.phase === 'standing';
}, n, { timeout: 60_000 });

describe('keys after a click on the panel', () => {
  it('the Build folder\'s "start from the template", then C, 3, M: each key does its action', async () => {
    const page = await app.open('?mode=build');
    await click(page, page.getByRole('button', { name: 'start from the template' }));
    await expect.poll(() => page.evaluate(() => window.skeg!.viewer.character!.name)).toBe('built');
    expect(await focused(page)).toBe('BUTTON'); // the click left the focus on the panel's button
    const before = await capsules(page);
    await page.keyboard.press('KeyC'); // build mode: capsules along the bones on / off
    expect(await capsules(page)).toBe(!before);
    await page.keyboard.press('Digit3'); // the camera from above
    await waitFrames(page, 2);
    expect(await cameraY(page)).toBeGreaterThan(2);
    await page.keyboard.press('KeyM'); // build → walk
    expect(await mode(page)).toBe('walk');
    expect(await page.evaluate(() => window.skeg!.errors)).toEqual([]);
    expect(app.browser.errors).toEqual([]);
  });

  it('a checkbox, a button: Space walks one step a press; a text field keeps its keys', async () => {
    const page = await app.open();
    expect(await mode(page)).toBe('walk');
    // "camera follows" (the Walk folder's checkbox), clicked on and off again: Space steps.
    const follow = page.getByRole('checkbox', { name: 'camera follows' });
    const follows = await page.evaluate(() => window.skeg!.viewer.settings.follow);
    await click(page, follow);
    await click(page, follow);
    expect(await focused(page)).toBe('INPUT checkbox');
    await page.keyboard.press('Space');
    await stepped(page, 1);
    expect(await page.evaluate(() => window.skeg!.viewer.settings.follow)).toBe(follows); // Space did not toggle the box
    // "one step (Space)": the click steps, then Space steps once more, not twice.
    await click(page, page.getByRole('button', { name: 'one step (Space)' }));
    await stepped(page, 2);
    expect(await focused(page)).toBe('BUTTON');
    await page.keyboard.press('Space');
    await stepped(page, 3);
    await waitFrames(page, 30);
    expect(await steps(page)).toBe(3);
    // M after the button: walk → interactive.
    await page.keyboard.press('KeyM');
    expect(await mode(page)).toBe('interactive');

    // A text field keeps its keys: typing M and 3 into the cell size changes neither mode nor camera.
    const cell = page.locator('.lil-gui .lil-controller', { hasText: 'cell size' }).locator('input');
    await click(page, cell);
    expect(await focused(page)).toMatch(/^INPUT (text|number)$/);
    const y = await cameraY(page);
    await page.keyboard.press('KeyM');
    await page.keyboard.press('Digit3');
    await waitFrames(page, 2);
    expect(await mode(page)).toBe('interactive');
    expect(await cameraY(page)).toBeCloseTo(y, 6);
    expect(await page.evaluate(() => window.skeg!.errors)).toEqual([]);
    expect(app.browser.errors).toEqual([]);
  });
});
