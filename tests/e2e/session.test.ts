// Undo / redo, autosave and share links through the app (dist/) in real headless Chromium,
// with real pointer events: joints dragged with page.mouse, keys pressed, panel buttons
// clicked; states compared as JSON (document, pose, keyframes), bit for bit.
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { launch, OUTPUT_DIR } from '../support/browser.js';
import { useApp, waitFrames as frames } from '../support/app-page.js';

const app = useApp('/session/', [720, 480]);

/** The viewer's state now as JSON: document, root, root position, rotations, keyframes. */
const stateJson = (page: Page) => page.evaluate(() => {
  const s = window.skeg!.viewer.history.capture()!;
  return JSON.stringify({ document: s.document, root: s.pose.root, rootPosition: s.pose.rootPosition, rotations: Array.from(s.pose.rotations), keyframes: s.keyframes.map((k) => Array.from(k)) });
});
const historyFigures = (page: Page) => page.evaluate(() => {
  const h = window.skeg!.viewer.history.history;
  return { undo: h.undoSteps, redo: h.redoSteps, length: h.length, bytes: h.bytes, budget: h.limits.maxBytes, dropped: h.dropped, documents: h.documentCount };
});

/** Drags joint `name` by (dx, dy) CSS pixels with the mouse in `moves` moves, a frame apart. */
async function dragJoint(page: Page, name: string, dx: number, dy: number, moves = 3): Promise<void> {
  const box = (await page.locator('canvas').boundingBox())!;
  const [x, y] = await page.evaluate((n) => window.skeg!.viewer.jointScreenPosition(n), name);
  await page.mouse.move(box.x + x, box.y + y);
  await page.mouse.down();
  for (let k = 1; k <= moves; k++) {
    await page.mouse.move(box.x + x + (dx * k) / moves, box.y + y + (dy * k) / moves);
    await frames(page, 1);
  }
  await frames(page, 1);
  await page.mouse.up();
  await frames(page, 1);
}

async function altClick(page: Page, name: string): Promise<void> {
  const box = (await page.locator('canvas').boundingBox())!;
  const [x, y] = await page.evaluate((n) => window.skeg!.viewer.jointScreenPosition(n), name);
  await page.keyboard.down('Alt');
  await page.mouse.click(box.x + x, box.y + y);
  await page.keyboard.up('Alt');
  await frames(page, 1);
}

const shot = (page: Page, name: string) => page.screenshot({ path: join(OUTPUT_DIR, name) });

/** Opens the app on the built-in penguin at rest, whatever an earlier test left in the autosave. */
async function openFresh(query: string, width?: number, height?: number): Promise<Page> {
  const page = await app.open(query, width, height);
  await page.evaluate(() => window.skeg!.session.startOver('penguin'));
  await frames(page, 1);
  return page;
}

describe('the session', () => {
  it('undoes every drag, root change and build edit back to the start, and redoes to the same end (JSON equal)', async () => {
    const page = await app.open('?mode=interactive');
    // The state after each edit, to meet again on the way back and forth.
    const states = [await stateJson(page)];
    const drags: [string, number, number][] = [['flipperL', 50, -60], ['head', -30, -20], ['flipperR', -40, 40], ['footR', 30, -20]];
    for (const [joint, dx, dy] of drags) {
      await dragJoint(page, joint, dx, dy);
      states.push(await stateJson(page));
    }
    await altClick(page, 'belly');
    states.push(await stateJson(page));
    await dragJoint(page, 'belly', 40, -30); // the root: carries the whole skeleton
    states.push(await stateJson(page));
    // A build edit as the builder makes one: a new document, then one step.
    await page.evaluate(() => {
      const v = window.skeg!.viewer;
      const doc = JSON.parse(JSON.stringify(v.character!.document)) as { body: { sources: { radius?: number }[] } };
      doc.body.sources[0]!.radius = (doc.body.sources[0]!.radius ?? 0.1) * 1.5;
      v.setCharacter(doc as never);
      v.commitEdit('build: radius');
    });
    states.push(await stateJson(page));
    await dragJoint(page, 'flipperL', -40, 50);
    states.push(await stateJson(page));
    const figures = await historyFigures(page);
    expect(figures.undo).toBe(states.length - 1);
    // The help, made from the key table, lists the keys.
    expect(await page.locator('.skeg-help').textContent()).toMatch(/Ctrl\/⌘ \+ Zundo the last edit.*Shift \+ Ctrl\/⌘ \+ Zredo.*Ctrl\/⌘ \+ Yredo/);
    expect(new Set(states).size).toBe(states.length);
    expect(figures.documents).toBe(2);
    await shot(page, 'session-edited.png');

    // Undo: by keys (Ctrl+Z) and once by the panel's button, state by state to the start.
    for (let i = states.length - 2; i >= 0; i--) {
      if (i === states.length - 3) await page.locator('button', { hasText: 'undo (Ctrl' }).click();
      else await page.keyboard.press('Control+KeyZ');
      await frames(page, 1);
      expect(await stateJson(page), `undo to state ${i}`).toBe(states[i]);
    }
    expect(await page.evaluate(() => [window.skeg!.viewer.canUndo, window.skeg!.viewer.canRedo])).toEqual([false, true]);
    await page.keyboard.press('Control+KeyZ'); // nothing more to undo: nothing changes
    expect(await stateJson(page)).toBe(states[0]);
    expect(await page.evaluate(() => window.skeg!.viewer.character!.rig.root)).toBe('footL');
    await shot(page, 'session-undone.png');

    // Redo: Shift+Ctrl+Z and Ctrl+Y, through the same states to the same end.
    for (let i = 1; i < states.length; i++) {
      await page.keyboard.press(i % 2 === 0 ? 'Control+Shift+KeyZ' : 'Control+KeyY');
      await frames(page, 1);
      expect(await stateJson(page), `redo to state ${i}`).toBe(states[i]);
    }
    expect(await page.evaluate(() => window.skeg!.viewer.canRedo)).toBe(false);

    // A new edit after an undo drops the redo; a mode change and a walk are not steps.
    await page.keyboard.press('Control+KeyZ');
    await dragJoint(page, 'head', 20, -30);
    expect(await page.evaluate(() => window.skeg!.viewer.canRedo)).toBe(false);
    const steps = (await historyFigures(page)).undo;
    await page.keyboard.press('KeyM'); // walk mode
    await page.keyboard.press('Space');
    await frames(page, 30);
    expect((await historyFigures(page)).undo).toBe(steps);
    // Undo works in walk mode too: it puts back the pose before the last drag.
    await page.keyboard.press('Control+KeyZ');
    await frames(page, 2);
    expect(await page.evaluate(() => window.skeg!.viewer.history.history.undoSteps)).toBe(steps - 1);
    const shown = JSON.parse(await stateJson(page)) as { rotations: number[] };
    expect(shown.rotations).toEqual((JSON.parse(states.at(-2)!) as { rotations: number[] }).rotations);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('a reload restores the character, pose and keyframes; a corrupt entry gives a message; start over clears it', async () => {
    const page = await openFresh('?mode=interactive');
    await dragJoint(page, 'flipperL', 40, -50);
    await page.keyboard.press('KeyJ');
    await dragJoint(page, 'head', -30, -10);
    await page.keyboard.press('KeyJ');
    await page.evaluate(() => {
      const v = window.skeg!.viewer;
      v.setCharacter({ ...v.character!.document, name: 'my penguin' });
      v.commitEdit('build: name');
    });
    await dragJoint(page, 'flipperR', -30, 40);
    const before = await stateJson(page);
    expect((JSON.parse(before) as { keyframes: unknown[] }).keyframes.length).toBe(2);
    // The debounced write lands without help.
    await page.waitForFunction(() => (localStorage.getItem('skeg.session') ?? '').includes('my penguin'), null, { timeout: 10_000 });
    await page.evaluate(() => window.skeg!.session.autosave.flush());
    await page.reload({ waitUntil: 'load' });
    await page.waitForFunction(() => window.skeg?.ready === true && window.skeg.viewer.frames > 2, null, { timeout: 30_000 });
    expect(await stateJson(page)).toBe(before);
    expect(await page.evaluate(() => [window.skeg!.viewer.character!.name, window.skeg!.io.timeline.count, window.skeg!.viewer.canUndo])).toEqual(['my penguin', 2, false]);
    expect(await page.locator('#status').textContent()).toContain('restored your last session');
    await shot(page, 'session-reloaded.png');

    // A corrupt entry and a foreign one: a message, the built-in penguin, no crash.
    for (const [entry, message] of [['{"format": "skeg-session", "version": 1, "character": {"name": "x"', 'it is not JSON'], ['{"format": "notes", "text": "hello"}', 'it is not a Skeg session'], ['{"format": "skeg-session", "version": 1, "character": {"name": "x", "skeleton": {"joints": [], "bones": []}, "body": {"sources": []}}, "pose": {"root": "a", "rootPosition": [0, 0, 0], "rotations": []}}', 'the saved session was ignored']] as const) {
      // Written while no autosave is pending (else the reload's pagehide would write over it).
      await page.evaluate((e) => {
        window.skeg!.session.autosave.flush();
        localStorage.setItem('skeg.session', e);
      }, entry);
      const errors = app.browser.errors.length;
      await page.reload({ waitUntil: 'load' });
      await page.waitForFunction(() => window.skeg?.ready === true && window.skeg.viewer.frames > 2, null, { timeout: 30_000 });
      expect(await page.evaluate(() => window.skeg!.viewer.character!.name)).toBe('penguin');
      expect(await page.locator('#error').textContent()).toContain(message);
      expect(await page.locator('#error').isVisible()).toBe(true);
      expect(app.browser.errors.slice(errors)).toEqual([]);
    }
    await shot(page, 'session-corrupt-entry.png');

    // Start over: the File menu item clears the saved session and shows the built-in at rest.
    await dragJoint(page, 'flipperL', 40, -50);
    await page.evaluate(() => window.skeg!.session.autosave.flush());
    expect(await page.evaluate(() => localStorage.getItem('skeg.session'))).not.toBeNull();
    await page.locator('button.lil-title', { hasText: /^File$/ }).click();
    await page.locator('button', { hasText: 'start over with a built-in character' }).click();
    await page.waitForFunction(() => window.skeg!.viewer.character!.rig.boneRotations().every((v, i) => v === (i % 4 === 3 ? 1 : 0)));
    await frames(page, 2);
    await page.evaluate(() => window.skeg!.session.autosave.flush());
    expect(await page.evaluate(() => [localStorage.getItem('skeg.session'), window.skeg!.viewer.canUndo, window.skeg!.io.timeline.count])).toEqual([null, false, 0]);
    await page.close();
  });

  it('a share link opened in a fresh browser shows the same character in the same pose; a broken link says so', async () => {
    const page = await openFresh('?mode=interactive');
    await dragJoint(page, 'flipperL', 60, -40);
    await dragJoint(page, 'footR', 30, -30);
    await page.evaluate(() => {
      const v = window.skeg!.viewer;
      const doc = JSON.parse(JSON.stringify(v.character!.document)) as { name: string; body: { sources: { radius?: number }[] } };
      doc.name = 'shared penguin';
      doc.body.sources[0]!.radius = (doc.body.sources[0]!.radius ?? 0.1) * 1.3;
      v.setCharacter(doc as never);
      v.commitEdit('build');
    });
    await dragJoint(page, 'head', -20, -20);
    const sent = JSON.parse(await stateJson(page)) as Record<string, unknown>;
    // Through the File menu, as a user does it: once with the clipboard allowed (the link is
    // copied, the address bar left alone), once with it denied (the link waits in the address bar).
    const origin = new URL(app.server.url).origin;
    const context = page.context();
    const cdp = await context.newCDPSession(page);
    const share = async () => {
      await page.evaluate(() => (document.getElementById('status')!.textContent = ''));
      await page.locator('button', { hasText: 'share: a link' }).click();
      await page.waitForFunction(() => (document.getElementById('status')!.textContent ?? '').startsWith('share link'));
      return (await page.locator('#status').textContent())!;
    };
    await page.locator('button.lil-title', { hasText: /^File$/ }).click();
    await context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin });
    await page.bringToFront(); // the clipboard is written only from the focused page
    const copied = await share();
    const url = await page.evaluate(() => navigator.clipboard.readText());
    expect(copied).toBe(`share link copied to the clipboard (${url.length.toLocaleString('en')} characters)`);
    expect(await page.evaluate(() => location.hash)).toBe('');
    await context.clearPermissions();
    await cdp.send('Browser.setPermission', { permission: { name: 'clipboard-write' }, setting: 'denied', origin });
    const fallback = await share();
    expect(fallback).toBe(`share link in the address bar (${url.length.toLocaleString('en')} characters): copy it from there`);
    expect(await page.evaluate(() => location.href)).toBe(url);
    await context.clearPermissions();
    await cdp.detach();
    console.log(`share link: ${url.length} characters (character JSON ${(sent.document as string).length} characters)`);
    // README: the penguin's link is about 2 kB (measured 1 905 characters for this edited one; a
    // link over MAX_LINK_CHARS, 8 192, is never made, so that bound could not fail).
    expect(url.length).toBeLessThan(2500);
    expect(url).toMatch(/#s=[A-Za-z0-9_-]+$/);
    await shot(page, 'session-share-sender.png');

    const fresh = await launch();
    try {
      const other = await fresh.newPage(720, 480);
      await other.goto(url, { waitUntil: 'load' });
      await other.waitForFunction(() => window.skeg?.ready === true && window.skeg.viewer.frames > 2, null, { timeout: 30_000 });
      const got = JSON.parse(await stateJson(other)) as Record<string, unknown>;
      expect(got).toEqual({ ...sent, keyframes: [] });
      expect(await other.evaluate(() => [window.skeg!.viewer.character!.name, window.skeg!.viewer.settings.mode, location.hash])).toEqual(['shared penguin', 'interactive', '']);
      await frames(other, 3);
      await other.screenshot({ path: join(OUTPUT_DIR, 'session-share-receiver.png') });

      // Broken links: a message, the default character, nothing else broken.
      for (const hash of ['#s=AAAA', '#s=not*base64', '#s=' + url.split('#s=')[1]!.slice(0, 200)]) {
        await other.goto(url.split('#')[0]! + hash, { waitUntil: 'load' });
        await other.reload({ waitUntil: 'load' }); // a hash change alone does not load the page
        await other.waitForFunction(() => window.skeg?.ready === true && window.skeg.viewer.frames > 2, null, { timeout: 30_000 });
        expect(await other.evaluate(() => window.skeg!.viewer.character!.name)).toBe('penguin');
        expect(await other.locator('#error').textContent()).toContain('This share link is broken');
      }
      await other.screenshot({ path: join(OUTPUT_DIR, 'session-share-broken.png') });
      expect(fresh.errors).toEqual([]);
    } finally {
      await fresh.close();
    }

    // Too big for a link: the posed character is downloaded instead.
    const big = await page.evaluate(async () => {
      const v = window.skeg!.viewer;
      let noise = '';
      for (let i = 0; i < 12_000; i++) noise += String.fromCharCode(33 + Math.floor(Math.random() * 90));
      v.setCharacter({ ...v.character!.document, description: noise });
      v.commitEdit('build: description');
      return window.skeg!.session.share();
    });
    expect('file' in big).toBe(true);
    expect(await page.locator('#status').textContent()).toContain('too big for a link');
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('300 drags keep the last 200 steps, each costing its pose (16 bytes a bone + ~160), the document once', { timeout: 600_000 }, async () => {
    // The body hidden: 300 drags of frames that mesh nothing.
    const page = await openFresh('?mode=interactive&body=0', 480, 320);
    // 300 drags walk the flippers about the small page: keep the panel and the toolbar from
    // coming between the mouse and the canvas (their own tests are elsewhere).
    await page.addStyleTag({ content: '.lil-gui, #toolbar { display: none !important; }' });
    const start = await historyFigures(page);
    expect(start.undo).toBe(0);
    // The first 4 with the real mouse, the rest as the same pointer events dispatched in the
    // page (one move, a frame of IK, let go: each drag changes the pose, so each is a step):
    // the mouse's protocol round trips made this test 77 s of the suite.
    for (let i = 0; i < 4; i++) await dragJoint(page, i % 2 === 0 ? 'flipperL' : 'flipperR', i % 4 < 2 ? 25 : -25, i % 4 < 2 ? -20 : 20, 1);
    await page.evaluate(async (n) => {
      const viewer = window.skeg!.viewer;
      const canvas = viewer.canvas;
      const frame = () => new Promise<void>((r) => requestAnimationFrame(() => r()));
      const send = (type: string, x: number, y: number) => {
        const r = canvas.getBoundingClientRect();
        canvas.dispatchEvent(new PointerEvent(type, { bubbles: true, cancelable: true, pointerId: 1, pointerType: 'mouse', isPrimary: true, button: 0, buttons: type === 'pointerup' ? 0 : 1, clientX: r.left + x, clientY: r.top + y }));
      };
      for (let i = 4; i < n; i++) {
        const [x, y] = viewer.jointScreenPosition(i % 2 === 0 ? 'flipperL' : 'flipperR');
        const [dx, dy] = i % 4 < 2 ? [25, -20] : [-25, 20];
        send('pointerdown', x, y);
        send('pointermove', x + dx, y + dy);
        await frame();
        await frame();
        send('pointerup', x + dx, y + dy);
        await frame();
      }
    }, 300);
    const f = await historyFigures(page);
    console.log(`after 300 drags: ${f.undo} undo steps kept, ${f.dropped} dropped, ${f.bytes} bytes (${f.documents} document) of a ${f.budget}-byte budget`);
    expect(f.undo).toBe(200);
    expect(f.dropped).toBe(100); // the start and the first 99 drags
    expect(f.documents).toBe(1);
    // Under the budget by the trimming itself (that bound could not fail): what README claims is
    // the cost, the one document once (UTF-16) and each state its pose, 16 bytes a bone plus
    // ~160 (and its label and root name). Measured 89 506 bytes for 201 states.
    const { documentChars, bones } = await page.evaluate(() => {
      const s = window.skeg!.viewer.history.capture()!;
      return { documentChars: s.document.length, bones: s.pose.rotations.length / 4 };
    });
    const perState = (f.bytes - 2 * documentChars) / f.length;
    console.log(`history: ${f.length} states, ${perState.toFixed(1)} bytes a state besides the document (${bones} bones)`);
    expect(f.length).toBe(201);
    expect(perState).toBeGreaterThanOrEqual(16 * bones + 160);
    expect(perState).toBeLessThan(16 * bones + 160 + 64);
    // 200 undos reach the oldest kept step, and no further.
    const undone = await page.evaluate(() => {
      let n = 0;
      while (window.skeg!.viewer.undo()) n++;
      return n;
    });
    expect(undone).toBe(200);
    expect(await page.evaluate(() => window.skeg!.viewer.history.history.current!.label)).toBe('drag flipperR');
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });
});
