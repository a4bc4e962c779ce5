// The status line inside an embedded viewer reads over any scene: it has a backing of its own,
// and its text keeps a WCAG contrast of at least 4.5:1 against that backing laid over the
// lightest and the darkest scene pixel. Before, it was light grey text straight on the scene
// (the light floor behind it: about 1.2:1). From the library build, in real Chromium.
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { OUTPUT_DIR } from '../support/browser.js';
import { useRepoSite } from '../support/app-page.js';

const site = useRepoSite('/status/', { browser: true });

type Rgba = [number, number, number, number];

/** `rgb(…)` / `rgba(…)` as 0–255 channels and alpha 0–1. */
function parse(css: string): Rgba {
  const m = /rgba?\(([^)]+)\)/.exec(css);
  if (!m) throw new Error(`not an rgb() colour: ${css}`);
  const [r, g, b, a] = m[1]!.split(/[ ,/]+/).filter(Boolean).map(Number);
  return [r!, g!, b!, a ?? 1];
}

/** WCAG relative luminance of an opaque colour. */
function luminance([r, g, b]: Rgba): number {
  const c = (v: number) => ((v /= 255) <= 0.03928 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4);
  return 0.2126 * c(r) + 0.7152 * c(g) + 0.0722 * c(b);
}

const over = ([r, g, b, a]: Rgba, [R, G, B]: Rgba): Rgba => [r * a + R * (1 - a), g * a + G * (1 - a), b * a + B * (1 - a), 1];
const contrast = (x: Rgba, y: Rgba) => {
  const [l1, l2] = [luminance(x), luminance(y)].sort((a, b) => b - a);
  return (l1! + 0.05) / (l2! + 0.05);
};

describe('the status line of an embedded viewer', () => {
  it('has its own backing and a contrast of at least 4.5:1 over a white or a black scene', async () => {
    const page = await site.browser.newPage(900, 760);
    await page.goto(site.url + 'examples/embed.html', { waitUntil: 'load' });
    await page.waitForFunction(() => ['left', 'right'].every((id) => (document.getElementById(id) as any)?.viewerInstance?.frames > 2), null, { timeout: 60_000 });
    const styles = await page.evaluate(() => ['left', 'right'].map((id) => {
      const status = (document.getElementById(id) as HTMLElement).shadowRoot!.querySelector('[part~="status"]') as HTMLElement;
      const s = getComputedStyle(status);
      return { id, text: status.textContent ?? '', color: s.color, background: s.backgroundColor, opacity: s.opacity };
    }));
    await page.screenshot({ path: join(OUTPUT_DIR, 'embed-status.png') });
    for (const s of styles) {
      const text = parse(s.color);
      const backing = parse(s.background);
      const worst = Math.min(contrast(over(text, over(backing, [255, 255, 255, 1])), over(backing, [255, 255, 255, 1])), contrast(over(text, over(backing, [0, 0, 0, 1])), over(backing, [0, 0, 0, 1])));
      console.log(`${s.id}: "${s.text}" ${s.color} on ${s.background}: worst contrast ${worst.toFixed(2)}:1`);
      expect(s.text.length).toBeGreaterThan(0);
      expect(Number(s.opacity)).toBe(1);
      expect(worst).toBeGreaterThanOrEqual(4.5);
    }
    expect(site.browser.errors).toEqual([]);
    await page.close();
  });
});
