// How much a <skeg-viewer> has drawn: the fraction of its canvas (in its shadow root) whose
// pixels differ from the canvas's corner, the background, by more than 40 (sum over RGB).
import type { Page } from 'playwright-core';

/** The drawn fraction of the viewer `selector` names (0 to 1). */
export function viewerDrawnFraction(page: Page, selector = 'skeg-viewer'): Promise<number> {
  return page.evaluate((selector) => {
    const canvas = document.querySelector(selector)!.shadowRoot!.querySelector('canvas')!;
    const off = new OffscreenCanvas(canvas.width, canvas.height);
    const ctx = off.getContext('2d')!;
    ctx.drawImage(canvas, 0, 0);
    const d = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i]! - d[0]!) + Math.abs(d[i + 1]! - d[1]!) + Math.abs(d[i + 2]! - d[2]!) > 40) n++;
    return n / (d.length / 4);
  }, selector);
}
