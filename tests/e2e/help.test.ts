// The app's help, in real headless Chromium with real keys and mouse: grouped by task (walk,
// pose, build, view, files; the touch gestures last on a desktop), folded but the current mode's
// group, so it opens short; it ends above the toolbar; its search box shows the rows that match
// across the groups and keeps its keys (typing "mirror" there does not switch the mode). Before,
// it was one table of 56 rows, 86 % of the window tall (scrolled through about four times), centred over the toolbar.
// The phone's help (touch first) is in phone.test.ts. Screenshots: test-output/help-*.png.
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { KEY_BINDINGS, POINTER_HELP } from '../../web/src/controls/keys.js';
import { useApp } from '../support/app-page.js';
import { OUTPUT_DIR } from '../support/browser.js';

const app = useApp('/help/', [960, 640]);

/** The help's groups in order: key, open, rows shown. */
function helpGroups(page: Page) {
  return page.evaluate(() => [...document.querySelectorAll<HTMLDetailsElement>('.skeg-help-group')].filter((g) => !g.hidden).map((g) => ({
    group: g.dataset.group!,
    open: g.open,
    rows: [...g.querySelectorAll('tr')].filter((r) => !r.hidden).map((r) => r.textContent!),
  })));
}

const box = async (page: Page, selector: string) => (await page.locator(selector).boundingBox())!;

describe('the help', () => {
  it('opens on the walk group alone, short and above the toolbar; each group lists its keys', async () => {
    const page = await app.open();
    await page.keyboard.press('Slash');
    expect(await page.locator('.skeg-help').isVisible()).toBe(true);
    const groups = await helpGroups(page);
    expect(groups.map((g) => g.group)).toEqual(['walk', 'pose', 'build', 'view', 'file', 'touch']);
    expect(groups.filter((g) => g.open).map((g) => g.group)).toEqual(['walk']);
    // Every row of the key table and the pointer help is in one group.
    const rows = groups.reduce((n, g) => n + g.rows.length, 0);
    expect(rows).toBe(KEY_BINDINGS.length + POINTER_HELP.length);
    expect(groups.find((g) => g.group === 'walk')!.rows.join(' ')).toMatch(/Spaceone walk step.*W \/ ↑ \(hold\)walk continuously/);
    expect(groups.find((g) => g.group === 'file')!.rows.join(' ')).toMatch(/Ctrl\/⌘ \+ Zundo the last edit/);
    const help = await box(page, '.skeg-help');
    const toolbar = await box(page, '#toolbar');
    console.log(`help at 960×640: ${help.height.toFixed(0)} px tall (bottom ${(help.y + help.height).toFixed(0)}, toolbar top ${toolbar.y.toFixed(0)}), ${rows} rows in ${groups.length} groups, open: walk`);
    await page.screenshot({ path: join(OUTPUT_DIR, 'help-desktop.png') });
    expect(help.y + help.height).toBeLessThanOrEqual(toolbar.y);
    // Short: it fits without scrolling (before: 56 rows in one table, about four of its 550 px
    // heights to scroll through); measured 442 px.
    expect(help.height).toBeLessThan(0.75 * 640);
    expect(await page.locator('.skeg-help').evaluate((e) => e.scrollHeight <= e.clientHeight)).toBe(true);
    expect(app.browser.errors).toEqual([]);
  });

  it('opens on the mode\'s group: Build in build mode, Pose in interactive mode', async () => {
    const page = await app.open('?mode=build');
    await page.keyboard.press('KeyH');
    expect((await helpGroups(page)).filter((g) => g.open).map((g) => g.group)).toEqual(['build']);
    expect(await page.locator('.skeg-help').innerText()).toMatch(/drag out from a ball/);
    await page.keyboard.press('KeyH');
    await page.keyboard.press('KeyM'); // build → walk
    await page.keyboard.press('KeyM'); // walk → interactive
    expect(await page.evaluate(() => window.skeg!.viewer.settings.mode)).toBe('interactive');
    await page.keyboard.press('KeyH');
    expect((await helpGroups(page)).filter((g) => g.open).map((g) => g.group)).toEqual(['pose']);
    expect(app.browser.errors).toEqual([]);
  });

  it('its search shows the rows that match in every group and keeps its keys', async () => {
    const page = await app.open();
    await page.keyboard.press('Slash');
    const search = page.getByRole('searchbox', { name: 'Search the help' });
    await search.click();
    await page.keyboard.type('mirror');
    // The M of "mirror" went into the box, not to the viewer (walk → interactive).
    expect(await page.evaluate(() => window.skeg!.viewer.settings.mode)).toBe('walk');
    let groups = await helpGroups(page);
    expect(groups.map((g) => [g.group, g.open, g.rows.length])).toEqual([['build', true, 2]]);
    expect(groups[0]!.rows[0]).toMatch(/^drag out from a ballgrow a new joint \(a bone\); with mirror, two/);
    expect(groups[0]!.rows[1]).toMatch(/^LX-mirror on\/off/);
    await search.fill('pin');
    groups = await helpGroups(page);
    const found = groups.flatMap((g) => g.rows);
    console.log(`help search "pin": ${found.length} rows in ${groups.map((g) => g.group).join(', ')}: ${found.join(' | ')}`);
    expect(groups.map((g) => g.group)).toEqual(['pose', 'touch']);
    // Each group's count says how many of its rows match.
    expect(await page.locator('.skeg-help-group:not([hidden]) .skeg-help-count').allTextContents()).toEqual(['2', '3']);
    expect(found.every((r) => r.toLowerCase().includes('pin'))).toBe(true);
    expect(found.length).toBe(5); // Shift+click, Enter, tap, long press, and the pinch
    await page.screenshot({ path: join(OUTPUT_DIR, 'help-search.png') });
    await search.fill('zzz');
    expect(await helpGroups(page)).toEqual([]);
    expect(await page.locator('.skeg-help-none').isVisible()).toBe(true);
    await search.fill('');
    groups = await helpGroups(page);
    expect(groups.length).toBe(6);
    expect(groups.filter((g) => g.open).map((g) => g.group)).toEqual(['walk']);
    expect(app.browser.errors).toEqual([]);
  });
});
