// Rigged glTF files made by others brought into the app (dist/) in real headless Chromium: the
// picker reads RobotExpressive.glb and Fox.glb, their own skinned meshes are drawn, dragging a
// hand moves the file's joint nodes onto Skeg's solved joints, the robot walks on Space, and a
// file without a skin is refused with a message naming it while the scene stays.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { OUTPUT_DIR } from '../support/browser.js';
import { useApp, waitFrames as frames } from '../support/app-page.js';

const app = useApp('/gltf/', [720, 480]);
const asset = (name: string) => readFileSync(new URL(`../../../shared/assets/${name}`, import.meta.url));

async function importGlb(page: Page, name: string, buffer: Buffer): Promise<void> {
  await page.setInputFiles('#import-file', { name, mimeType: 'model/gltf-binary', buffer });
}

/** Largest distance (display metres) between each Skeg joint and its first node in the file. */
function nodeError(page: Page): Promise<number> {
  return page.evaluate(() => {
    const v = window.skeg!.viewer;
    const imported = v.importedGltf!;
    const p = v.character!.rig.positions();
    let worst = 0;
    imported.rig.joints.forEach((j, k) => {
      const w = j.nodes[0]!.getWorldPosition(j.nodes[0]!.position.clone());
      worst = Math.max(worst, Math.hypot(w.x - p[3 * k]!, w.y - p[3 * k + 1]!, w.z - p[3 * k + 2]!));
    });
    return worst;
  });
}

describe('rigged glTF import', () => {
  it('RobotExpressive.glb by the picker: drawn with its own meshes, a dragged palm carries the file\'s nodes, then it walks', async () => {
    const page = await app.open('?mode=interactive');
    await importGlb(page, 'RobotExpressive.glb', asset('RobotExpressive.glb'));
    await page.waitForFunction(() => window.skeg!.viewer.importedGltf !== null, null, { timeout: 30_000 });
    await frames(page, 3);
    const info = await page.evaluate(() => {
      const v = window.skeg!.viewer;
      return { name: v.character!.name, joints: v.character!.rig.jointCount, root: v.character!.rig.root, status: v.status, scale: v.importedGltf!.displayScale, meshes: (() => { let n = 0; v.importedGltf!.object.traverse((o) => { if ((o as { isMesh?: boolean }).isMesh) n++; }); return n; })() };
    });
    // With a walk, the support foot is the root (as for the penguin).
    expect(info).toMatchObject({ name: 'RobotExpressive', joints: 52, root: 'Foot.L' });
    expect(info.meshes).toBeGreaterThanOrEqual(14);
    expect(info.status).toContain('walks on Space (feet Foot.L / Foot.R, head Head)');
    expect(await nodeError(page)).toBeLessThan(1e-4);
    await page.screenshot({ path: join(OUTPUT_DIR, 'gltf-robot.png') });

    // Drag the left palm up and out by the mouse: Skeg solves, the file's nodes follow.
    const before = await page.evaluate(() => window.skeg!.viewer.character!.rig.jointPosition('Palm2.L'));
    const box = (await page.locator('canvas').boundingBox())!;
    const [x, y] = await page.evaluate(() => window.skeg!.viewer.jointScreenPosition('Palm2.L'));
    await page.mouse.move(box.x + x, box.y + y);
    await frames(page, 1);
    await page.mouse.down();
    for (let k = 1; k <= 8; k++) {
      await page.mouse.move(box.x + x + 5 * k, box.y + y - 8 * k);
      await frames(page, 1);
    }
    await frames(page, 10);
    await page.screenshot({ path: join(OUTPUT_DIR, 'gltf-robot-drag.png') });
    await page.mouse.up();
    const after = await page.evaluate(() => window.skeg!.viewer.character!.rig.jointPosition('Palm2.L'));
    expect(Math.hypot(after[0] - before[0], after[1] - before[1], after[2] - before[2])).toBeGreaterThan(0.05);
    expect(await nodeError(page)).toBeLessThan(1e-4);

    // Walk mode: Space takes steps with the mapped feet, the nodes still on Skeg's joints.
    await page.evaluate(() => window.skeg!.viewer.applySettings({ mode: 'walk' }));
    await page.locator('canvas').focus();
    for (let k = 0; k < 2; k++) {
      await page.keyboard.press('Space');
      await page.waitForFunction((n) => window.skeg!.viewer.character!.state()!.steps >= n && window.skeg!.viewer.character!.state()!.phase === 'standing', k + 1, { timeout: 30_000 });
    }
    expect(await page.evaluate(() => window.skeg!.viewer.importedGltf !== null)).toBe(true);
    expect(await nodeError(page)).toBeLessThan(1e-4);
    await page.screenshot({ path: join(OUTPUT_DIR, 'gltf-robot-walked.png') });
    expect(app.browser.errors).toEqual([]);
  });

  it('Fox.glb (a quadruped modelled ~60 units tall) is shown fitted to the stage; a glTF without a skin is refused', async () => {
    const page = await app.open('?mode=interactive');
    await importGlb(page, 'Fox.glb', asset('Fox.glb'));
    await page.waitForFunction(() => window.skeg!.viewer.importedGltf !== null, null, { timeout: 30_000 });
    await frames(page, 3);
    const fox = await page.evaluate(() => ({ name: window.skeg!.viewer.character!.name, scale: window.skeg!.viewer.importedGltf!.displayScale, joints: window.skeg!.viewer.character!.rig.jointCount }));
    expect(fox).toMatchObject({ name: 'Fox', joints: 23 });
    expect(fox.scale).toBeLessThan(0.05);
    expect(await nodeError(page)).toBeLessThan(1e-4);
    await page.screenshot({ path: join(OUTPUT_DIR, 'gltf-fox.png') });

    // A .gltf of one triangle and no skin: refused, the fox stays.
    const triangle = { asset: { version: '2.0' }, scenes: [{ nodes: [0] }], nodes: [{ mesh: 0 }], meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }], accessors: [{ bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 0] }], bufferViews: [{ buffer: 0, byteLength: 36 }], buffers: [{ byteLength: 36, uri: `data:application/octet-stream;base64,${Buffer.from(new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]).buffer).toString('base64')}` }] };
    const errorsBefore = await page.evaluate(() => window.skeg!.io.errors.length);
    await page.setInputFiles('#import-file', { name: 'triangle.gltf', mimeType: 'model/gltf+json', buffer: Buffer.from(JSON.stringify(triangle)) });
    await page.waitForFunction((k) => window.skeg!.io.errors.length > k, errorsBefore, { timeout: 30_000 });
    expect(await page.locator('#error').textContent()).toContain('triangle.gltf: it has no skinned mesh (no glTF skin): there is no skeleton to pose');
    expect(await page.evaluate(() => window.skeg!.viewer.character!.name)).toBe('Fox');
  });
});
