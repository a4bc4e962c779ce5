// The default camera frames what is drawn, not only the joints: every vertex of the character's
// mesh (the metaball body, or an imported file's skinned meshes) projects inside the view after
// a character is loaded, at the app's default size and on a phone. Before, the framing was
// made from the joints alone, and a mesh reaching past them could leave the view. The fixed
// views (keys 1, 2, 3) keep the framing's distance: before, they stood 2.6 m off whatever the
// character, and RobotExpressive on a phone reached 1.12 of the view's half-width in the front
// view (now 0.48).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { OUTPUT_DIR } from '../support/browser.js';
import { useApp, waitFrames as frames } from '../support/app-page.js';

const app = useApp('/framing/', [720, 480]);

/** The largest |x| and |y| in normalised device coordinates over every vertex drawn. */
function extentInView(page: Page) {
  return page.evaluate(() => {
    const viewer = window.skeg!.viewer as unknown as { stage: { camera: any }; look: { object: any } };
    const camera = viewer.stage.camera;
    const V = camera.position.constructor as new () => any;
    const v = new V();
    let x = 0;
    let y = 0;
    let right = -Infinity;
    let vertices = 0;
    viewer.look.object.updateMatrixWorld(true);
    viewer.look.object.traverse((o: any) => {
      if (!o.isMesh || !o.visible) return;
      const position = o.geometry.getAttribute('position');
      const count = Math.min(position.count, o.geometry.drawRange.count === Infinity ? position.count : o.geometry.drawRange.count);
      const indexed = o.geometry.index;
      // Only vertices the index uses (the metaball buffers keep spare room).
      const used = new Set<number>();
      if (indexed) for (let i = 0; i < Math.min(indexed.count, o.geometry.drawRange.count); i++) used.add(indexed.getX(i));
      else for (let i = 0; i < count; i++) used.add(i);
      for (const i of used) {
        if (o.isSkinnedMesh) o.getVertexPosition(i, v);
        else v.fromBufferAttribute(position, i);
        v.applyMatrix4(o.matrixWorld).project(camera);
        x = Math.max(x, Math.abs(v.x));
        right = Math.max(right, v.x);
        y = Math.max(y, Math.abs(v.y));
        vertices++;
      }
    });
    return { x, y, right, vertices };
  });
}

/**
 * One bone 0.25 m long and a head ball 0.45 m across whose middle is 0.6 m above the top joint:
 * its mesh reaches 0.9 m past the joints, which alone would frame the bone and cut the head off.
 */
const BIG_HEAD = {
  name: 'a big head',
  skeleton: {
    name: 'a big head',
    root: 'hip',
    joints: [{ name: 'hip', position: [0, 0.5, 0] }, { name: 'chest', position: [0, 0.75, 0] }],
    bones: [['hip', 'chest']],
  },
  body: {
    iso: 0.5,
    cellSize: 0.025,
    groups: [{ name: 'body', color: '#7fb0e8' }],
    sources: [
      { kind: 'ball', bone: ['hip', 'chest'], center: [0, 0.5, 0], radius: 0.3, group: 'body' },
      { kind: 'ball', bone: ['hip', 'chest'], center: [0, 1.35, 0], radius: 0.45, group: 'body' },
    ],
  },
};

async function importFile(page: Page, name: string): Promise<void> {
  const bytes = readFileSync(new URL(`../assets/${name}`, import.meta.url));
  await page.setInputFiles('#import-file', { name, mimeType: 'model/gltf-binary', buffer: bytes });
  await page.waitForFunction((n) => window.skeg!.viewer.character?.name === n, name.replace('.glb', ''), { timeout: 60_000 });
  await frames(page, 3);
}

describe('the default camera frames the mesh', () => {
  it.each([
    ['penguin', 720, 480],
    ['RobotExpressive.glb', 720, 480],
    ['Fox.glb', 720, 480],
    ['RobotExpressive.glb', 390, 844],
    ['a big head', 720, 480],
  ])('%s at %d×%d: every vertex drawn is inside the view', async (name, w, h) => {
    const page = await app.open('?mode=interactive', w, h);
    if (name.endsWith('.glb')) await importFile(page, name);
    if (name === 'a big head') await page.evaluate((doc) => window.skeg!.viewer.setCharacter(doc), JSON.stringify(BIG_HEAD));
    await frames(page, 3);
    const seen = await extentInView(page);
    await page.screenshot({ path: join(OUTPUT_DIR, `framing-${name.replace('.glb', '')}-${w}x${h}.png`) });
    console.log(`${name} at ${w}×${h}: ${seen.vertices} vertices, widest |x| ${seen.x.toFixed(3)}, |y| ${seen.y.toFixed(3)} (NDC)`);
    expect(seen.vertices).toBeGreaterThan(1000);
    // The sphere round the mesh's box fits the view with 10 % to spare: within 1 / 1.1 of the
    // edges (measured 0.15–0.74; before, the big head reached 1.36 and the robot on a phone 0.97).
    expect(seen.x).toBeLessThan(0.92);
    expect(seen.y).toBeLessThan(0.92);
    expect(app.browser.errors).toEqual([]);
  });

  it.each([['Fox.glb'], ['penguin']])('%s at 720×480, side on (2) and in the default view: drawn clear of the open panel', async (name) => {
    const page = await app.open('?mode=interactive', 720, 480);
    if (name.endsWith('.glb')) await importFile(page, name);
    const panel = (await page.locator('.lil-gui.lil-root').boundingBox())!;
    const right = async () => {
      await frames(page, 3);
      const seen = await extentInView(page);
      return ((seen.right + 1) / 2) * 720; // the rightmost vertex, canvas pixels
    };
    const front = await right();
    await page.keyboard.press('Digit2');
    const side = await right();
    await page.screenshot({ path: join(OUTPUT_DIR, `framing-side-${name.replace('.glb', '')}-panel.png`) });
    console.log(`${name} at 720×480: rightmost vertex at ${front.toFixed(0)} px (default view), ${side.toFixed(0)} px (side on); the panel starts at ${panel.x.toFixed(0)} px`);
    expect(front).toBeLessThan(panel.x);
    expect(side).toBeLessThan(panel.x);
    expect(app.browser.errors).toEqual([]);
  });

  it.each([
    ['RobotExpressive.glb', 390, 844],
    ['a big head', 720, 480],
  ])('%s at %d×%d: the fixed views (1 front, 2 side, 3 above) keep every vertex in view', async (name, w, h) => {
    const page = await app.open('?mode=interactive', w, h);
    if (name.endsWith('.glb')) await importFile(page, name);
    else {
      await page.evaluate((doc) => window.skeg!.viewer.setCharacter(doc), JSON.stringify(BIG_HEAD));
      await frames(page, 3);
    }
    const widest: string[] = [];
    for (const key of ['Digit1', 'Digit2', 'Digit3']) {
      await page.keyboard.press(key);
      await frames(page, 3);
      const seen = await extentInView(page);
      widest.push(`${key.slice(-1)}: ${Math.max(seen.x, seen.y).toFixed(3)}`);
      await page.screenshot({ path: join(OUTPUT_DIR, `framing-view${key.slice(-1)}-${name.replace('.glb', '')}-${w}x${h}.png`) });
      expect(Math.max(seen.x, seen.y), key).toBeLessThan(0.98);
    }
    console.log(`${name} at ${w}×${h}, widest |NDC| in the fixed views: ${widest.join(', ')}`);
    expect(app.browser.errors).toEqual([]);
  });
});
