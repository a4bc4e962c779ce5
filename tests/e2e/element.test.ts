// <skeg-viewer> from the library build (dist-lib/standalone) on the example page and under a
// strict Content-Security-Policy, in real headless Chromium.
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { OUTPUT_DIR } from '../support/browser.js';
import { useRepoSite, type RepoSite } from '../support/app-page.js';
import type { SkegEventDetail } from '../../web/src/element/events.js';
import { validateGltf } from '../support/gltf-check.js';
import { viewerDrawnFraction } from '../support/viewer-pixels.js';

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

/** Pixels of a viewer's canvas that differ from its corner (background) colour. */
const drawnFraction = (page: Page, id: string) => viewerDrawnFraction(page, `#${id}`);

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
    expect(await drawnFraction(page, 'left')).toBeGreaterThan(0.05);
    expect(await drawnFraction(page, 'right')).toBeGreaterThan(0.05);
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
    // The only errors are the expected 404 (the request and Chromium's console line for it).
    const unexpected = plain.browser.errors.filter((e) => !e.includes('404'));
    plain.browser.errors.length = 0;
    expect(unexpected).toEqual([]);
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
    expect(await drawnFraction(page, 'left')).toBeGreaterThan(0.05);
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
