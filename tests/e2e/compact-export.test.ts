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
    await page.waitForFunction(() => [...document.querySelectorAll<HTMLButtonElement>('.lil-gui button')].find((b) => b.textContent === 'export animated .glb (compact)')!.getBoundingClientRect().height > 10);
    await page.waitForTimeout(400); // lil-gui's opening transition, for the screenshot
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
    // Back into the app as a rigged glTF: three.js draws the quantised skin (seen in the screenshot).
    await page.setInputFiles('#import-file', { name: 'penguin-compact.glb', mimeType: 'model/gltf-binary', buffer: compact.bytes });
    await page.waitForFunction(() => window.skeg!.viewer.importedGltf !== null, null, { timeout: 30_000 });
    expect(await page.evaluate(() => window.skeg!.viewer.clips)).toEqual(['walk 8 steps']);
    // Its walk clip played by the app's mixer: the quantised body mid-stride.
    await page.evaluate(() => window.skeg!.viewer.playClip('walk 8 steps'));
    await waitFrames(page, 30);
    await page.screenshot({ path: join(OUTPUT_DIR, 'compact-export-reimported.png') });
    expect(app.browser.errors).toEqual([]);
  });
});
