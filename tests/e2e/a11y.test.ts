// Accessibility in real headless Chromium: axe-core (@axe-core/playwright) finds no violation
// on the app (dist/, desktop and phone size) nor on the example page (dist-lib); the element
// has a role and a name that names its character, one tab stop that Tab leaves again, keyboard
// posing that moves a joint by the expected amount and pins it, a polite live region, and
// prefers-reduced-motion (no auto-walk, no camera easing) unless `motion="full"`.
import { join } from 'node:path';
import AxeBuilder from '@axe-core/playwright';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { useApp, useRepoSite } from '../support/app-page.js';
import { OUTPUT_DIR } from '../support/browser.js';

const app = useApp('/a11y/', [960, 640]);
const site = useRepoSite('/site/');

/** axe's violations as short lines (rule, impact, the first nodes), for a readable failure. */
async function violations(page: Page): Promise<string[]> {
  const result = await new AxeBuilder({ page }).analyze();
  return result.violations.map((v) => `${v.id} (${v.impact}): ${v.help} — ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(', ')}`);
}

async function openExample(width = 900, height = 760, prepare?: (page: Page) => Promise<void>): Promise<Page> {
  const page = await app.browser.newPage(width, height);
  await prepare?.(page);
  await page.goto(site.url + 'examples/embed.html', { waitUntil: 'load' });
  await page.waitForFunction(() => ['left', 'right'].every((id) => (document.getElementById(id) as any)?.viewerInstance?.frames > 2), null, { timeout: 60_000 });
  return page;
}

const elementFrames = async (page: Page, id: string, n: number) => {
  const start = await page.evaluate((id) => (document.getElementById(id) as any).viewerInstance.frames as number, id);
  await page.waitForFunction(([id, target]) => (document.getElementById(id as string) as any).viewerInstance.frames >= (target as number), [id, start + n], { timeout: 60_000 });
};

describe('axe-core', () => {
  it('finds no violation on the app, at desktop and at phone size, with the help open', async () => {
    const page = await app.open();
    expect(await violations(page)).toEqual([]);
    await page.keyboard.press('Slash');
    expect(await page.locator('.skeg-help').isVisible()).toBe(true);
    // The help is made from the key table: keyboard posing is in it.
    const help = await page.locator('.skeg-help').textContent();
    for (const words of ['select the next joint', 'PageUp', 'pin / unpin the selected joint', 'long press a joint']) expect(help).toContain(words);
    expect(await violations(page)).toEqual([]);
    await page.close();

    const phone = await app.open('?mode=interactive', 390, 844);
    expect(await violations(phone)).toEqual([]);
    await phone.screenshot({ path: join(OUTPUT_DIR, 'a11y-app-phone.png') });
    await phone.close();
  });

  it('finds no violation on the example page', async () => {
    const page = await openExample();
    expect(await violations(page)).toEqual([]);
    await page.close();
  });
});

describe('<skeg-viewer> for the keyboard and screen readers', () => {
  it('has a role and a name naming its character (alt replaces it; controls off: an image)', async () => {
    const page = await openExample();
    const semantics = (id: string) => page.evaluate((id) => {
      const el = document.getElementById(id)!;
      return [el.getAttribute('role'), el.getAttribute('aria-label')];
    }, id);
    const [role, name] = await semantics('right');
    expect(role).toBe('application');
    expect(name).toMatch(/^The nose guy, a 3-D character by Skeg/);
    expect((await semantics('left'))[1]).toMatch(/^The penguin/);
    await page.evaluate(() => document.getElementById('left')!.setAttribute('alt', 'A penguin walking on rails'));
    expect(await semantics('left')).toEqual(['application', 'A penguin walking on rails']);
    await page.evaluate(() => document.getElementById('left')!.setAttribute('controls', 'off'));
    expect((await semantics('left'))[0]).toBe('img');
    expect(await page.getByRole('img', { name: 'A penguin walking on rails' }).count()).toBe(1);
    await page.close();
  });

  it('is one tab stop each; the keys pose a joint by the expected amount and pin it; Tab leaves', async () => {
    const page = await openExample();
    // Nothing inside a viewer takes a tab stop of its own (canvas, toolbar, menu).
    const inner = await page.evaluate(() => ['left', 'right'].flatMap((id) => [...document.getElementById(id)!.shadowRoot!.querySelectorAll<HTMLElement>('*')].filter((e) => e.tabIndex >= 0).map((e) => `${id} ${e.tagName}`)));
    expect(inner).toEqual([]);
    const active = () => page.evaluate(() => document.activeElement?.id ?? '');
    await page.keyboard.press('Tab');
    expect(await active()).toBe('left');
    await page.keyboard.press('Tab');
    expect(await active()).toBe('right');

    // [ selects the last joint, nose guy's right hand.
    await page.keyboard.press('BracketLeft');
    const right = (fn: string) => page.evaluate(fn);
    expect(await right(`document.getElementById('right').viewerInstance.keyPosing.selected`)).toBe('handR');
    expect(await page.evaluate(() => document.getElementById('right')!.shadowRoot!.querySelector('.skeg-announcer')!.textContent)).toContain('selected handR');
    const hand = () => page.evaluate(() => {
      const rig = (document.getElementById('right') as any).character.rig;
      const j = rig.jointIndex('handR');
      return Array.from(rig.positions().slice(3 * j, 3 * j + 3) as Float32Array);
    });
    const before = await hand();
    // The camera's right and forward directions, as the keys use them.
    const [r, f] = await page.evaluate(() => {
      const camera = (document.getElementById('right') as any).viewerInstance.stage.camera;
      camera.updateMatrixWorld();
      const e = camera.matrixWorld.elements as number[];
      return [[e[0], e[1], e[2]], [-e[8], -e[9], -e[10]]];
    });
    for (let i = 0; i < 3; i++) await page.keyboard.press('ArrowRight');
    await page.keyboard.press('PageUp');
    await elementFrames(page, 'right', 40);
    const after = await hand();
    await page.locator('#right').screenshot({ path: join(OUTPUT_DIR, 'a11y-selected-joint.png') });
    const step = 0.02; // NUDGE_STEP: 3 to the right, 1 away from the camera
    const expected = before.map((b, i) => b + 3 * step * r[i]! + step * f[i]!);
    const miss = Math.hypot(...after.map((a, i) => a - expected[i]!));
    const moved = Math.hypot(...after.map((a, i) => a - before[i]!));
    console.log(`keyboard posing: handR moved ${(moved * 1000).toFixed(1)} mm, ${(miss * 1000).toFixed(2)} mm from the expected point`);
    expect(moved).toBeGreaterThan(0.06);
    expect(miss).toBeLessThan(0.001);

    await page.keyboard.press('Enter');
    const pins = () => page.evaluate(() => {
      const v = (document.getElementById('right') as any).viewerInstance;
      return [...v.pins.keys()].map((j: number) => v.character.rig.jointNames[j]);
    });
    expect(await pins()).toEqual(['handR']);
    expect(await page.evaluate(() => document.getElementById('right')!.shadowRoot!.querySelector('.skeg-announcer')!.textContent)).toContain('pinned handR');

    // Escape lets go of the joint; a second Escape is not the viewer's (it reaches the page).
    const escapeUsed = () => page.evaluate(() => {
      const e = new KeyboardEvent('keydown', { key: 'Escape', code: 'Escape', bubbles: true, cancelable: true });
      document.getElementById('right')!.dispatchEvent(e);
      return e.defaultPrevented;
    });
    expect(await escapeUsed()).toBe(true);
    expect(await right(`document.getElementById('right').viewerInstance.keyPosing.selected`)).toBe(null);
    expect(await escapeUsed()).toBe(false);

    // No trap: Tab goes on past the last viewer, Shift+Tab comes back.
    await page.keyboard.press('Tab');
    expect(await active()).not.toBe('right');
    await page.keyboard.press('Shift+Tab');
    expect(await active()).toBe('right');
    await page.screenshot({ path: join(OUTPUT_DIR, 'a11y-keyboard-posing.png') });
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('honours prefers-reduced-motion: no auto-walk and no camera easing, unless motion="full"', async () => {
    const page = await openExample(900, 760, (p) => p.emulateMedia({ reducedMotion: 'reduce' }));
    await page.evaluate(() => {
      for (const [id, motion] of [['calm', null], ['lively', 'full']] as const) {
        const el = document.createElement('skeg-viewer');
        el.id = id;
        el.setAttribute('auto-walk', '');
        el.setAttribute('resolution', '24');
        if (motion) el.setAttribute('motion', motion);
        document.body.append(el);
      }
    });
    // Below the fold they are paused, but built and loaded with their settings.
    await page.waitForFunction(() => ['calm', 'lively'].every((id) => (document.getElementById(id) as any)?.viewerInstance?.character), null, { timeout: 60_000 });
    const state = (id: string) => page.evaluate((id) => {
      const v = (document.getElementById(id) as any).viewerInstance;
      return { autoWalk: v.settings.autoWalk as boolean, damping: v.stage.controls.enableDamping as boolean };
    }, id);
    expect(await state('calm')).toEqual({ autoWalk: false, damping: false });
    expect(await state('lively')).toEqual({ autoWalk: true, damping: true });
    await page.close();
  });
});
