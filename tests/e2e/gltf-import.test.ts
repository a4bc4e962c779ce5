// Rigged glTF files made by others brought into the app (dist/) in real headless Chromium: the
// picker reads RobotExpressive.glb and Fox.glb, their own skinned meshes are drawn, dragging a
// hand moves the file's joint nodes onto Skeg's solved joints, the robot walks on Space, and a
// file without a skin is refused with a message naming it while the scene stays; a clip walks
// with its feet locked; the panel's mapping edits the walk.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Download, Page } from 'playwright-core';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { validateGltf } from '../support/gltf-check.js';
import { describe, expect, it } from 'vitest';
import { OUTPUT_DIR } from '../support/browser.js';
import { useApp, waitFrames as frames } from '../support/app-page.js';
import { ASSETS } from '../support/gltf-assets.js';

const app = useApp('/gltf/', [720, 480]);
const asset = (name: string) => readFileSync(new URL(name, ASSETS));

async function importGlb(page: Page, name: string, buffer: Buffer): Promise<void> {
  await page.setInputFiles('#import-file', { name, mimeType: 'model/gltf-binary', buffer });
}

/** Largest distance (display metres) between Skeg's joints (`names`, or all) and their first nodes in the file. */
function nodeError(page: Page, names?: string[]): Promise<number> {
  return page.evaluate((only) => {
    const v = window.skeg!.viewer;
    const imported = v.importedGltf!;
    const rig = v.character!.rig;
    const p = rig.positions();
    let worst = 0;
    imported.rig.joints.forEach((j, k) => {
      if (only && !only.includes(rig.jointNames[k]!)) return;
      const w = j.nodes[0]!.getWorldPosition(j.nodes[0]!.position.clone());
      worst = Math.max(worst, Math.hypot(w.x - p[3 * k]!, w.y - p[3 * k + 1]!, w.z - p[3 * k + 2]!));
    });
    return worst;
  }, names);
}

/** The app in interactive mode with asset `name` imported by the picker. */
async function openImported(name: string): Promise<Page> {
  const page = await app.open('?mode=interactive');
  await importGlb(page, name, asset(name));
  await page.waitForFunction(() => window.skeg!.viewer.importedGltf !== null, null, { timeout: 30_000 });
  return page;
}

async function downloaded(page: Page, action: () => Promise<unknown>): Promise<{ name: string; bytes: Buffer }> {
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 60_000 }), action()]) as [Download, unknown];
  return { name: download.suggestedFilename(), bytes: readFileSync((await download.path())!) };
}

/** Clip names and skinned meshes of a .glb as three.js GLTFLoader reads it (in Node, no textures). */
async function readBack(bytes: Buffer): Promise<{ clips: string[]; skinned: number }> {
  (globalThis as { self?: unknown }).self ??= globalThis;
  const gltf = await new GLTFLoader().parseAsync(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer, '');
  let skinned = 0;
  gltf.scene.traverse((o) => { if ((o as { isSkinnedMesh?: boolean }).isSkinnedMesh) skinned++; });
  return { clips: gltf.animations.map((a) => a.name), skinned };
}

describe('animated export from the app (G)', () => {
  it('the penguin walks into a skinned, animated .glb; a posed RobotExpressive.glb goes back out with a walk as a clip, then its keyframes, then its recording; all validate', async () => {
    const page = await app.open('?mode=walk');
    await page.locator('canvas').focus();
    const penguin = await downloaded(page, () => page.keyboard.press('KeyG'));
    expect(penguin.name).toMatch(/^skeg-penguin-animated-\d{4}-\d{2}-\d{2}-\d{6}\.glb$/);
    expect((await validateGltf(new Uint8Array(penguin.bytes))).messages).toEqual([]);
    expect(await readBack(penguin.bytes)).toEqual({ clips: ['walk 8 steps'], skinned: 1 });
    expect(await page.locator('#status').textContent()).toMatch(/saved skeg-penguin-animated-.*: penguin: a walk of 8 steps, \d+ frames, a skinned body of \d+ vertices/);

    // The last seconds of what the penguin did (it stood, then walked a step), from the File menu's action.
    await page.keyboard.press('Space');
    await frames(page, 20);
    const recording = await downloaded(page, () => page.evaluate(() => window.skeg!.io.exportRecording()));
    expect(recording.name).toMatch(/^skeg-penguin-recording-.*\.glb$/);
    expect((await validateGltf(new Uint8Array(recording.bytes))).messages).toEqual([]);
    expect((await readBack(recording.bytes)).clips).toEqual(['last 10 s']);

    await page.evaluate(() => window.skeg!.viewer.applySettings({ mode: 'interactive' }));
    await importGlb(page, 'RobotExpressive.glb', asset('RobotExpressive.glb'));
    await page.waitForFunction(() => window.skeg!.viewer.importedGltf !== null, null, { timeout: 30_000 });
    await page.evaluate(() => {
      const rig = window.skeg!.viewer.character!.rig;
      const p = rig.jointPosition('Palm2.L');
      rig.setGoal('Palm2.L', [p[0], p[1] + 0.1, p[2]]);
      rig.solve({ maxSteps: 50 });
    });
    await frames(page, 2);
    const robot = await downloaded(page, () => page.keyboard.press('KeyG'));
    const check = await validateGltf(new Uint8Array(robot.bytes));
    expect(check.messages).toEqual([]);
    const back = await readBack(robot.bytes);
    expect(back.clips.at(-1)).toBe('walk 8 steps');
    expect(back.clips).toHaveLength(15);
    expect(back.skinned).toBe(4);
    expect(await page.locator('#status').textContent()).toMatch(/saved skeg-robotexpressive-animated-.*: RobotExpressive\.glb with a walk of 8 steps as the clip 'walk 8 steps', \d+ frames/);

    // Two keyframes saved (J): the palm where it is, then raised; G now writes them played by IK.
    await page.keyboard.press('KeyJ');
    await page.evaluate(() => {
      const rig = window.skeg!.viewer.character!.rig;
      const p = rig.jointPosition('Palm2.L');
      rig.clearGoals();
      rig.setGoal('Palm2.L', [p[0], p[1] + 0.15, p[2] + 0.1]);
      rig.solve({ maxSteps: 50 });
    });
    await frames(page, 2);
    await page.keyboard.press('KeyJ');
    const keyed = await downloaded(page, () => page.keyboard.press('KeyG'));
    expect((await validateGltf(new Uint8Array(keyed.bytes))).messages).toEqual([]);
    expect((await readBack(keyed.bytes)).clips).toEqual([...back.clips.slice(0, -1), 'keyframes']);
    expect(await page.locator('#status').textContent()).toMatch(/RobotExpressive\.glb with 2 keyframes as the clip 'keyframes', \d+ frames/);

    // The palm dragged on for 20 frames, then the File menu's recording export: the file itself with the last seconds as a clip.
    await page.evaluate(() => window.skeg!.viewer.character!.rig.setGoal('Palm2.L', [0.45, 0.9, 0.3]));
    await frames(page, 20);
    await page.screenshot({ path: join(OUTPUT_DIR, 'gltf-robot-recorded.png') });
    const take = await downloaded(page, () => page.evaluate(() => window.skeg!.io.exportRecording()));
    expect(take.name).toMatch(/^skeg-robotexpressive-recording-\d{4}-\d{2}-\d{2}-\d{6}\.glb$/);
    expect((await validateGltf(new Uint8Array(take.bytes))).messages).toEqual([]);
    const taken = await readBack(take.bytes);
    expect(taken.clips).toEqual([...back.clips.slice(0, -1), 'last 10 s']);
    expect(taken.skinned).toBe(4);
    expect(await page.locator('#status').textContent()).toMatch(/saved skeg-robotexpressive-recording-.*: RobotExpressive\.glb with the last \d+\.\d s as the clip 'last 10 s', \d+ frames/);
    expect(app.browser.errors).toEqual([]);
  });
});

describe('an imported file\'s own clips', () => {
  it('Fox.glb: the panel lists Survey, Walk, Run; Run plays with Skeg\'s rig on the animated nodes; paused, the fox is posed from that frame', async () => {
    const page = await openImported('Fox.glb');
    await frames(page, 2);
    const options = await page.locator('.lil-gui select').evaluateAll((selects) => selects.map((s) => Array.from((s as HTMLSelectElement).options).map((o) => o.textContent)).find((o) => o.includes('Run')));
    expect(options).toEqual(['(none)', 'Survey', 'Walk', 'Run']);
    await page.evaluate(() => window.skeg!.viewer.playClip('Run'));
    await frames(page, 10);
    // Joints the clip only rotates (below the hips) sit on their animated nodes.
    const onNodes = async () => ({
      worst: await nodeError(page, ['b_Head_05', 'b_LeftFoot02_018', 'b_RightHand_08', 'b_Tail03_014']),
      ...(await page.evaluate(() => ({ head: window.skeg!.viewer.character!.rig.jointPosition('b_Head_05'), clip: window.skeg!.viewer.clip, root: window.skeg!.viewer.character!.rig.root }))),
    });
    const a = await onNodes();
    await frames(page, 10);
    const b = await onNodes();
    expect(a.clip?.name).toBe('Run');
    expect(a.root).toBe('b_Hip_01');
    expect(a.worst).toBeLessThan(1e-4);
    expect(b.worst).toBeLessThan(1e-4);
    expect(Math.hypot(a.head[0] - b.head[0], a.head[1] - b.head[1], a.head[2] - b.head[2])).toBeGreaterThan(1e-3);
    await page.screenshot({ path: join(OUTPUT_DIR, 'gltf-fox-run.png') });
    // Paused: the frame holds; dragging the head poses the fox from there, the skin following.
    await page.evaluate(() => window.skeg!.viewer.playClip('Run', true));
    const held = await onNodes();
    await frames(page, 10);
    expect((await onNodes()).head).toEqual(held.head);
    await page.evaluate(() => {
      const rig = window.skeg!.viewer.character!.rig;
      const p = rig.jointPosition('b_Head_05');
      rig.setGoal('b_Head_05', [p[0] + 0.05, p[1] + 0.05, p[2]]);
    });
    await frames(page, 20);
    const posed = await onNodes();
    expect(Math.hypot(posed.head[0] - held.head[0], posed.head[1] - held.head[1], posed.head[2] - held.head[2])).toBeGreaterThan(0.03);
    expect(await nodeError(page)).toBeLessThan(1e-4);
    expect(app.browser.errors).toEqual([]);
  });
});

describe('rigged glTF import', () => {
  it('RobotExpressive.glb by the picker: drawn with its own meshes, a dragged palm carries the file\'s nodes, then it walks', async () => {
    const page = await openImported('RobotExpressive.glb');
    await frames(page, 3);
    const info = await page.evaluate(() => {
      const v = window.skeg!.viewer;
      const json = (v.importedGltf!.gltf.parser as unknown as { json: { meshes: { primitives: unknown[] }[] } }).json;
      const drawn = (() => { let n = 0; v.importedGltf!.object.traverse((o) => { if ((o as { isMesh?: boolean }).isMesh) n++; }); return n; })();
      return { name: v.character!.name, joints: v.character!.rig.jointCount, root: v.character!.rig.root, status: v.status, scale: v.importedGltf!.displayScale, meshes: json.meshes.length, primitives: json.meshes.reduce((n, m) => n + m.primitives.length, 0), drawn };
    });
    // With a walk, the support foot is the root (as for the penguin).
    expect(info).toMatchObject({ name: 'RobotExpressive', joints: 52, root: 'Foot.L' });
    // README: "2 skins over 14 meshes"; three.js makes each of their primitives a mesh of its
    // own, in the scene shown (was: meshes in the scene ≥ 14).
    console.log(`RobotExpressive: ${info.meshes} meshes, ${info.primitives} primitives, ${info.drawn} meshes drawn`);
    expect(info.meshes).toBe(14);
    expect(info.drawn).toBe(info.primitives);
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
    const page = await openImported('Fox.glb');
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

    // The panel's character menu names the file's character, not the last built-in; a built-in
    // loaded after it takes the menu back to the three.
    const characterMenu = () => page.locator('.lil-controller', { has: page.locator('.lil-name', { hasText: /^character$/ }) }).locator('select').evaluate((s: HTMLSelectElement) => ({ shown: s.options[s.selectedIndex]?.textContent, options: Array.from(s.options).map((o) => o.textContent) }));
    expect(await characterMenu()).toEqual({ shown: 'Fox', options: ['penguin', 'barbapapa', 'noseguy', 'Fox'] });
    await page.evaluate(() => window.skeg!.loadCharacter('noseguy'));
    expect(await characterMenu()).toEqual({ shown: 'noseguy', options: ['penguin', 'barbapapa', 'noseguy'] });
  });
});

describe('feet locked while playing', () => {
  it('RobotExpressive.glb Walking with the panel\'s toggle on: it walks forwards, its skin on the solved legs, a foot down stays put', async () => {
    const page = await openImported('RobotExpressive.glb');
    await frames(page, 2);
    // The Clips folder's checkbox (clicked in the page: the panel may be scrolled past it).
    const found = await page.evaluate(() => {
      const row = [...document.querySelectorAll('.lil-controller')].find((c) => c.querySelector('.lil-name')?.textContent === 'feet locked while playing');
      row?.querySelector('input')?.click();
      return row !== undefined;
    });
    expect(found).toBe(true);
    expect(await page.evaluate(() => window.skeg!.viewer.settings.lockFeet)).toBe(true);
    await page.evaluate(() => window.skeg!.viewer.playClip('Walking'));
    await frames(page, 5);
    // Every frame's joints, sampled in the page (one viewer frame apart).
    const samples = await page.evaluate(async () => {
      const out: { hips: number[]; left: number[]; right: number[] }[] = [];
      for (let i = 0; i < 60; i++) {
        await new Promise((r) => requestAnimationFrame(r));
        const rig = window.skeg!.viewer.character!.rig;
        out.push({ hips: rig.jointPosition('Hips'), left: rig.jointPosition('Foot.L'), right: rig.jointPosition('Foot.R') });
      }
      return out;
    });
    // Per foot, while it stays at its lowest (down for a frame already: at 10 fps a landing is
    // seen a frame late), how far it moves from one frame to the next.
    const low = Math.min(...samples.flatMap((s) => [s.left[1]!, s.right[1]!])) + 0.01;
    let slide = 0;
    for (let i = 2; i < samples.length; i++) {
      for (const f of ['left', 'right'] as const) {
        const [z, a, b] = [samples[i - 2]![f], samples[i - 1]![f], samples[i]![f]];
        if (z[1]! < low && a[1]! < low && b[1]! < low) slide = Math.max(slide, Math.hypot(b[0]! - a[0]!, b[2]! - a[2]!));
      }
    }
    const [start, prev] = [samples[0]!, samples[samples.length - 1]!];
    const travel = Math.hypot(prev.hips[0] - start.hips[0], prev.hips[2] - start.hips[2]);
    console.log(`RobotExpressive Walking, feet locked: hips travelled ${(travel * 1000).toFixed(0)} mm in 60 frames; a foot down moved at most ${(slide * 1000).toFixed(2)} mm between frames`);
    expect(travel).toBeGreaterThan(0.2);
    expect(slide).toBeLessThan(0.002);
    // The file's nodes show the solved pose (the legs' IK), not the clip's.
    expect(await nodeError(page)).toBeLessThan(1e-4);
    // Paused, the camera (following the travelling robot) catches up with it.
    await page.evaluate(() => window.skeg!.viewer.playClip('Walking', true));
    await frames(page, 40);
    await page.screenshot({ path: join(OUTPUT_DIR, 'gltf-robot-feet-locked.png') });
    expect(app.browser.errors).toEqual([]);
  });
});

describe('the humanoid mapping in the panel', () => {
  it('RobotExpressive.glb: the Mapping folder shows the detected joints; swapping the feet walks with them, no head says why', async () => {
    const page = await openImported('RobotExpressive.glb');
    await frames(page, 2);
    // The folder's dropdowns, by their labels (opened first: the folder starts closed).
    await page.evaluate(() => {
      const title = [...document.querySelectorAll('.lil-title')].find((t) => t.textContent === 'Mapping') as HTMLElement | undefined;
      title?.click();
    });
    const select = (label: string) => page.locator('.lil-controller', { has: page.locator('.lil-name', { hasText: new RegExp(`^${label}$`) }) }).locator('select');
    expect(await select('left foot').inputValue()).toBe('Foot.L');
    expect(await select('head').inputValue()).toBe('Head');
    await select('left foot').selectOption('Foot.R');
    await frames(page, 2);
    await select('right foot').selectOption('Foot.L');
    await frames(page, 2);
    const after = await page.evaluate(() => ({ mapping: window.skeg!.viewer.mapping, gait: window.skeg!.viewer.character!.document.gait, status: window.skeg!.viewer.status }));
    expect(after.mapping).toMatchObject({ leftFoot: 'Foot.R', rightFoot: 'Foot.L', head: 'Head' });
    expect(after.gait).toMatchObject({ leftFoot: 'Foot.R', rightFoot: 'Foot.L' });
    await page.evaluate(() => window.skeg!.viewer.applySettings({ mode: 'walk' }));
    await page.keyboard.press('Space');
    await page.waitForFunction(() => (window.skeg!.viewer.character!.state()?.steps ?? 0) >= 1, null, { timeout: 60_000 });
    await page.evaluate(() => window.skeg!.viewer.applySettings({ mode: 'interactive' }));
    await select('head').selectOption('(none)');
    await frames(page, 2);
    const headless = await page.evaluate(() => ({ gait: window.skeg!.viewer.character!.gait, status: window.skeg!.viewer.status }));
    expect(headless.gait).toBeNull();
    expect(headless.status).toContain('it cannot walk: no joint is named like a head');
    expect(app.browser.errors).toEqual([]);
  });

  it('RobotExpressive.glb: "faces" flips where the walk goes (+z as detected from its toes; −z walks the other way)', async () => {
    const page = await openImported('RobotExpressive.glb');
    await page.evaluate(() => {
      const title = [...document.querySelectorAll('.lil-title')].find((t) => t.textContent === 'Mapping') as HTMLElement | undefined;
      title?.click();
    });
    const faces = page.locator('.lil-controller', { has: page.locator('.lil-name', { hasText: /^faces$/ }) }).locator('select');
    expect(await faces.evaluate((s: HTMLSelectElement) => s.selectedOptions[0]!.textContent)).toBe('+z (front of glTF)');
    await faces.selectOption({ label: '−z' });
    await frames(page, 2);
    const flipped = await page.evaluate(() => ({ facing: window.skeg!.viewer.mapping!.facing, heading: window.skeg!.viewer.character!.document.gait!.heading, status: window.skeg!.viewer.status }));
    expect(flipped.facing).toBeCloseTo(Math.PI, 12);
    expect(flipped.heading).toBeCloseTo(Math.PI, 12);
    expect(flipped.status).toContain('facing −z');
    await page.evaluate(() => window.skeg!.viewer.applySettings({ mode: 'walk' }));
    const z0 = await page.evaluate(() => window.skeg!.viewer.character!.state()!.head[2]);
    await page.keyboard.press('Space');
    await page.waitForFunction(() => (window.skeg!.viewer.character!.state()?.steps ?? 0) >= 1 && window.skeg!.viewer.character!.state()!.phase === 'standing', null, { timeout: 60_000 });
    const s = await page.evaluate(() => ({ z: window.skeg!.viewer.character!.state()!.head[2], heading: window.skeg!.viewer.character!.state()!.heading, stride: window.skeg!.viewer.character!.document.gait!.stride! }));
    console.log(`robot facing −z: one step moved the head ${((s.z - z0) * 1000).toFixed(1)} mm along z (stride ${s.stride} m), heading ${s.heading.toFixed(4)}`);
    expect(s.heading).toBeCloseTo(Math.PI, 9);
    expect(s.z - z0).toBeCloseTo(-s.stride / 2, 4); // half a stride towards −z
    await page.screenshot({ path: join(OUTPUT_DIR, 'gltf-robot-facing-minus-z.png') });
    expect(app.browser.errors).toEqual([]);
  });
});
