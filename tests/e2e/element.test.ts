// <skeg-viewer> from the library build (dist-lib/standalone) on the example page and under a
// strict Content-Security-Policy, in real headless Chromium.
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { OUTPUT_DIR } from '../support/browser.js';
import { useRepoSite, type RepoSite } from '../support/app-page.js';
import type { SkegEventDetail } from '../../web/src/element/events.js';
import { validateGltf } from '../support/gltf-check.js';

const CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'";
const plain = useRepoSite('/site/', { browser: true });
const strict = useRepoSite('/csp/', { headers: { 'Content-Security-Policy': CSP } });

async function openExample(server: RepoSite): Promise<Page> {
  const page = await plain.browser.newPage(900, 760);
  await page.addInitScript(() => {
    (window as unknown as { violations: string[] }).violations = [];
    document.addEventListener('securitypolicyviolation', (e) => (window as unknown as { violations: string[] }).violations.push(`${e.violatedDirective} ${e.blockedURI}`));
  });
  await page.goto(server.url + 'examples/embed.html', { waitUntil: 'load' });
  await page.waitForFunction(() => ['left', 'right'].every((id) => (document.getElementById(id) as any)?.viewerInstance?.character && (document.getElementById(id) as any).viewerInstance.frames > 2), null, { timeout: 60_000 });
  return page;
}

/** Waits until viewer `id` has drawn `n` more frames. */
async function elementFrames(page: Page, id: string, n: number): Promise<void> {
  const start = await page.evaluate((id) => (document.getElementById(id) as any).viewerInstance.frames as number, id);
  await page.waitForFunction(([id, target]) => (document.getElementById(id as string) as any).viewerInstance.frames >= (target as number), [id, start + n] as const, { timeout: 60_000 });
}

/**
 * The fraction of viewer `id`'s canvas that its character's body covers: the pixels that change
 * when the body is hidden for a few frames (then shown again). viewerDrawnFraction, the pixels
 * that differ from the canvas's corner, counts the floor and sky too: 0.82 with or without the body.
 */
async function bodyFraction(page: Page, id: string): Promise<number> {
  const snap = (key: string) => page.evaluate(({ id, key }) => {
    const canvas = document.getElementById(id)!.shadowRoot!.querySelector('canvas')!;
    const off = new OffscreenCanvas(canvas.width, canvas.height);
    const ctx = off.getContext('2d')!;
    ctx.drawImage(canvas, 0, 0);
    (window as unknown as Record<string, Uint8ClampedArray>)[key] = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
  }, { id, key });
  const showBody = (on: boolean) => page.evaluate(({ id, on }) => (document.getElementById(id) as any).viewerInstance.applySettings({ showBody: on }), { id, on });
  await snap('shownPixels');
  await showBody(false);
  await elementFrames(page, id, 2);
  await snap('hiddenPixels');
  await showBody(true);
  await elementFrames(page, id, 2);
  return page.evaluate(() => {
    const { shownPixels: a, hiddenPixels: b } = window as unknown as Record<string, Uint8ClampedArray>;
    let n = 0;
    for (let i = 0; i < a.length; i += 4) if (Math.abs(a[i]! - b[i]!) + Math.abs(a[i + 1]! - b[i + 1]!) + Math.abs(a[i + 2]! - b[i + 2]!) > 40) n++;
    return n / (a.length / 4);
  });
}

const positionsOf = (page: Page, id: string) => page.evaluate((id) => Array.from((document.getElementById(id) as any).character.rig.positions() as Float32Array), id);
const stepsOf = (page: Page, id: string) => page.evaluate((id) => (document.getElementById(id) as any).character.state().steps as number, id);

/** Sets attribute `name` of viewer `id` to `value` and resolves with the detail of its next `event`. */
const setAndHear = <E extends 'skeg-error' | 'skeg-ready'>(page: Page, id: string, name: string, value: string, event: E) =>
  page.evaluate(
    ({ id, name, value, event }) =>
      new Promise<SkegEventDetail<E>>((resolve) => {
        const el = document.getElementById(id)!;
        el.addEventListener(event, (e) => resolve((e as CustomEvent).detail), { once: true });
        el.setAttribute(name, value);
      }),
    { id, name, value, event },
  );

describe('<skeg-viewer>', () => {
  it('renders two independent viewers on the example page; keys go only to the focused one', async () => {
    const page = await openExample(plain);
    const [left, right] = [await bodyFraction(page, 'left'), await bodyFraction(page, 'right')];
    console.log(`example page: the bodies cover ${(100 * left).toFixed(1)} % (left) and ${(100 * right).toFixed(1)} % (right) of their canvases`);
    // Measured 11.1 % and 9.6 % (the check before, > 0.05 of pixels off the corner colour, was
    // 0.82 with the bodies hidden too).
    expect(left).toBeGreaterThan(0.05);
    expect(right).toBeGreaterThan(0.05);
    await page.screenshot({ path: join(OUTPUT_DIR, 'element-example.png') });

    await page.evaluate(() => document.getElementById('right')!.setAttribute('mode', 'walk'));
    await page.waitForFunction(() => (document.getElementById('right') as any).viewerInstance.settings.mode === 'walk');
    const rightBefore = await positionsOf(page, 'right');
    await page.click('#left');
    await page.keyboard.press('Space');
    await page.waitForFunction(() => (document.getElementById('left') as any).character.state().steps === 1, null, { timeout: 60_000 });
    expect(await stepsOf(page, 'right')).toBe(0);
    expect(await positionsOf(page, 'right')).toEqual(rightBefore);
    expect(await page.locator('#log').textContent()).toContain('left: skeg-step {"steps":1}');

    // The element's own method walks it too, and the event says so.
    await page.evaluate(() => (document.getElementById('right') as any).step());
    await page.waitForFunction(() => (document.getElementById('right') as any).character.state().steps === 1, null, { timeout: 60_000 });
    expect(await stepsOf(page, 'left')).toBe(1);
    expect(plain.browser.errors).toEqual([]);
    await page.close();
  });

  it('applies attribute changes', async () => {
    const page = await openExample(plain);
    await page.evaluate(() => {
      const el = document.getElementById('left')!;
      el.setAttribute('character', 'barbapapa');
      el.setAttribute('background', '#203040');
    });
    await page.waitForFunction(() => (document.getElementById('left') as any).character.name === 'barbapapa', null, { timeout: 30_000 });
    const bg = await page.evaluate(() => (document.getElementById('left') as any).viewerInstance.stage.scene.background.getHexString());
    expect(bg).toBe('203040');
    const fine = await page.evaluate(() => (document.getElementById('left') as any).viewerInstance.times.triangles as number);
    await page.evaluate(() => document.getElementById('left')!.setAttribute('resolution', '16'));
    await page.waitForFunction((fine) => (document.getElementById('left') as any).viewerInstance.times.triangles < fine / 2, fine, { timeout: 30_000 });
    await page.evaluate(() => document.getElementById('left')!.setAttribute('mode', 'interactive'));
    expect(await page.evaluate(() => (document.getElementById('left') as any).viewerInstance.settings.mode)).toBe('interactive');
    await page.evaluate(() => document.getElementById('left')!.setAttribute('controls', 'off'));
    expect(await page.evaluate(() => (document.getElementById('left') as any).viewerInstance.stage.controls.enabled)).toBe(false);
    await page.screenshot({ path: join(OUTPUT_DIR, 'element-attributes.png') });
    expect(plain.browser.errors).toEqual([]);
    await page.close();
  });

  it('frees a removed viewer while the other keeps running; memory stays flat over 50 add/remove cycles', async () => {
    const page = await openExample(plain);
    await page.evaluate(() => document.getElementById('right')!.remove());
    const frames = await page.evaluate(() => (document.getElementById('left') as any).viewerInstance.frames as number);
    await page.waitForFunction((f) => (document.getElementById('left') as any).viewerInstance.frames > f + 5, frames, { timeout: 30_000 });
    const result = await page.evaluate(async () => {
      const Element = customElements.get('skeg-viewer') as any;
      const host = document.querySelector('.pair')!;
      const cycle = async () => {
        const el = document.createElement('skeg-viewer') as any;
        el.setAttribute('character', 'noseguy');
        el.style.width = '200px';
        el.style.height = '150px';
        host.appendChild(el);
        await el.ready;
        await new Promise((r) => requestAnimationFrame(r));
        const ok = el.character?.name === 'nose guy';
        el.remove();
        return ok;
      };
      for (let i = 0; i < 5; i++) await cycle(); // warm-up
      const before = Element.wasmMemoryBytes as number;
      let ok = 0;
      for (let i = 0; i < 50; i++) if (await cycle()) ok++;
      return { before, after: Element.wasmMemoryBytes as number, ok };
    });
    expect(result.ok).toBe(50);
    expect(result.after).toBe(result.before);
    const frames2 = await page.evaluate(() => (document.getElementById('left') as any).viewerInstance.frames as number);
    await page.waitForFunction((f) => (document.getElementById('left') as any).viewerInstance.frames > f + 3, frames2, { timeout: 30_000 });
    expect(plain.browser.errors).toEqual([]);
    await page.close();
  });

  it('reports a bad character URL with skeg-error and stays usable', async () => {
    const page = await openExample(plain);
    const { message } = await setAndHear(page, 'left', 'character', 'no/such/character.json', 'skeg-error');
    expect(message).toMatch(/could not fetch character 'no\/such\/character\.json': HTTP 404/);
    expect(await page.evaluate(() => (document.getElementById('left') as any).character.name)).toBe('penguin');
    expect(await page.evaluate(() => (document.getElementById('left') as HTMLElement).shadowRoot!.querySelector('.error')!.textContent)).toContain('HTTP 404');
    await page.evaluate(() => (document.getElementById('left') as any).step());
    await page.waitForFunction(() => (document.getElementById('left') as any).character.state().steps === 1, null, { timeout: 60_000 });
    await page.screenshot({ path: join(OUTPUT_DIR, 'element-error.png') });
    // Every error since the browser started is the expected 404: the response and Chromium's
    // console line for it (once each; before, any number of lines naming a 404 passed).
    expect(plain.browser.errors).toEqual([`http 404: ${plain.url}examples/no/such/character.json`, 'console: Failed to load resource: the server responded with a status of 404 (Not Found)']);
    plain.browser.errors.length = 0;
    await page.close();
  });

  it('loads a character by its src attribute and exports it (its walk, its recording) as animated .glb Blobs that validate', async () => {
    const page = await openExample(plain);
    const { character: name } = await setAndHear(page, 'right', 'src', '../public/characters/barbapapa.json', 'skeg-ready');
    expect(name).toBe('barbapapa');
    const files = await page.evaluate(async () => {
      const el = document.getElementById('right') as any;
      const out = [];
      for (const compact of [false, true]) {
        const blob: Blob = await el.exportAnimation({ steps: 2, compact });
        out.push({ type: blob.type, data: Array.from(new Uint8Array(await blob.arrayBuffer())) });
      }
      return out;
    });
    for (const bytes of files) {
      expect(bytes.type).toBe('model/gltf-binary');
      const report = await validateGltf(Uint8Array.from(bytes.data));
      expect(report.messages).toEqual([]);
      expect(report.errors + report.warnings).toBe(0);
    }
    // compact: true, quantised (measured 0.44 of the float file for this 2-step walk).
    expect(files[1]!.data.length / files[0]!.data.length).toBeLessThan(0.5);
    // `recording: true`: the last seconds it did (here it stood) as the clip, which validates too.
    const take = await page.evaluate(async () => Array.from(new Uint8Array(await ((await (document.getElementById('right') as any).exportAnimation({ recording: true })) as Blob).arrayBuffer())));
    const glb = Uint8Array.from(take);
    expect((await validateGltf(glb)).messages).toEqual([]);
    // The JSON chunk: its length at byte 12, its text from byte 20.
    expect(new TextDecoder().decode(glb.subarray(20, 20 + new DataView(glb.buffer).getUint32(12, true)))).toContain('"name":"last 10 s"');
    expect(plain.browser.errors).toEqual([]);
    await page.close();
  });

  it('works under a strict Content-Security-Policy with no violations', async () => {
    const page = await openExample(strict);
    const left = await bodyFraction(page, 'left');
    console.log(`under the CSP: the body covers ${(100 * left).toFixed(1)} % of the left canvas`);
    expect(left).toBeGreaterThan(0.05);
    expect(await page.evaluate(() => (window as unknown as { violations: string[] }).violations)).toEqual([]);
    await page.click('#left');
    await page.keyboard.press('Space');
    await page.waitForFunction(() => (document.getElementById('left') as any).character.state().steps === 1, null, { timeout: 60_000 });
    expect(await page.evaluate(() => (window as unknown as { violations: string[] }).violations)).toEqual([]);
    await page.screenshot({ path: join(OUTPUT_DIR, 'element-csp.png') });
    expect(plain.browser.errors).toEqual([]);
    await page.close();
  });
});
