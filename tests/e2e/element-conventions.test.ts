// <skeg-viewer>'s web-component conventions, from the library build (dist-lib/standalone) in
// real headless Chromium: attributes reflected as properties (both ways, and set before the
// element is defined), drag-start / drag / drag-end events from a real mouse drag, undo() and
// redo() of a drag (Ctrl+Z during it ignored), and theming by CSS custom properties and ::part().
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { OUTPUT_DIR } from '../support/browser.js';
import { useRepoSite } from '../support/app-page.js';

const site = useRepoSite('/site/', { browser: true });

async function openExample(css = ''): Promise<Page> {
  const page = await site.browser.newPage(900, 760);
  if (css) await page.addInitScript((css) => document.addEventListener('DOMContentLoaded', () => document.head.append(Object.assign(document.createElement('style'), { textContent: css }))), css);
  await page.goto(site.url + 'examples/embed.html', { waitUntil: 'load' });
  await page.waitForFunction(() => ['left', 'right'].every((id) => (document.getElementById(id) as any)?.viewerInstance?.frames > 2), null, { timeout: 60_000 });
  return page;
}

const frames = (page: Page, id: string, n: number) =>
  page.evaluate(async ({ id, n }) => {
    const v = (document.getElementById(id) as any).viewerInstance;
    const end = v.frames + n;
    while (v.frames < end) await new Promise((r) => requestAnimationFrame(r));
  }, { id, n });

describe('<skeg-viewer> conventions', () => {
  it('reflects every observed attribute as a property, both ways, and applies what is set', async () => {
    const page = await openExample();
    const r = await page.evaluate(async () => {
      const el = document.getElementById('left') as any;
      const Element = customElements.get('skeg-viewer') as any;
      const camel = (a: string) => (a === 'character' ? 'characterName' : a.replace(/-(\w)/g, (_: string, c: string) => c.toUpperCase()));
      const missing = (Element.observedAttributes as string[]).filter((a) => !(camel(a) in Element.prototype));
      const read = { mode: el.mode, characterName: el.characterName, resolution: el.resolution, autoWalk: el.autoWalk, controls: el.controls, background: el.background, src: el.src, alt: el.alt };
      el.mode = 'interactive';
      el.resolution = 24;
      el.controls = false;
      el.autoWalk = true;
      el.background = '#203040';
      el.alt = 'A walking penguin';
      const attrs = ['mode', 'resolution', 'controls', 'auto-walk', 'background', 'alt'].map((a) => [a, el.getAttribute(a)]);
      const v = el.viewerInstance;
      const applied = { mode: v.settings.mode, resolution: v.settings.resolution, controls: v.stage.controls.enabled, autoWalk: v.settings.autoWalk, background: v.stage.scene.background.getHexString() };
      el.autoWalk = false;
      el.resolution = null;
      el.controls = true;
      el.setAttribute('mode', 'nonsense');
      const after = { autoWalk: el.hasAttribute('auto-walk'), resolution: el.hasAttribute('resolution'), controls: el.getAttribute('controls'), mode: el.mode };
      const shown = el.shadowRoot.querySelector('[part~="error"]');
      const modeError = { hidden: shown.hidden, text: shown.textContent };
      const loaded = new Promise<string>((resolve) => el.addEventListener('skeg-ready', (e: CustomEvent) => resolve(e.detail.character), { once: true }));
      el.characterName = 'barbapapa';
      return { missing, read, attrs: Object.fromEntries(attrs), applied, after, modeError, character: el.getAttribute('character'), loaded: await loaded };
    });
    expect(r.missing).toEqual([]);
    expect(r.read).toEqual({ mode: 'walk', characterName: 'penguin', resolution: 40, autoWalk: false, controls: true, background: '#dfe7f1', src: '', alt: '' });
    expect(r.attrs).toEqual({ mode: 'interactive', resolution: '24', controls: 'off', 'auto-walk': '', background: '#203040', alt: 'A walking penguin' });
    expect(r.applied).toEqual({ mode: 'interactive', resolution: 24, controls: false, autoWalk: true, background: '203040' });
    // An unknown mode reads as the default, like a built-in enumerated attribute.
    expect(r.after).toEqual({ autoWalk: false, resolution: false, controls: 'on', mode: 'walk' });
    // …and is reported in the element's error box, not on the console.
    expect(r.modeError).toEqual({ hidden: false, text: 'mode must be "walk", "interactive" or "build", got "nonsense"' });
    expect(r.character).toBe('barbapapa');
    expect(r.loaded).toBe('barbapapa');
    expect(site.browser.errors).toEqual([]); // every console error since the browser started (the bad mode is not one)
    await page.close();
  });

  it('keeps properties set before the element was defined', async () => {
    const page = await openExample();
    const r = await page.evaluate(async () => {
      const el = document.createElement('skeg-late') as any;
      el.mode = 'interactive';
      el.characterName = 'noseguy';
      el.style.cssText = 'width: 200px; height: 150px';
      document.body.append(el);
      // What defineSkegViewer(tag) does for another tag name: a subclass, defined now.
      customElements.define('skeg-late', class extends (customElements.get('skeg-viewer') as CustomElementConstructor) {});
      await el.ready;
      return { mode: el.getAttribute('mode'), character: el.character?.name, viewerMode: el.viewerInstance?.settings.mode };
    });
    expect(r).toEqual({ mode: 'interactive', character: 'nose guy', viewerMode: 'interactive' });
    expect(site.browser.errors).toEqual([]);
    await page.close();
  });

  it('fires skeg-drag-start, skeg-drag… and skeg-drag-end for one mouse drag of a joint', async () => {
    const page = await openExample();
    await page.evaluate(() => {
      const log: string[] = [];
      (window as any).dragLog = log;
      const el = document.getElementById('right')!;
      for (const type of ['skeg-drag-start', 'skeg-drag', 'skeg-drag-end'] as const) {
        document.addEventListener(type, (e) => log.push(`${type}:${(e as CustomEvent).detail.joint}:${(e.target as HTMLElement).id}`));
      }
      el.scrollIntoView();
    });
    const box = (await page.locator('#right').boundingBox())!;
    const [sx, sy] = await page.evaluate(() => (document.getElementById('right') as any).viewerInstance.jointScreenPosition('handL'));
    await page.mouse.move(box.x + sx, box.y + sy);
    await frames(page, 'right', 1);
    await page.mouse.down();
    for (let k = 1; k <= 5; k++) {
      await page.mouse.move(box.x + sx + 6 * k, box.y + sy - 8 * k);
      await frames(page, 'right', 1);
    }
    await page.mouse.up();
    await frames(page, 'right', 2);
    const log = await page.evaluate(() => (window as any).dragLog as string[]);
    expect(log[0]).toBe('skeg-drag-start:handL:right');
    expect(log.at(-1)).toBe('skeg-drag-end:handL:right');
    const drags = log.slice(1, -1);
    // One skeg-drag per pointer move (five moves, a frame apart).
    expect(drags.length).toBe(5);
    expect(new Set(drags)).toEqual(new Set(['skeg-drag:handL:right']));
    expect(site.browser.errors).toEqual([]);
    await page.close();
  });

  it('undo() puts a mouse-dragged joint back exactly, redo() brings the drag back; Ctrl+Z during a drag is ignored, a key hold is let go first', async () => {
    const page = await openExample();
    type State = { positions: number[]; rotations: number[]; canUndo: boolean; canRedo: boolean; steps: number };
    const state = () => page.evaluate((): State => {
      const el = document.getElementById('right') as any;
      const rig = el.character.rig;
      return { positions: Array.from(rig.positions() as Float32Array), rotations: Array.from(rig.boneRotations() as Float32Array), canUndo: el.canUndo, canRedo: el.canRedo, steps: el.viewerInstance.history.history.undoSteps };
    });
    const call = (method: 'undo' | 'redo') => page.evaluate((m) => (document.getElementById('right') as any)[m]() as boolean, method);
    await page.evaluate(() => {
      const el = document.getElementById('right') as any;
      el.scrollIntoView();
      el.focus();
      const texts: string[] = [];
      (window as any).statusLog = texts;
      new MutationObserver(() => texts.push(el.shadowRoot.querySelector('[part~="status"]').textContent)).observe(el.shadowRoot.querySelector('[part~="status"]'), { childList: true, characterData: true, subtree: true });
    });
    const before = await state();
    expect(before).toMatchObject({ canUndo: false, canRedo: false, steps: 0 });
    const handL = await page.evaluate(() => (document.getElementById('right') as any).character.rig.jointIndex('handL') as number);
    const hand = (s: State) => s.positions.slice(3 * handL, 3 * handL + 3);
    const moved = (s: State) => Math.hypot(...hand(s).map((v, k) => v - hand(before)[k]!));
    const worst = (a: State, b: State) => Math.max(...a.positions.map((v, i) => Math.abs(v - b.positions[i]!)));
    const box = (await page.locator('#right').boundingBox())!;
    /** Presses the mouse on handL and moves it `moves` times by (dx, dy) px, a frame each. */
    const dragHand = async (moves: number, dx: number, dy: number) => {
      const [sx, sy] = await page.evaluate(() => (document.getElementById('right') as any).viewerInstance.jointScreenPosition('handL'));
      await page.mouse.move(box.x + sx, box.y + sy);
      await frames(page, 'right', 1);
      await page.mouse.down();
      for (let k = 1; k <= moves; k++) {
        await page.mouse.move(box.x + sx + dx * k, box.y + sy + dy * k);
        await frames(page, 'right', 1);
      }
    };

    // One drag, one step: undo() puts the hand back bit for bit, redo() brings the drag back.
    await dragHand(5, 6, -8);
    await page.mouse.up();
    await frames(page, 'right', 2);
    const after = await state();
    expect(moved(after)).toBeGreaterThan(0.1);
    expect(after).toMatchObject({ canUndo: true, canRedo: false, steps: 1 });
    expect(await call('undo')).toBe(true);
    await frames(page, 'right', 2);
    const undone = await state();
    // The dragged joint and the pose (bone rotations) come back bit for bit; other joints within
    // f32 rounding of the root's position, which the history keeps as the f32 positions give it.
    expect(hand(undone)).toEqual(hand(before));
    expect(undone.rotations).toEqual(before.rotations);
    expect(worst(undone, before)).toBeLessThan(1e-8);
    expect(undone).toMatchObject({ canUndo: false, canRedo: true, steps: 0 });
    expect(await call('undo')).toBe(false);
    expect(await call('redo')).toBe(true);
    await frames(page, 'right', 2);
    const redone = await state();
    // The pose bit for bit; the joints within an f32 step (the live root's double-precision
    // position comes back as its f32 one).
    expect(redone.rotations).toEqual(after.rotations);
    expect(worst(redone, after)).toBeLessThan(1e-7);
    expect(redone).toMatchObject({ canUndo: true, canRedo: false, steps: 1 });

    // Mid-drag, Ctrl+Z and undo() are ignored (the first drag stays done); the drag ends as one step.
    expect(await page.evaluate(() => document.activeElement?.id)).toBe('right');
    await dragHand(3, -8, 6);
    const mid = await state();
    expect(worst(mid, redone)).toBeGreaterThan(0.01);
    await page.keyboard.press('Control+KeyZ');
    expect(await call('undo')).toBe(false);
    expect(await call('redo')).toBe(false);
    await frames(page, 'right', 1);
    expect(await state()).toMatchObject({ canUndo: true, canRedo: false, steps: 1 });
    expect(await page.evaluate(() => (window as any).statusLog as string[])).toContain('undo waits until the drag ends');
    await page.mouse.move(box.x + box.width / 2, box.y + 20); // further, still dragging
    await frames(page, 'right', 2);
    await page.mouse.up();
    await frames(page, 'right', 2);
    expect(await state()).toMatchObject({ canUndo: true, canRedo: false, steps: 2 });
    await page.keyboard.press('Control+KeyZ');
    await frames(page, 'right', 2);
    const back = await state();
    expect(back.rotations).toEqual(redone.rotations);
    expect(back).toMatchObject({ canUndo: true, canRedo: true, steps: 1 });

    // A joint held by the keys (] selects, arrows move) is let go by Ctrl+Z: its moves are the step undone.
    await page.keyboard.press('BracketRight');
    for (let k = 0; k < 3; k++) await page.keyboard.press('ArrowUp');
    await frames(page, 'right', 3);
    const nudged = await state();
    expect(worst(nudged, back)).toBeGreaterThan(0.01);
    await page.keyboard.press('Control+KeyZ');
    await frames(page, 'right', 2);
    const unnudged = await state();
    expect(unnudged).toMatchObject({ canUndo: true, canRedo: true, steps: 1 });
    expect(unnudged.rotations).toEqual(back.rotations);
    expect(worst(unnudged, back)).toBeLessThan(1e-7);
    console.log(`element undo: handL moved ${(moved(after) * 1000).toFixed(1)} mm by the drag, ${moved(undone)} m from its start after undo(); worst joint ${worst(undone, before).toExponential(2)} m after undo(), ${worst(redone, after).toExponential(2)} m after redo(); the second drag moved the pose ${worst(mid, redone).toFixed(3)} m before Ctrl+Z`);
    expect(site.browser.errors).toEqual([]);
    await page.close();
  });

  it('is themed by CSS custom properties and ::part(status) / ::part(error)', async () => {
    const css = `
      skeg-viewer { --skeg-background: #336699; --skeg-status-color: rgb(255, 0, 0); --skeg-error-color: rgb(1, 2, 3); }
      #right { --skeg-background: #aa5500; }
      skeg-viewer::part(error) { background: rgb(0, 128, 0); }
      skeg-viewer::part(status) { font-size: 17px; }
    `;
    const page = await openExample(css);
    const r = await page.evaluate(async () => {
      const left = document.getElementById('left') as any;
      const right = document.getElementById('right') as any;
      const status = left.shadowRoot.querySelector('[part~="status"]');
      const error = right.shadowRoot.querySelector('[part~="error"]');
      right.setAttribute('mode', 'fly'); // shows the error box
      right.removeAttribute('background'); // back to --skeg-background
      const s = getComputedStyle(status);
      const e = getComputedStyle(error);
      return {
        // The attribute wins over the custom property.
        left: left.viewerInstance.stage.scene.background.getHexString(),
        right: right.viewerInstance.stage.scene.background.getHexString(),
        status: [s.color, s.fontSize],
        error: [e.color, e.backgroundColor, error.hidden],
      };
    });
    expect(r).toEqual({ left: 'dfe7f1', right: 'aa5500', status: ['rgb(255, 0, 0)', '17px'], error: ['rgb(1, 2, 3)', 'rgb(0, 128, 0)', false] });
    await frames(page, 'right', 3);
    // The drawn background is the custom property's colour (a corner of the canvas).
    const corner = await page.evaluate(() => {
      const canvas = (document.getElementById('right') as HTMLElement).shadowRoot!.querySelector('canvas')!;
      const off = new OffscreenCanvas(canvas.width, canvas.height);
      const ctx = off.getContext('2d')!;
      ctx.drawImage(canvas, 0, 0);
      return Array.from(ctx.getImageData(2, 2, 1, 1).data.slice(0, 3));
    });
    expect(Math.max(...corner.map((c, i) => Math.abs(c - [0xaa, 0x55, 0x00][i]!)))).toBeLessThanOrEqual(3);
    await page.screenshot({ path: join(OUTPUT_DIR, 'element-theme.png') });
    expect(site.browser.errors).toEqual([]); // every console error since the browser started (the bad mode is not one)
    await page.close();
  });
});
