// The builder in the app (dist/) in real headless Chromium, driven by real pointer events
// (page.mouse): from the one-bone start, with X-mirror, a biped is built in a handful of
// pointer actions (drag out = grow, click = select, wheel = size, Shift+drag = move); it walks
// 6 steps on Space with its feet on the rails and poses in interactive mode. Screenshots of the
// builder go to test-output/ (builder-*.png).
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { OUTPUT_DIR } from '../support/browser.js';
import { useApp, waitFrames } from '../support/app-page.js';

const app = useApp('/builder/', [960, 640]);

type Vec3 = [number, number, number];

/** A model-space point on the page (CSS pixels), through the viewer's camera. */
async function screenOf(page: Page, p: Vec3): Promise<[number, number]> {
  const box = (await page.locator('canvas').boundingBox())!;
  const [x, y] = await page.evaluate(([px, py, pz]) => {
    const v = window.skeg!.viewer;
    const cam = v.stage.camera;
    const q = cam.position.clone().set(px, py, pz).project(cam);
    return [((q.x + 1) / 2) * v.canvas.clientWidth, ((1 - q.y) / 2) * v.canvas.clientHeight];
  }, p);
  return [box.x + x, box.y + y];
}

async function jointOnPage(page: Page, name: string): Promise<[number, number]> {
  const box = (await page.locator('canvas').boundingBox())!;
  const [x, y] = await page.evaluate((n) => window.skeg!.viewer.jointScreenPosition(n), name);
  return [box.x + x, box.y + y];
}

function joint(page: Page, name: string): Promise<Vec3> {
  return page.evaluate((n) => window.skeg!.viewer.character!.document.skeleton.joints.find((j) => j.name === n)!.position as Vec3, name);
}

describe('the builder', () => {
  it('builds a biped from one bone with mirror in a few pointer actions; it walks 6 steps on its rails and poses', async () => {
    const page = await app.open('?mode=build', 960, 640);
    await page.evaluate(() => {
      const v = window.skeg!.viewer;
      (window as unknown as { edits: string[] }).edits = [];
      v.callbacks.onBuildEdit = (label) => (window as unknown as { edits: string[] }).edits.push(label);
      v.build.useTemplate('one bone');
    });
    await page.keyboard.press('Digit1'); // the front camera: drags land on the x–y plane
    await waitFrames(page, 3);
    await page.screenshot({ path: join(OUTPUT_DIR, 'builder-start.png') });
    expect(await page.evaluate(() => window.skeg!.viewer.status)).toMatch(/drag out from a ball to grow a bone/);
    // The one-bone start has capsules on, and says so: a first build is a body, not balls apart.
    expect(await page.evaluate(() => window.skeg!.viewer.status)).toMatch(/capsules on \(C\)/);

    let actions = 0;
    /** One pointer action: press on `from`'s joint, move to the model point `to`, release. */
    const drag = async (from: string, to: Vec3, shift = false) => {
      const [sx, sy] = await jointOnPage(page, from);
      const [tx, ty] = await screenOf(page, to);
      await page.mouse.move(sx, sy);
      if (shift) await page.keyboard.down('Shift');
      await page.mouse.down();
      for (let k = 1; k <= 5; k++) await page.mouse.move(sx + ((tx - sx) * k) / 5, sy + ((ty - sy) * k) / 5);
      await page.mouse.up();
      if (shift) await page.keyboard.up('Shift');
      actions++;
    };
    const click = async (name: string) => {
      const [x, y] = await jointOnPage(page, name);
      await page.mouse.click(x, y);
      actions++;
    };

    await drag('hip', [0.11, 0.27, 0]); // knees, both sides
    const capsules = () => page.evaluate(() => window.skeg!.viewer.character!.document.body.sources.filter((s) => s.kind === 'capsule').map((s) => s.bone));
    expect(await capsules()).toEqual([['hip', 'chest'], ['hip', 'joint1.L'], ['hip', 'joint1.R']]); // the grown bones' capsules
    await drag('joint1.L', [0.11, 0.04, 0.02]); // feet under them
    await drag('chest', [0, 1.0, 0]); // the head, on the middle plane
    await drag('chest', [0.25, 0.62, 0]); // arms
    await drag('joint4.R', [-0.29, 0.42, 0]); // hands (from the right side: mirrored to the left)
    await click('joint2.L');
    await page.keyboard.press('KeyT'); // the feet (and each foot a part of its own)
    const [hx, hy] = await jointOnPage(page, 'joint3');
    await page.mouse.move(hx, hy);
    await page.mouse.wheel(0, -400); // a bigger head
    actions++;
    await page.waitForFunction(() => window.skeg!.viewer.build.selected === 'joint3');
    const wheeled = await page.evaluate(() => window.skeg!.viewer.build.radius);
    // 80 % of the chest's 0.28, then × e^0.6 (measured 0.4082; was > 0.224 × 1.5).
    expect(wheeled).toBeCloseTo(0.224 * Math.exp(0.6), 3);
    // The selected ball's knob: drag it out to 12 cm from the centre (the ball's surface radius).
    const knob = (await page.evaluate(() => window.skeg!.viewer.build.knobScreenPosition()))!;
    const box = (await page.locator('canvas').boundingBox())!;
    const centre = await joint(page, 'joint3');
    const [kx, ky] = await screenOf(page, [centre[0] + 0.12, centre[1], centre[2]]);
    await page.mouse.move(box.x + knob[0], box.y + knob[1]);
    await page.mouse.down();
    for (let k = 1; k <= 4; k++) await page.mouse.move(box.x + knob[0] + ((kx - box.x - knob[0]) * k) / 4, box.y + knob[1] + ((ky - box.y - knob[1]) * k) / 4);
    await page.mouse.up();
    actions++;
    const sized = await page.evaluate(() => window.skeg!.viewer.build.radius);
    expect(sized).toBeCloseTo(0.12 / 0.4542, 2); // a lone ball's surface radius is 0.4542 R at iso 0.5
    await drag('joint3', [0, 1.04, 0.03], true); // Shift+drag: move the head up
    await waitFrames(page, 3);
    await page.screenshot({ path: join(OUTPUT_DIR, 'builder-built.png') });
    // (9 pointer actions: 'actions ≤ 30' was a count of the test's own calls, which could not fail;
    // what they built is checked below, joint by joint and edit by edit.)
    console.log(`builder: a biped in ${actions} pointer actions`);

    const built = await page.evaluate(() => ({
      doc: window.skeg!.viewer.character!.document,
      edits: (window as unknown as { edits: string[] }).edits,
      errors: window.skeg!.errors,
    }));
    expect(built.errors).toEqual([]);
    expect(built.doc.skeleton.joints.map((j) => j.name)).toEqual(['hip', 'chest', 'joint1.L', 'joint1.R', 'joint2.L', 'joint2.R', 'joint3', 'joint4.L', 'joint4.R', 'joint5.R', 'joint5.L']);
    expect(built.doc.skeleton.bones).toContainEqual(['joint4.L', 'joint5.L']);
    expect(built.doc.gait).toMatchObject({ leftFoot: 'joint2.L', rightFoot: 'joint2.R', head: 'joint3' });
    // A capsule along every bone (10), from the one-bone start's default.
    expect(await capsules()).toHaveLength(built.doc.skeleton.bones.length);
    // One edit per change: 5 drags out, the feet, one wheel turn, one knob drag, one move (the click selects only).
    expect(built.edits).toEqual(['template one bone', 'grow a bone', 'grow a bone', 'grow a bone', 'grow a bone', 'grow a bone', 'mark the feet', 'ball radius', 'ball radius', 'move a joint']);
    // Mirrored: each .R joint is its .L twin with x negated.
    for (const n of ['joint1', 'joint2', 'joint4', 'joint5']) {
      const [l, r] = [await joint(page, `${n}.L`), await joint(page, `${n}.R`)];
      expect(r[0]).toBeCloseTo(-l[0], 6);
      expect(r.slice(1)).toEqual(l.slice(1));
      expect(l[0]).toBeGreaterThan(0.05);
    }
    const foot = await joint(page, 'joint2.L');
    expect(foot[0]).toBeCloseTo(0.11, 1);
    expect(foot[1]).toBeCloseTo(0.04, 1);
    const head = await joint(page, 'joint3');
    expect(head[0]).toBe(0);
    expect(head[1]).toBeCloseTo(1.04, 1);
    const headBall = built.doc.body.sources.find((s) => s.kind === 'ball' && s.bone?.includes('joint3') && s.center?.[1] === head[1])!;
    expect(headBall.radius).toBe(sized);

    // The help lists the builder's keys from the key table.
    await page.keyboard.press('KeyH');
    const help = await page.locator('.skeg-help').innerText();
    expect(help).toMatch(/delete the selected joint/);
    expect(help).toMatch(/mark the selected joint and its twin as the feet/);
    expect(help).toMatch(/drag out from a ball/);
    await page.screenshot({ path: join(OUTPUT_DIR, 'builder-help.png') });
    await page.keyboard.press('KeyH');

    // M: build → walk. Six presses of Space, six steps, the feet on their rails.
    await page.keyboard.press('KeyM');
    expect(await page.evaluate(() => window.skeg!.viewer.settings.mode)).toBe('walk');
    const start = await page.evaluate(() => window.skeg!.viewer.character!.state()!);
    for (let n = 1; n <= 6; n++) {
      await page.keyboard.press('Space');
      await page.waitForFunction((k) => {
        const s = window.skeg!.viewer.character!.state()!;
        return s.steps >= k && s.phase === 'standing';
      }, n, { timeout: 60_000 });
    }
    const walked = await page.evaluate(() => ({ s: window.skeg!.viewer.character!.state()!, stride: window.skeg!.viewer.character!.gait!.stride }));
    await page.screenshot({ path: join(OUTPUT_DIR, 'builder-walked.png') });
    expect(walked.s.steps).toBe(6);
    expect(walked.s.maxRailError).toBeLessThan(1e-4);
    expect(walked.s.head[2] - start.head[2]).toBeCloseTo((6 * walked.stride) / 2, 3);

    // M: walk → interactive. Dragging a hand poses the built character.
    await page.keyboard.press('KeyM');
    expect(await page.evaluate(() => window.skeg!.viewer.settings.mode)).toBe('interactive');
    await page.keyboard.press('Digit1');
    await waitFrames(page, 2);
    const handBefore = await page.evaluate(() => Array.from(window.skeg!.viewer.character!.rig.positions().slice(3 * 10, 3 * 10 + 3)));
    const [ax, ay] = await jointOnPage(page, 'joint5.L');
    await page.mouse.move(ax, ay);
    await page.mouse.down();
    for (let k = 1; k <= 10; k++) await page.mouse.move(ax + 6 * k, ay - 9 * k);
    await waitFrames(page, 10);
    await page.mouse.up();
    await page.screenshot({ path: join(OUTPUT_DIR, 'builder-posed.png') });
    const handAfter = await page.evaluate(() => Array.from(window.skeg!.viewer.character!.rig.positions().slice(3 * 10, 3 * 10 + 3)));
    expect(Math.hypot(handAfter[0]! - handBefore[0]!, handAfter[1]! - handBefore[1]!)).toBeGreaterThan(0.05);
    expect(handAfter[1]).toBeGreaterThan(handBefore[1]!);
    await page.close();
  }, 300_000);

  it('drags land where they are aimed: on the axis plane the view faces, and on the middle within 10 px', async () => {
    const page = await app.open('?mode=build', 960, 640);
    await page.evaluate(() => window.skeg!.viewer.build.useTemplate('one bone'));
    const names = () => page.evaluate(() => window.skeg!.viewer.character!.document.skeleton.joints.map((j) => j.name));
    /** Presses on `from`'s joint and moves by (dx, dy) CSS px in 6 moves; returns where the mouse let go. */
    const pull = async (from: string, dx: number, dy: number): Promise<[number, number]> => {
      const [sx, sy] = await jointOnPage(page, from);
      await page.mouse.move(sx, sy);
      await page.mouse.down();
      for (let k = 1; k <= 6; k++) await page.mouse.move(sx + (dx * k) / 6, sy + (dy * k) / 6);
      await waitFrames(page, 2);
      await page.mouse.up();
      await waitFrames(page, 2);
      return [sx + dx, sy + dy];
    };

    // The side view (2), which looks 11° down: the head grown straight up from the chest stays on
    // the middle plane, one joint (before: the camera-facing plane tilted it off the middle, a
    // mirrored pair at x = ±3.9–5.9 cm), and lands under the mouse.
    await page.keyboard.press('Digit2');
    await waitFrames(page, 3);
    const up = await pull('chest', 0, -120);
    expect(await names()).toEqual(['hip', 'chest', 'joint1']);
    const head = await joint(page, 'joint1');
    const [hx, hy] = await screenOf(page, head);
    console.log(`side view, straight up 120 px: joint1 at (${head.map((v) => v.toFixed(4)).join(', ')}) m, ${Math.hypot(hx - up[0], hy - up[1]).toFixed(2)} px from the mouse`);
    expect(head[0]).toBe(0);
    expect(Math.hypot(hx - up[0], hy - up[1])).toBeLessThan(1.5);
    // A foot aimed low and forward from the hip in the side view: on the hip's x = 0 plane, under the mouse.
    const low = await pull('hip', 60, 80);
    const foot = await joint(page, 'joint2');
    const [fx, fy] = await screenOf(page, foot);
    expect(foot[0]).toBe(0);
    expect(Math.hypot(fx - low[0], fy - low[1])).toBeLessThan(1.5);
    await page.screenshot({ path: join(OUTPUT_DIR, 'builder-side-view.png') });

    // The front view (1): 6 px off the middle lands on it (one joint); 40 px off makes a mirrored pair.
    await page.keyboard.press('Digit1');
    await waitFrames(page, 3);
    await pull('chest', 6, -70);
    expect(await names()).toEqual(['hip', 'chest', 'joint1', 'joint2', 'joint3']);
    expect((await joint(page, 'joint3'))[0]).toBe(0);
    const aim = await pull('chest', 40, -40);
    expect(await names()).toEqual(['hip', 'chest', 'joint1', 'joint2', 'joint3', 'joint4.L', 'joint4.R']);
    const arm = await joint(page, 'joint4.L');
    const [ax, ay] = await screenOf(page, arm);
    // On the chest's z plane, under the mouse; its twin mirrored.
    expect(arm[2]).toBeCloseTo((await joint(page, 'chest'))[2], 9);
    expect(Math.hypot(ax - aim[0], ay - aim[1])).toBeLessThan(1.5);
    expect((await joint(page, 'joint4.R'))[0]).toBeCloseTo(-arm[0], 9);
    expect(app.browser.errors).toEqual([]);
  });

  it('refuses an edit with a message and leaves the character as it was', async () => {
    const page = await app.open('?mode=build', 960, 640);
    const result = await page.evaluate(() => {
      const v = window.skeg!.viewer;
      v.build.useTemplate('one bone');
      const before = JSON.stringify(v.character!.document);
      v.build.select('hip');
      v.build.deleteSelected(); // the root
      const afterDelete = v.status;
      const grown = v.build.grow('chest', [0, 0.76, 0]); // 10 mm: too short
      return { same: JSON.stringify(v.character!.document) === before, afterDelete, afterGrow: v.status, grown };
    });
    expect(result.same).toBe(true);
    expect(result.afterDelete).toBe("'hip' is the root: it cannot be deleted (delete its children, or start from a template)");
    expect(result.afterGrow).toBe("bone 'chest'–'joint1' would be 10 mm long; bones need at least 30 mm");
    expect(result.grown).toEqual([]);
    await page.close();
  });

  it('edits a 20-joint character interactively (ms per edit printed)', async () => {
    const page = await app.open('?mode=build', 960, 640);
    const ms = await page.evaluate(() => {
      const b = window.skeg!.viewer.build;
      b.useTemplate('biped'); // 12 joints
      b.grow('hand1.L', [0.34, 0.3, 0.08]);
      b.grow('head1', [0.1, 1.12, 0]);
      b.grow('joint2.L', [0.16, 1.2, 0]);
      b.grow('hip', [0, 0.45, -0.2]);
      b.grow('joint4', [0, 0.4, -0.35]);
      const joints = window.skeg!.viewer.character!.rig.jointCount;
      const times: number[] = [];
      for (let i = 0; i < 10; i++) {
        b.select('head1');
        b.setRadius(0.28 + 0.01 * i);
        times.push(b.lastEditMs);
      }
      return { joints, times };
    });
    expect(ms.joints).toBe(20);
    const sorted = [...ms.times].sort((a, c) => a - c);
    console.log(`builder: ${ms.joints} joints, ms per edit (model + rebuild + mesh + one frame, SwiftShader): median ${sorted[5]!.toFixed(1)}, min ${sorted[0]!.toFixed(1)}, max ${sorted[9]!.toFixed(1)}`);
    await page.screenshot({ path: join(OUTPUT_DIR, 'builder-20-joints.png') });
    await page.evaluate(() => {
      const b = window.skeg!.viewer.build;
      b.useTemplate('quadruped');
      b.select('paw1.L');
    });
    await waitFrames(page, 2);
    await page.screenshot({ path: join(OUTPUT_DIR, 'builder-quadruped.png') });
    await page.close();
  });
});
