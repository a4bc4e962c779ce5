// Record, export, import and keyframes in the app (dist/) in real headless Chromium: a second
// of recording is a WebM file, the exported .glb parses back with three.js GLTFLoader with the
// same triangle count, an exported skeleton re-imports to the same joint positions, every file
// of the bad corpus (tests/fixtures/bad/ + 10⁶ joints) gives a message naming the file and
// the fault and leaves the scene as it was, and keyframe playback reaches each saved pose.
import { readFileSync, readdirSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { join } from 'node:path';
import type { Download, Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { GLTFLoader, type GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type { BufferGeometry, Mesh } from 'three';
import { OUTPUT_DIR } from '../support/browser.js';
import { useApp, waitFrames as frames } from '../support/app-page.js';
import { validateGltf } from '../support/gltf-check.js';

const BAD = fileURLToPath(new URL('../fixtures/bad', import.meta.url));
const STAMP = '\\d{4}-\\d{2}-\\d{2}-\\d{6}';
const app = useApp('/io/', [560, 380]);
const open = app.open;

async function downloaded(page: Page, action: () => Promise<unknown>): Promise<{ name: string; bytes: Buffer }> {
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 30_000 }), action()]) as [Download, unknown];
  return { name: download.suggestedFilename(), bytes: readFileSync((await download.path())!) };
}

/** The scene's observable state: character name, joint positions, triangles. */
function scene(page: Page) {
  return page.evaluate(() => {
    const c = window.skeg!.viewer.character!;
    return { name: c.name, positions: Array.from(c.rig.positions()), triangles: c.body.triangleCount, root: c.rig.root };
  });
}

/** Poses the rig by IK (goals solved to convergence, then removed). */
function pose(page: Page, goals: Record<string, [number, number, number]>) {
  return page.evaluate((g) => {
    const rig = window.skeg!.viewer.character!.rig;
    for (const [name, target] of Object.entries(g)) rig.setGoal(name, target);
    const r = rig.solve({ maxSteps: 200, tolerance: 1e-5 });
    rig.clearGoals();
    return r;
  }, goals);
}

/** Drops a file on the canvas (a synthetic drop event carrying a DataTransfer, as a browser sends). */
function drop(page: Page, name: string, text: string) {
  return page.evaluate(({ name, text }) => {
    const dt = new DataTransfer();
    dt.items.add(new File([text], name, { type: 'application/json' }));
    window.skeg!.viewer.canvas.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, { name, text });
}

const maxDiff = (a: number[], b: number[]) => a.reduce((m, x, i) => Math.max(m, Math.abs(x - b[i]!)), 0);

describe('record, export, import', () => {
  it('records a second of the canvas to a WebM file with a visible indicator', async () => {
    const page = await open();
    // No skip: a browser without MediaRecorder fails here.
    expect(await page.evaluate(() => typeof MediaRecorder)).toBe('function');
    await page.keyboard.press('KeyV');
    expect(await page.locator('#recording').isVisible()).toBe(true);
    await page.keyboard.press('Space');
    await page.waitForFunction(() => window.skeg!.io.recorder.elapsed >= 1, null, { timeout: 30_000 });
    await frames(page, 3);
    expect(await page.locator('#recording-time').textContent()).toMatch(/^0:0[1-9]\.\d$/);
    await page.screenshot({ path: join(OUTPUT_DIR, 'io-recording.png') });
    const file = await downloaded(page, () => page.keyboard.press('KeyV'));
    expect(file.name).toMatch(new RegExp(`^skeg-penguin-${STAMP}\\.webm$`));
    const blob = await page.evaluate(() => ({ size: window.skeg!.io.lastRecording!.size, type: window.skeg!.io.lastRecording!.type, elapsed: window.skeg!.io.recorder.elapsed }));
    console.log(`recording: ${blob.elapsed.toFixed(2)} s, ${blob.size} bytes, ${blob.type}`);
    expect(blob.type).toMatch(/^video\/webm/);
    expect(blob.size).toBeGreaterThan(1000);
    // The video plays back in the page at the canvas's size, and a second in its frame shows the
    // penguin (its orange feet and beak; the first frame decoded had none).
    const video = await page.evaluate(async () => {
      const v = document.createElement('video');
      v.muted = true;
      v.src = URL.createObjectURL(window.skeg!.io.lastRecording!);
      await new Promise((resolve, reject) => { v.onloadeddata = resolve; v.onerror = () => reject(new Error('the recording does not decode')); });
      await v.play();
      // A second in, or its last frame if it ends sooner (a slow machine records fewer frames);
      // a playback that stalls fails with a message after 30 s instead of the test's timeout.
      const start = performance.now();
      await new Promise<void>((resolve, reject) => {
        const check = () => {
          if (v.currentTime >= 1 || v.ended) resolve();
          else if (performance.now() - start > 30_000) reject(new Error(`the recording stalled at ${v.currentTime} s of playback`));
          else requestAnimationFrame(check);
        };
        check();
      });
      v.pause();
      const c = new OffscreenCanvas(v.videoWidth, v.videoHeight);
      const ctx = c.getContext('2d')!;
      ctx.drawImage(v, 0, 0);
      const d = ctx.getImageData(0, 0, c.width, c.height).data;
      let orange = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i]! > 170 && d[i + 1]! > 70 && d[i + 1]! < 170 && d[i + 2]! < 90) orange++;
      const canvas = window.skeg!.viewer.canvas;
      return { size: [v.videoWidth, v.videoHeight], canvas: [canvas.width, canvas.height], orange };
    });
    console.log(`recording played back: ${video.size.join('×')}, ${video.orange} orange pixels a second in`);
    expect(video.size).toEqual(video.canvas);
    expect(video.orange).toBeGreaterThan(300); // measured 614 (the live canvas at this size: ~550)
    expect(file.bytes.length).toBe(blob.size);
    // EBML magic: a Matroska/WebM file.
    expect([...file.bytes.subarray(0, 4)]).toEqual([0x1a, 0x45, 0xdf, 0xa3]);
    expect(await page.locator('#recording').isVisible()).toBe(false);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('exports the body as .glb that GLTFLoader reads back with the same triangle count', async () => {
    const page = await open('?mode=interactive');
    await pose(page, { flipperL: [0.36, 0.7, 0.12] });
    await frames(page, 1);
    const expected = await page.evaluate(() => ({ triangles: window.skeg!.viewer.character!.body.triangleCount, vertices: window.skeg!.viewer.character!.body.vertexCount }));
    // The panel's button (clicked in the page: at this size the panel runs past the bottom).
    const file = await downloaded(page, () => page.evaluate(() => [...document.querySelectorAll<HTMLButtonElement>('.lil-gui button')].find((b) => b.textContent === 'export body .glb')!.click()));
    expect(file.name).toMatch(new RegExp(`^skeg-penguin-${STAMP}\\.glb$`));
    // Khronos' validator finds nothing in it (no error, no warning).
    expect((await validateGltf(new Uint8Array(file.bytes))).messages).toEqual([]);
    const buffer = new Uint8Array(file.bytes).buffer;
    const gltf = await new Promise<GLTF>((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
    const meshes: Mesh[] = [];
    gltf.scene.traverse((o) => { if ((o as Mesh).isMesh) meshes.push(o as Mesh); });
    expect(meshes.length).toBe(1);
    const geometry = meshes[0]!.geometry as BufferGeometry;
    console.log(`glb: ${file.bytes.length} bytes, ${geometry.index!.count / 3} triangles (drawn ${expected.triangles}), ${geometry.getAttribute('position').count} vertices`);
    expect(expected.triangles).toBeGreaterThan(8000); // the whole posed penguin (measured 9 172; was > 3 000)
    expect(geometry.index!.count / 3).toBe(expected.triangles);
    expect(geometry.getAttribute('position').count).toBe(expected.vertices);
    expect(geometry.getAttribute('color').count).toBe(expected.vertices);
    expect(geometry.getAttribute('normal').count).toBe(expected.vertices);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('re-imports an exported skeleton (picker) and posed character (drop) to the same joint positions', async () => {
    const page = await open('?mode=interactive');
    await pose(page, { flipperL: [0.36, 0.7, 0.12], head: [0.06, 0.83, 0.05] });
    await page.evaluate(() => window.skeg!.viewer.setRoot('hip'));
    await frames(page, 1);
    const posed = await scene(page);
    const skeleton = await downloaded(page, () => page.evaluate(() => window.skeg!.io.exportSkeleton()));
    expect(skeleton.name).toMatch(new RegExp(`^skeg-penguin-skeleton-${STAMP}\\.json$`));
    const character = await downloaded(page, () => page.evaluate(() => window.skeg!.io.exportCharacter()));
    expect(character.name).toMatch(new RegExp(`^skeg-penguin-character-${STAMP}\\.json$`));
    const doc = JSON.parse(skeleton.bytes.toString('utf8'));
    expect(doc.root).toBe('hip');
    expect(doc.joints.map((j: { name: string }) => j.name)).toEqual(await page.evaluate(() => [...window.skeg!.viewer.character!.rig.jointNames]));

    await page.evaluate(() => window.skeg!.viewer.reset());
    const rest = await scene(page);
    expect(maxDiff(rest.positions, posed.positions)).toBeGreaterThan(0.05);

    await page.setInputFiles('#import-file', { name: skeleton.name, mimeType: 'application/json', buffer: skeleton.bytes });
    await page.waitForFunction(() => window.skeg!.io.lastImport?.kind === 'pose', null, { timeout: 30_000 });
    const back = await scene(page);
    console.log(`skeleton re-import: max joint difference ${maxDiff(back.positions, posed.positions).toExponential(2)} m`);
    expect(back.name).toBe('penguin');
    expect(back.root).toBe('hip');
    expect(maxDiff(back.positions, posed.positions)).toBeLessThan(1e-5);
    expect(await page.evaluate(() => window.skeg!.viewer.character!.gait !== null)).toBe(true);

    await drop(page, character.name, character.bytes.toString('utf8'));
    await page.waitForFunction(() => window.skeg!.io.lastImport?.kind === 'character', null, { timeout: 30_000 });
    await frames(page, 1);
    const dropped = await scene(page);
    console.log(`posed character re-import: max joint difference ${maxDiff(dropped.positions, posed.positions).toExponential(2)} m, triangles ${dropped.triangles} (posed ${posed.triangles})`);
    expect(maxDiff(dropped.positions, posed.positions)).toBeLessThan(1e-5);
    // The body moved with its bones: the same surface, give or take the lattice.
    expect(Math.abs(dropped.triangles - posed.triangles) / posed.triangles).toBeLessThan(0.01);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('shows a clear message for each bad file and leaves the scene unchanged', async () => {
    const page = await open('?mode=interactive', 720, 480);
    await pose(page, { flipperR: [-0.34, 0.66, 0.1] });
    await frames(page, 1);
    const before = await scene(page);
    const expected: Record<string, RegExp> = {
      'cycle.json': /^cycle\.json: skeleton: the bones form a cycle through 'flipperL' → .* → 'flipperL'/,
      'nan-literal.json': /^nan-literal\.json: not valid JSON: NaN is not a JSON number \(line 10, column 38\)/,
      'nan-string.json': /^nan-string\.json: skeleton: joint 2 \('kneeL'\): position\[1\] must be a finite number \(metres\), got "NaN"/,
      'null-coordinate.json': /^null-coordinate\.json: skeleton: joint 2 \('kneeL'\): position\[1\] must be a finite number \(metres\), got null/,
      'truncated.json': /^truncated\.json: not valid JSON: .*(truncated|line \d+)/,
      'unknown-parent.json': /^unknown-parent\.json: skeleton: bone 3 \['kneeR', 'hop'\] names joint 'hop', which does not exist/,
    };
    expect(readdirSync(BAD).sort()).toEqual(Object.keys(expected).sort());
    const shown: string[] = [];
    const expectShown = async (pattern: RegExp) => {
      const n = shown.length + 1;
      await page.waitForFunction((k) => window.skeg!.io.errors.length >= k, n, { timeout: 30_000 });
      const text = (await page.locator('#error').textContent())!;
      expect(await page.locator('#error').isVisible()).toBe(true);
      expect(text).toMatch(pattern);
      shown.push(text);
      await frames(page, 1);
      expect(await scene(page)).toEqual(before);
    };
    let k = 0;
    for (const [name, pattern] of Object.entries(expected)) {
      const text = readFileSync(join(BAD, name), 'utf8');
      if (k++ % 2 === 0) await page.setInputFiles('#import-file', { name, mimeType: 'application/json', buffer: Buffer.from(text) });
      else await drop(page, name, text);
      await expectShown(pattern);
      if (name === 'unknown-parent.json') await page.screenshot({ path: join(OUTPUT_DIR, 'io-import-error.png') });
    }
    // 10⁶ joints written out (≈ 40 MB), dropped on the canvas: refused by size before reading.
    const t0 = Date.now();
    await page.evaluate(() => {
      const text = `{"joints": [${'{"name": "j", "position": [0, 0, 0]}, '.repeat(999_999)}{"name": "j", "position": [0, 0, 0]}], "bones": []}`;
      const dt = new DataTransfer();
      dt.items.add(new File([text], 'million.json', { type: 'application/json' }));
      window.skeg!.viewer.canvas.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    });
    await expectShown(/^million\.json: the file is \d+\.\d MB; the limit is 8\.0 MB/);
    // 10⁶ joints in 3 MB (empty joints): parsed, refused by count before any WASM work.
    const compact = Buffer.from(`{"joints": [${'{},'.repeat(999_999)}{}], "bones": []}`);
    await page.setInputFiles('#import-file', { name: 'million-compact.json', mimeType: 'application/json', buffer: compact });
    await expectShown(/^million-compact\.json: skeleton: 1,000,000 joints; the limit is 10,000$/);
    console.log(`10⁶ joints: both files generated and refused in ${Date.now() - t0} ms`);
    console.log(`import errors shown:\n  ${shown.join('\n  ')}`);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });

  it('plays saved keyframes back by IK, reaching each saved pose within 1 mm', async () => {
    const page = await open('?mode=interactive');
    await pose(page, { flipperL: [0.36, 0.7, 0.12] });
    await page.keyboard.press('KeyJ');
    await pose(page, { flipperL: [0.3, 0.45, -0.1], flipperR: [-0.35, 0.72, 0.1], head: [0.05, 0.83, 0.04] });
    await page.evaluate(() => window.skeg!.io.saveKeyframe());
    await pose(page, { flipperR: [-0.29, 0.42, 0.02], beak: [0.0, 0.78, 0.17] });
    await page.evaluate(() => window.skeg!.io.saveKeyframe());
    expect(await page.evaluate(() => window.skeg!.io.timeline.count)).toBe(3);
    await page.waitForFunction(() => [...document.querySelectorAll('.lil-gui input')].some((i) => (i as HTMLInputElement).value === '3 saved'), null, { timeout: 10_000 });
    const saved = await page.evaluate(() => [0, 1, 2].map((i) => Array.from(window.skeg!.io.timeline.keyframe(i))));
    await page.evaluate(() => window.skeg!.viewer.reset());
    await page.evaluate(() => window.skeg!.io.playKeyframes(0.6));
    expect(await page.evaluate(() => window.skeg!.io.timeline.playing)).toBe(true);
    await page.waitForFunction(() => window.skeg!.io.timeline.current >= 1, null, { timeout: 30_000 });
    await page.screenshot({ path: join(OUTPUT_DIR, 'io-keyframes-playing.png') });
    const tPlay = Date.now();
    await page.waitForFunction(() => !window.skeg!.io.timeline.playing, null, { timeout: 60_000 });
    console.log(`playback took ${Date.now() - tPlay} ms, fps ${await page.evaluate(() => window.skeg!.viewer.times.fps.toFixed(1))}`);
    const reached = await page.evaluate(() => [...window.skeg!.io.timeline.reached]);
    console.log(`keyframes reached within ${reached.map((d) => `${(d * 1000).toFixed(4)} mm`).join(', ')}`);
    expect(reached.length).toBe(3);
    for (const d of reached) expect(d).toBeLessThan(1e-3);
    const end = await scene(page);
    expect(maxDiff(end.positions, saved[2]!)).toBeLessThan(1e-3);
    expect(await page.evaluate(() => window.skeg!.viewer.character!.rig.goalCount)).toBe(0);
    expect(app.browser.errors).toEqual([]);
    await page.close();
  });
});
