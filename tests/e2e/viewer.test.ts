// The viewer's feature modules through the app (dist/) in real headless Chromium: pointer
// posing (Shift+click pins, Alt+click roots, dragging the root carries the skeleton), the key
// actions (camera views and zoom with auto-repeat, toggles, turning, reset, the mode filter),
// the walk's status line, and a page load that logs no console warnings.
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { useApp, waitFrames as frames } from '../support/app-page.js';

const app = useApp('/viewer/', [720, 480]);

const positions = (page: Page) => page.evaluate(() => Array.from(window.skeg!.viewer.character!.rig.positions()));
const jointIndex = (page: Page, name: string) => page.evaluate((n) => window.skeg!.viewer.character!.rig.jointIndex(n), name);
const distance = (a: number[], b: number[], j: number) => Math.hypot(a[3 * j]! - b[3 * j]!, a[3 * j + 1]! - b[3 * j + 1]!, a[3 * j + 2]! - b[3 * j + 2]!);
/** The camera's offset from the orbit target (metres). */
const cameraOffset = (page: Page) => page.evaluate(() => {
  const { camera, controls } = window.skeg!.viewer.stage;
  return camera.position.clone().sub(controls.target).toArray();
});

/** Clicks joint `name` with `modifier` held. */
async function clickJoint(page: Page, name: string, modifier: 'Shift' | 'Alt'): Promise<void> {
  const box = (await page.locator('canvas').boundingBox())!;
  const [x, y] = await page.evaluate((n) => window.skeg!.viewer.jointScreenPosition(n), name);
  await page.keyboard.down(modifier);
  await page.mouse.click(box.x + x, box.y + y);
  await page.keyboard.up(modifier);
  await frames(page, 2);
}

/** Drags joint `name` by (dx, dy) CSS pixels in 6 moves, then lets go. */
async function dragJoint(page: Page, name: string, dx: number, dy: number): Promise<void> {
  const box = (await page.locator('canvas').boundingBox())!;
  const [x, y] = await page.evaluate((n) => window.skeg!.viewer.jointScreenPosition(n), name);
  await page.mouse.move(box.x + x, box.y + y);
  await frames(page, 1);
  await page.mouse.down();
  for (let k = 1; k <= 6; k++) {
    await page.mouse.move(box.x + x + (dx * k) / 6, box.y + y + (dy * k) / 6);
    await frames(page, 1);
  }
  await frames(page, 10);
  await page.mouse.up();
  await frames(page, 2);
}

describe('the viewer', () => {
  it('natural posing (the default) moves the body less than uniform mobility for the same drag; a chain length of 2 keeps it still', async () => {
    const page = await app.open('?mode=interactive');
    const [hip, head] = [await jointIndex(page, 'hip'), await jointIndex(page, 'head')];
    const moved = async (patch: Record<string, unknown>) => {
      await page.evaluate((p) => window.skeg!.viewer.applySettings(p), patch);
      await page.keyboard.press('KeyR');
      await frames(page, 2);
      const before = await positions(page);
      await dragJoint(page, 'flipperL', 50, -60);
      const after = await positions(page);
      return { hip: distance(before, after, hip), head: distance(before, after, head) };
    };
    await page.locator('canvas').focus();
    const uniform = await moved({ naturalPosing: false, plantFeet: false, chainLength: 0 });
    const natural = await moved({ naturalPosing: true, plantFeet: true, chainLength: 0 });
    const chained = await moved({ naturalPosing: true, plantFeet: true, chainLength: 2 });
    console.log(`flipper drag: hip ${(uniform.hip * 1000).toFixed(1)} / ${(natural.hip * 1000).toFixed(1)} / ${(chained.hip * 1000).toFixed(1)} mm, head ${(uniform.head * 1000).toFixed(1)} / ${(natural.head * 1000).toFixed(1)} / ${(chained.head * 1000).toFixed(1)} mm (uniform / natural / natural + chain 2)`);
    expect(natural.hip).toBeLessThan(0.7 * uniform.hip);
    // README: the hip 13 mm instead of 45 mm, the head 56 mm instead of 98 mm (measured 13.1 /
    // 45.0 and 55.5 / 97.5): each within 15 % of its figure.
    const near = (got: number, mm: number) => expect(Math.abs(got * 1000 - mm) / mm).toBeLessThan(0.15);
    near(natural.hip, 13);
    near(uniform.hip, 45);
    near(natural.head, 56);
    near(uniform.head, 98);
    expect(chained.hip).toBeLessThan(1e-4);
    expect(chained.head).toBeLessThan(1e-4);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('pins a joint with Shift+click: it stays put while another joint is dragged', async () => {
    const page = await app.open('?mode=interactive');
    const head = await jointIndex(page, 'head');
    // Unpinned, dragging the flipper up and out pulls the head along.
    const free0 = await positions(page);
    await dragJoint(page, 'flipperL', 60, -90);
    const free1 = await positions(page);
    await page.keyboard.press('KeyR'); // rest pose
    await frames(page, 2);

    await clickJoint(page, 'head', 'Shift');
    expect(await page.evaluate(() => [...window.skeg!.viewer.pins.keys()])).toEqual([head]);
    expect(await page.evaluate(() => window.skeg!.viewer.character!.rig.goalCount)).toBe(1);
    const pinned0 = await positions(page);
    await dragJoint(page, 'flipperL', 60, -90);
    const pinned1 = await positions(page);
    const flipper = await jointIndex(page, 'flipperL');
    console.log(`head moved ${(distance(free0, free1, head) * 1000).toFixed(2)} mm free, ${(distance(pinned0, pinned1, head) * 1000).toFixed(4)} mm pinned; flipper ${(distance(pinned0, pinned1, flipper) * 1000).toFixed(1)} mm`);
    expect(distance(free0, free1, head)).toBeGreaterThan(0.01);
    // Pinned: within the IK's 0.1 mm (measured < 0.005 mm; was 2 mm).
    expect(distance(pinned0, pinned1, head)).toBeLessThan(1e-4);
    expect(distance(pinned0, pinned1, flipper)).toBeGreaterThan(0.05);

    // Shift+click again unpins: the goal goes.
    await clickJoint(page, 'head', 'Shift');
    expect(await page.evaluate(() => window.skeg!.viewer.pins.size)).toBe(0);
    expect(await page.evaluate(() => window.skeg!.viewer.character!.rig.goalCount)).toBe(0);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('makes a joint the root with Alt+click; dragging the root carries the whole skeleton', async () => {
    const page = await app.open('?mode=interactive');
    expect(await page.evaluate(() => window.skeg!.viewer.character!.rig.root)).toBe('footL');
    await clickJoint(page, 'belly', 'Alt');
    expect(await page.evaluate(() => [window.skeg!.viewer.character!.rig.root, window.skeg!.viewer.status])).toEqual(['belly', 'root: belly']);
    const before = await positions(page);
    await dragJoint(page, 'belly', 50, -40);
    const after = await positions(page);
    const belly = await jointIndex(page, 'belly');
    const d = [0, 1, 2].map((i) => after[3 * belly + i]! - before[3 * belly + i]!);
    expect(Math.hypot(...d)).toBeGreaterThan(0.05);
    // Every joint moved by the same vector: a translation, no IK.
    for (let j = 0; j < before.length / 3; j++) {
      for (let i = 0; i < 3; i++) expect(Math.abs(after[3 * j + i]! - before[3 * j + i]! - d[i]!)).toBeLessThan(1e-5);
    }
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('acts on keys: camera views, zoom with auto-repeat, toggles, and only walk keys in walk mode', async () => {
    const page = await app.open('?mode=interactive', 480, 320);
    // The fixed views look along their direction from the framing's distance (or the view's
    // own, when farther): the penguin framed by its mesh at 480×320 stands farther than 2.65 m.
    const framed = Math.hypot(...(await cameraOffset(page)) as [number, number, number]);
    const offsetClose = async (view: number[]) => {
      await frames(page, 2);
      const o = await cameraOffset(page);
      const length = Math.hypot(view[0]!, view[1]!, view[2]!);
      const scale = Math.max(length, framed) / length;
      for (let i = 0; i < 3; i++) expect(o[i]).toBeCloseTo(view[i]! * scale, 3);
    };
    await page.keyboard.press('Digit1');
    await offsetClose([0, 0.5, 2.6]);
    await page.keyboard.press('Digit2');
    await offsetClose([2.6, 0.5, 0]);
    await page.keyboard.press('Digit3');
    await offsetClose([0.01, 3, 0.01]);
    await page.keyboard.press('Digit1');
    await frames(page, 2);
    const front = await cameraOffset(page);
    const zoomed = async (factor: number) => {
      await frames(page, 2);
      const o = await cameraOffset(page);
      for (let i = 0; i < 3; i++) expect(o[i]).toBeCloseTo(front[i]! * factor, 3);
    };
    // '+' acts on every auto-repeat while held: three zoom steps of 0.9.
    await page.keyboard.down('Equal');
    await page.keyboard.down('Equal');
    await page.keyboard.down('Equal');
    await page.keyboard.up('Equal');
    await zoomed(0.729);
    await page.keyboard.press('Minus');
    await zoomed(0.81);

    // Toggles act once per press: a held B (auto-repeating) hides the body once.
    await page.keyboard.down('KeyB');
    await page.keyboard.down('KeyB');
    await page.keyboard.up('KeyB');
    await frames(page, 2);
    expect(await page.evaluate(() => [window.skeg!.viewer.settings.showBody, window.skeg!.viewer.times.triangles])).toEqual([false, 0]);
    await page.keyboard.press('KeyB');
    await page.keyboard.press('KeyK');
    await page.keyboard.press('KeyX');
    await page.keyboard.press('KeyF');
    await frames(page, 2);
    const s = await page.evaluate(() => window.skeg!.viewer.settings);
    expect([s.showBody, s.showSkeleton, s.wireframe, s.follow]).toEqual([true, true, true, false]);
    expect(await page.evaluate(() => window.skeg!.viewer.times.triangles)).toBeGreaterThan(3000);

    // Walk keys do nothing in interactive mode.
    await page.keyboard.press('Space');
    await page.keyboard.press('KeyA');
    await frames(page, 5);
    expect(await page.evaluate(() => [window.skeg!.viewer.settings.mode, window.skeg!.viewer.character!.state()!.steps])).toEqual(['interactive', 0]);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('turns with A and D (a step on the spot), shows the walk in the status line, and resets with R', async () => {
    const page = await app.open('', 480, 320);
    const settled = async (steps: number) => {
      await page.waitForFunction((n) => window.skeg!.viewer.character!.state()!.steps >= n && window.skeg!.viewer.character!.state()!.phase === 'standing', steps, { timeout: 60_000 });
      await frames(page, 2);
      return page.evaluate(() => ({ state: window.skeg!.viewer.character!.state()!, status: window.skeg!.viewer.status, shown: document.getElementById('status')!.textContent }));
    };
    await page.keyboard.press('KeyA');
    const left = await settled(1);
    expect(left.state.steps).toBe(1);
    expect((left.state.heading * 180) / Math.PI).toBeCloseTo(15, 6);
    expect(left.status).toMatch(/^step 1 · standing · heading 15° · head dip \d+\.\d\d mm$/);
    expect(left.shown).toBe(left.status);
    await page.keyboard.press('KeyD');
    const back = await settled(2);
    expect((back.state.heading * 180) / Math.PI).toBeCloseTo(0, 6);
    expect(back.status).toMatch(/^step 2 · standing · heading 0° · /);

    await page.keyboard.press('KeyR');
    await frames(page, 2);
    const reset = await page.evaluate(() => ({ state: window.skeg!.viewer.character!.state()!, status: window.skeg!.viewer.status }));
    expect([reset.state.steps, reset.state.heading]).toEqual([0, 0]);
    expect(reset.status).toBe('step 0 · standing · heading 0° · head dip 0.00 mm');
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('loads and walks with no console warnings', async () => {
    const page = await app.browser.newPage(480, 320);
    const warnings: string[] = [];
    page.on('console', (m) => {
      if (m.type() === 'warning') warnings.push(m.text());
    });
    await page.goto(app.server.url, { waitUntil: 'load' });
    await page.waitForFunction(() => window.skeg?.ready === true && window.skeg.viewer.frames > 2, null, { timeout: 30_000 });
    await page.keyboard.press('Space');
    await page.keyboard.press('KeyM');
    await frames(page, 5);
    expect(warnings).toEqual([]);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });
});
