// The app's File menu item "export animated .glb (compact)" in real headless Chromium: the
// walking penguin downloads as a quantised .glb that glTF-Validator passes and three.js reads
// back (int16 positions, one skinned mesh, the walk clip), smaller than the float export.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Download, Page } from 'playwright-core';
import type { SkinnedMesh } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { describe, expect, it } from 'vitest';
import { validateGltf } from '../support/gltf-check.js';
import { OUTPUT_DIR } from '../support/browser.js';
import { useApp, waitFrames } from '../support/app-page.js';

const app = useApp('/compact/', [720, 900]);

/** The file a click on the panel's button `label` downloads. */
async function clickDownload(page: Page, label: string): Promise<{ name: string; bytes: Buffer }> {
  const click = page.evaluate((text) => [...document.querySelectorAll<HTMLButtonElement>('.lil-gui button')].find((b) => b.textContent === text)!.click(), label);
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 60_000 }), click]) as [Download, unknown];
  return { name: download.suggestedFilename(), bytes: readFileSync((await download.path())!) };
}

describe('compact animated export from the File menu', () => {
  it('downloads a quantised walk that validates and three.js reads, under half the float file', async () => {
    const page = await app.open('?mode=walk');
    // The File folder open, to see the item.
    await page.evaluate(() => [...document.querySelectorAll<HTMLElement>('.lil-gui .lil-title')].find((t) => t.textContent === 'File')!.click());
    // lil-gui's opening transition over: the folder open (no lil-closed) and its lil-transition
    // class gone (removed on the children's transitionend), the item on screen and not covered.
    await page.waitForFunction(() => {
      const folder = [...document.querySelectorAll<HTMLElement>('.lil-gui .lil-title')].find((t) => t.textContent === 'File')!.parentElement!;
      return !folder.classList.contains('lil-closed') && !folder.classList.contains('lil-transition');
    });
    const item = await page.evaluate(() => {
      const b = [...document.querySelectorAll<HTMLButtonElement>('.lil-gui button')].find((b) => b.textContent === 'export animated .glb (compact)')!;
      const r = b.getBoundingClientRect();
      const hit = document.elementFromPoint(r.x + r.width / 2, r.y + r.height / 2);
      return { bottom: r.bottom, hit: hit === b || b.contains(hit) };
    });
    expect(item.hit).toBe(true);
    expect(item.bottom).toBeLessThanOrEqual(900);
    await page.screenshot({ path: join(OUTPUT_DIR, 'compact-export-menu.png') });
    const compact = await clickDownload(page, 'export animated .glb (compact)');
    expect(compact.name).toMatch(/^skeg-penguin-animated-compact-\d{4}-\d{2}-\d{2}-\d{6}\.glb$/);
    expect(await page.locator('#status').textContent()).toMatch(/saved skeg-penguin-animated-compact-.*: penguin: a walk of 8 steps, \d+ frames, a skinned body of \d+ vertices, compact$/);
    const float = await clickDownload(page, 'export animated .glb (G)');
    expect((await validateGltf(new Uint8Array(compact.bytes))).messages).toEqual([]);
    (globalThis as { self?: unknown }).self ??= globalThis;
    const gltf = await new GLTFLoader().parseAsync(compact.bytes.buffer.slice(compact.bytes.byteOffset, compact.bytes.byteOffset + compact.bytes.byteLength) as ArrayBuffer, '');
    const meshes: SkinnedMesh[] = [];
    gltf.scene.traverse((o) => { if ((o as SkinnedMesh).isSkinnedMesh) meshes.push(o as SkinnedMesh); });
    expect(meshes).toHaveLength(1);
    const position = meshes[0]!.geometry.getAttribute('position');
    expect([position.array.constructor.name, position.normalized]).toEqual(['Int16Array', true]);
    expect(gltf.animations.map((a) => a.name)).toEqual(['walk 8 steps']);
    console.log(`compact ${compact.bytes.length} bytes, float ${float.bytes.length} bytes (${(compact.bytes.length / float.bytes.length).toFixed(3)})`);
    // Measured: 0.455 (the same walk, as in the command line's test).
    expect(compact.bytes.length / float.bytes.length).toBeLessThan(0.5);
    // Back into the app as a rigged glTF: three.js draws the quantised skin.
    await page.setInputFiles('#import-file', { name: 'penguin-compact.glb', mimeType: 'model/gltf-binary', buffer: compact.bytes });
    await page.waitForFunction(() => window.skeg!.viewer.importedGltf !== null, null, { timeout: 30_000 });
    expect(await page.evaluate(() => window.skeg!.viewer.clips)).toEqual(['walk 8 steps']);
    // Its walk clip played by the app's mixer: the quantised body mid-stride.
    await page.evaluate(() => window.skeg!.viewer.playClip('walk 8 steps'));
    await waitFrames(page, 30);
    await page.screenshot({ path: join(OUTPUT_DIR, 'compact-export-reimported.png') });
    // What the screenshot shows: the file's one skinned mesh, its positions int16 in the page too,
    // drawn (the pixels that change when it is hidden: the body and its shadow), and moving (the
    // clip plays on: its skeleton's bones move from one frame to the next).
    const shown = await page.evaluate(() => {
      const v = window.skeg!.viewer;
      const skinned: { type: string; normalized: boolean; visible: boolean }[] = [];
      v.importedGltf!.object.traverse((o) => {
        const m = o as unknown as { isSkinnedMesh?: boolean; visible: boolean; geometry: { getAttribute(n: string): { array: ArrayLike<number>; normalized: boolean } } };
        if (m.isSkinnedMesh) skinned.push({ type: m.geometry.getAttribute('position').array.constructor.name, normalized: m.geometry.getAttribute('position').normalized, visible: m.visible });
      });
      return { skinned, clip: v.clip };
    });
    expect(shown.skinned).toEqual([{ type: 'Int16Array', normalized: true, visible: true }]);
    expect(shown.clip).toMatchObject({ name: 'walk 8 steps', paused: false });
    const bones = () => page.evaluate(() => {
      let mesh: { skeleton: { bones: { matrixWorld: { elements: number[] } }[] } } | undefined;
      window.skeg!.viewer.importedGltf!.object.traverse((o) => { if ((o as { isSkinnedMesh?: boolean }).isSkinnedMesh) mesh = o as never; });
      return mesh!.skeleton.bones.map((b) => b.matrixWorld.elements.slice(12, 15));
    });
    const b0 = await bones();
    await waitFrames(page, 3);
    const b1 = await bones();
    const moved = Math.max(...b0.map((p, i) => Math.hypot(p[0]! - b1[i]![0]!, p[1]! - b1[i]![1]!, p[2]! - b1[i]![2]!)));
    const canvasPixels = (key: string) => page.evaluate((key) => {
      const c = window.skeg!.viewer.canvas;
      const off = new OffscreenCanvas(c.width, c.height);
      const ctx = off.getContext('2d')!;
      ctx.drawImage(c, 0, 0);
      (window as unknown as Record<string, Uint8ClampedArray>)[key] = ctx.getImageData(0, 0, c.width, c.height).data;
    }, key);
    await page.evaluate(() => window.skeg!.viewer.playClip('walk 8 steps', true)); // hold the frame
    await waitFrames(page, 2);
    await canvasPixels('shownPixels');
    await page.evaluate(() => window.skeg!.viewer.applySettings({ showBody: false }));
    await waitFrames(page, 2);
    await canvasPixels('hiddenPixels');
    await page.evaluate(() => window.skeg!.viewer.applySettings({ showBody: true }));
    const body = await page.evaluate(() => {
      const { shownPixels: a, hiddenPixels: b } = window as unknown as Record<string, Uint8ClampedArray>;
      let n = 0;
      for (let i = 0; i < a.length; i += 4) if (Math.abs(a[i]! - b[i]!) + Math.abs(a[i + 1]! - b[i + 1]!) + Math.abs(a[i + 2]! - b[i + 2]!) > 40) n++;
      return n / (a.length / 4);
    });
    console.log(`reimported: the body covers ${(100 * body).toFixed(1)} % of the canvas; its bones moved up to ${(moved * 1000).toFixed(1)} mm in 3 frames`);
    // Measured: 6.1–7.0 % of the canvas (framed in the 447 of its 720 px the open panel leaves;
    // 14.7–19.4 % when the whole width was the view's); 41–240 mm in 3 frames (the clip runs on
    // the frames' clock).
    expect(body).toBeGreaterThan(0.03);
    expect(moved).toBeGreaterThan(0.005);
    expect(app.browser.errors).toEqual([]);
  });
});
