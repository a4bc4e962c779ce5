// Many <skeg-viewer> elements on one page (dist-lib/standalone, real headless Chromium):
// 24 lazy viewers on examples/many.html start only near the viewport (placeholder, no WASM
// before), each draws when scrolled to, none goes blank (one shared WebGL renderer, while
// Chromium keeps at most 16 contexts); 24 viewers on screen at once all draw; a lost context
// is recovered; and the memory of 1 vs 24 viewers is measured (WASM memory, JS heap through
// CDP, mesh buffer and attribute bytes).
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { OUTPUT_DIR } from '../support/browser.js';
import { useRepoSite } from '../support/app-page.js';

const site = useRepoSite('/site/', { browser: true });

const ids = Array.from({ length: 24 }, (_, i) => `v${i}`);

/**
 * What one screenshot of the viewport shows of each element `ids` names (each on screen), inset
 * by 2 px: `sky`, the fraction of its top rows that are its background colour (the scene was
 * drawn: a canvas never drawn is black, a dropped WebGL canvas shows the page); `figure`, the
 * fraction of its middle that differs from both the background and the floor at the same row's
 * edge (the character is there).
 */
async function onScreen(page: Page, ids: string[]): Promise<{ id: string; sky: number; figure: number }[]> {
  const png = await page.screenshot();
  return page.evaluate(async ({ b64, ids }) => {
    const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    const bitmap = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
    const off = new OffscreenCanvas(bitmap.width, bitmap.height);
    const ctx = off.getContext('2d')!;
    ctx.drawImage(bitmap, 0, 0);
    return ids.map((id) => {
      const el = document.getElementById(id)!;
      const box = el.getBoundingClientRect();
      const [x0, y0] = [Math.round(box.x) + 2, Math.round(box.y) + 2];
      const [w, h] = [Math.round(box.width) - 4, Math.round(box.height) - 4];
      if (x0 < 0 || y0 < 0 || x0 + w > bitmap.width || y0 + h > bitmap.height) throw new Error(`${id} is not on screen`);
      const d = ctx.getImageData(x0, y0, w, h).data;
      const bg = (el.getAttribute('background') ?? '#1d2330').slice(1);
      const [r, g, b] = [0, 2, 4].map((k) => parseInt(bg.slice(k, k + 2), 16)) as [number, number, number];
      const dist = (i: number, r: number, g: number, b: number) => Math.abs(d[i]! - r) + Math.abs(d[i + 1]! - g) + Math.abs(d[i + 2]! - b);
      let sky = 0;
      const skyRows = Math.max(1, Math.floor(h * 0.05));
      for (let i = 0; i < 4 * w * skyRows; i += 4) if (dist(i, r, g, b) < 25) sky++;
      let figure = 0;
      let middle = 0;
      for (let y = Math.floor(h * 0.1); y < Math.floor(h * 0.7); y++) {
        const edge = 4 * (y * w + 2);
        for (let x = Math.floor(w * 0.2); x < Math.floor(w * 0.8); x++) {
          const i = 4 * (y * w + x);
          middle++;
          if (dist(i, r, g, b) > 60 && dist(i, d[edge]!, d[edge + 1]!, d[edge + 2]!) > 60) figure++;
        }
      }
      return { id, sky: sky / (w * skyRows), figure: figure / middle };
    });
  }, { b64: png.toString('base64'), ids });
}

/** Asserts that the elements `ids` name show their scenes with their characters in them. */
async function expectDrawn(page: Page, ...ids: string[]): Promise<void> {
  const seen = await onScreen(page, ids);
  // Measured: sky 0.999–1, figure 0.186–0.438 (were bounds 0.8 and 0.02).
  for (const v of seen) {
    expect(v.sky, `${v.id}: its background at the top`).toBeGreaterThan(0.95);
    expect(v.figure, `${v.id}: the character in the middle`).toBeGreaterThan(0.09);
  }
}

/** Waits until viewer `id` has its character and has drawn `frames` more frames. */
async function waitDrawn(page: Page, id: string, frames = 3): Promise<void> {
  await page.waitForFunction(({ id, frames }) => {
    const el = document.getElementById(id) as any;
    const v = el?.viewerInstance;
    if (!v?.character) return false;
    el.__from ??= v.frames;
    return v.frames - el.__from >= frames;
  }, { id, frames }, { timeout: 120_000, polling: 100 });
  await page.evaluate((id) => delete (document.getElementById(id) as any).__from, id);
}

const state = (page: Page) => page.evaluate((ids) => ids.map((id) => {
  const el = document.getElementById(id) as any;
  const r = el.getBoundingClientRect();
  const ph = el.shadowRoot.querySelector('.placeholder');
  return { id, top: r.top, started: el.started as boolean, viewer: el.viewerInstance !== null, placeholder: !ph.hidden, label: ph.textContent as string };
}), ids);

describe('many <skeg-viewer> on a page', () => {
  it('starts lazy viewers only near the viewport; each draws when scrolled to; none goes blank', async () => {
    const page = await site.browser.newPage(960, 640);
    const wasmRequests: string[] = [];
    page.on('request', (r) => { if (r.url().endsWith('.wasm')) wasmRequests.push(r.url()); });
    await page.goto(site.url + 'examples/many.html', { waitUntil: 'load' });
    await waitDrawn(page, 'v0');
    let s = await state(page);
    // Started: the viewers within the 300 px margin below the viewport (640 px), and only those
    // (rows 0–2 here; row 3, measured at 955 px, is in the 50 px either side left for layout).
    const near = s.filter((v) => v.top < 640 + 300 - 50);
    const far = s.filter((v) => v.top > 640 + 300 + 50);
    expect(near.map((v) => v.id)).toEqual(ids.slice(0, 9));
    expect(far.map((v) => v.id)).toEqual(ids.slice(12));
    for (const v of near) expect(v.started, v.id).toBe(true);
    for (const v of far) {
      expect(v, v.id).toMatchObject({ started: false, viewer: false, placeholder: true });
    }
    // Their placeholders name their characters (the last one has a poster instead).
    const characters = ['penguin', 'barbapapa', 'noseguy'];
    expect(far.slice(0, -1).map((v) => v.label)).toEqual(far.slice(0, -1).map((v) => characters[Number(v.id.slice(1)) % 3]));
    expect(wasmRequests.length).toBe(1);
    // Removed before it started: its ready promise settles, nothing loads; put back, it is lazy again.
    const removed = await page.evaluate(async () => {
      const el = document.getElementById('v22') as any;
      const figure = el.parentElement as HTMLElement;
      const ready = el.ready as Promise<void>;
      el.remove();
      // Settled at once (remove() starts it, start() sees it gone): before the next frame.
      const outcome = await Promise.race([ready.then(() => 'settled'), new Promise((r) => requestAnimationFrame(() => r('pending')))]);
      figure.prepend(el);
      return { outcome, started: el.started, viewer: el.viewerInstance !== null };
    });
    expect(removed).toEqual({ outcome: 'settled', started: false, viewer: false });
    // The poster image instead of the name.
    expect(await page.evaluate(() => (document.getElementById('v23') as any).shadowRoot.querySelector('.placeholder img').getAttribute('src'))).toContain('favicon.svg');
    await page.screenshot({ path: join(OUTPUT_DIR, 'many-top.png') });
    // The placeholders further down (seen here before the taller viewport starts those viewers).
    await page.screenshot({ path: join(OUTPUT_DIR, 'many-placeholders.png'), fullPage: true });

    for (let row = 0; row < 8; row++) {
      const id = `v${3 * row}`;
      await page.evaluate((id) => document.getElementById(id)!.scrollIntoView({ block: 'center' }), id);
      const rowIds = [0, 1, 2].map((k) => `v${3 * row + k}`);
      for (const vid of rowIds) await waitDrawn(page, vid);
      await expectDrawn(page, ...rowIds);
      if (row === 4) await page.screenshot({ path: join(OUTPUT_DIR, 'many-middle.png') });
    }
    s = await state(page);
    expect(s.every((v) => v.started && v.viewer && !v.placeholder)).toBe(true);
    // Back at the top: the first viewers still draw (no context was dropped), through one renderer.
    await page.evaluate(() => window.scrollTo(0, 0));
    await waitDrawn(page, 'v0');
    await expectDrawn(page, 'v0');
    const shared = await page.evaluate((ids) => {
      const renderers = new Set(ids.map((id) => (document.getElementById(id) as any).viewerInstance.stage.renderer));
      const [r] = [...renderers] as any[];
      return { renderers: renderers.size, lost: r.getContext().isContextLost() };
    }, ids);
    expect(shared).toEqual({ renderers: 1, lost: false });
    expect(wasmRequests.length).toBe(1);
    expect(site.browser.errors).toEqual([]);
    await page.close();
  }, 400_000);

  it('draws 24 viewers on screen at once and recovers from a lost WebGL context', async () => {
    const page = await openGrid(24);
    await expectDrawn(page, ...ids);
    await page.screenshot({ path: join(OUTPUT_DIR, 'many-at-once.png') });

    // Lose the shared context (WEBGL_lose_context), mark every canvas, restore: they draw again.
    await page.evaluate(() => {
      const gl = (document.getElementById('v0') as any).viewerInstance.stage.renderer.getContext() as WebGL2RenderingContext;
      (window as any).loseExt = gl.getExtension('WEBGL_lose_context');
      (window as any).loseExt.loseContext();
    });
    await page.waitForFunction(() => (document.getElementById('v5') as any).contextLost === true);
    await page.evaluate(() => {
      for (const el of document.querySelectorAll('skeg-viewer')) {
        const c = (el as any).shadowRoot.querySelector('canvas') as HTMLCanvasElement;
        const ctx = c.getContext('2d')!;
        ctx.fillStyle = '#ff00ff';
        ctx.fillRect(0, 0, c.width, c.height);
      }
    });
    // While lost, frames go on (IK, mesh) but nothing is drawn: the marks stay.
    await waitDrawn(page, 'v5', 2);
    expect(await magentaFraction(page, 'v5')).toBeGreaterThan(0.95);
    await page.evaluate(() => (window as any).loseExt.restoreContext());
    await page.waitForFunction(() => (document.getElementById('v5') as any).contextLost === false);
    for (const id of ['v0', 'v5', 'v11', 'v23']) {
      await waitDrawn(page, id);
      expect(await magentaFraction(page, id), `${id} drew after the restore`).toBeLessThan(0.01);
      await expectDrawn(page, id);
    }
    await page.screenshot({ path: join(OUTPUT_DIR, 'many-restored.png') });
    expect(site.browser.errors).toEqual([]);
    await page.close();
  }, 400_000);

  it('measures the memory of 1 and of 24 viewers', async () => {
    const one = await measure(1);
    const many = await measure(24);
    const perViewer = {
      wasm: (many.wasm - one.wasm) / 23,
      heap: (many.heap - one.heap) / 23,
      meshBuffers: many.meshBuffers / 24,
      attributes: many.attributes / 24,
    };
    console.log(`memory: 1 viewer: WASM ${one.wasm} B, JS heap ${one.heap} B, mesh buffers ${one.meshBuffers} B, attributes ${one.attributes} B; 24 viewers: WASM ${many.wasm} B, JS heap ${many.heap} B; per extra viewer: WASM ${(perViewer.wasm / 1e6).toFixed(2)} MB, JS heap ${(perViewer.heap / 1e6).toFixed(2)} MB, mesh buffers ${(perViewer.meshBuffers / 1e6).toFixed(2)} MB, attributes ${(perViewer.attributes / 1e6).toFixed(2)} MB`);
    writeFileSync(join(OUTPUT_DIR, 'many-viewers-memory.json'), JSON.stringify({ one, many, perViewer }, null, 2));
    // BENCHMARKS.md (Memory): the mesh buffers start at 4 096 vertices / 8 192 triangles and the
    // built-ins grow them once, to 8 192 / 16 384 (8 192 × 36 + 16 384 × 12 bytes), in WASM and
    // again in the attributes; was < 1.5 MB each.
    expect(many.meshBuffers).toBe(24 * 491_520);
    expect(many.attributes).toBe(24 * 491_520);
    // Per extra viewer, published 0.77 MB of WASM memory and 0.15 MB of JS heap (measured here
    // 0.77 and 0.16): bounds about twice that (were 3 MB and 8 MB).
    expect(perViewer.wasm).toBeLessThan(1.5e6);
    expect(perViewer.heap).toBeLessThan(0.4e6);
  }, 400_000);
});

/** A page with `n` eager viewers, all on screen (6 a row), once each has drawn; `resolution` '' for the files' own cell sizes. */
async function openGrid(n: number, resolution = '32'): Promise<Page> {
  const res = resolution ? ` resolution="${resolution}"` : '';
  const cells = Array.from({ length: n }, (_, i) => `<skeg-viewer id="v${i}" loading="eager" character="${['penguin', 'barbapapa', 'noseguy'][i % 3]}"${res} background="${['#dfe7f1', '#efe4d8', '#e3efe0', '#ece3f0'][i % 4]}"></skeg-viewer>`).join('\n');
  const html = `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>grid</title><link rel="icon" href="../public/favicon.svg">
<style>body{margin:8px;background:#faf8f3} .g{display:grid;grid-template-columns:repeat(6,150px);gap:6px} skeg-viewer{width:150px;height:150px}</style>
<script type="module" src="../dist-lib/standalone/skeg-viewer.js"></script></head><body><div class="g">${cells}</div></body></html>`;
  const file = `many-grid-${n}${resolution ? '' : '-default'}.html`;
  writeFileSync(join(OUTPUT_DIR, file), html);
  const page = await site.browser.newPage(960, 640);
  await page.goto(site.url + `test-output/${file}`, { waitUntil: 'load' });
  for (let i = 0; i < n; i++) await waitDrawn(page, `v${i}`);
  return page;
}

/** Fraction of viewer `id`'s canvas that is the magenta mark. */
function magentaFraction(page: Page, id: string): Promise<number> {
  return page.evaluate((id) => {
    const c = (document.getElementById(id) as any).shadowRoot.querySelector('canvas') as HTMLCanvasElement;
    const d = c.getContext('2d')!.getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i]! > 240 && d[i + 1]! < 15 && d[i + 2]! > 240) n++;
    return n / (d.length / 4);
  }, id);
}

/** WASM memory, JS heap after a GC (CDP), mesh buffer and attribute bytes of `n` viewers (the files' own resolutions), once all have drawn. */
async function measure(n: number): Promise<{ wasm: number; heap: number; meshBuffers: number; attributes: number }> {
  const page = await openGrid(n, '');
  // Each of the n viewers measured has drawn its character.
  await expectDrawn(page, ...Array.from({ length: n }, (_, i) => `v${i}`));
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('HeapProfiler.collectGarbage');
  const heap = (await cdp.send('Runtime.getHeapUsage')).usedSize;
  const sizes = await page.evaluate((n) => {
    let meshBuffers = 0;
    let attributes = 0;
    for (let i = 0; i < n; i++) {
      const v = (document.getElementById(`v${i}`) as any).viewerInstance;
      meshBuffers += v.character.body.bufferBytes;
      attributes += v.metaballLook.dynamicMesh.bytes;
    }
    return { wasm: (customElements.get('skeg-viewer') as any).wasmMemoryBytes as number, meshBuffers, attributes };
  }, n);
  await cdp.detach();
  await page.close();
  return { heap, ...sizes };
}
