// The app's frame-time split (IK, mesh, render) measured in headless Chromium on the built site
// (dist/): each character walking, and the penguin's skeleton dragged in interactive mode.
// Rendering here is SwiftShader (software WebGL on the CPU), so the render column is an upper
// bound far above a GPU's; IK and mesh are the WASM work that any machine pays.
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { launch } from '../tests/support/browser.js';
import { serveStatic } from '../tests/support/static-server.js';
import { table } from './stats.js';
import type { BenchSection } from './run.js';

const DIST = fileURLToPath(new URL('../dist', import.meta.url));

export default async function run(): Promise<BenchSection> {
  if (!existsSync(DIST)) return { title: 'App frame time in Chromium', markdown: 'skipped: run `npx vite build` first (dist/ missing).' };
  const server = await serveStatic(DIST, '/');
  const browser = await launch();
  const rows: (string | number)[][] = [];
  try {
    for (const [character, mode] of [['penguin', 'walk'], ['barbapapa', 'walk'], ['noseguy', 'walk'], ['penguin', 'interactive']] as const) {
      const page = await browser.newPage(960, 640);
      // tsx (esbuild keepNames) wraps named functions in __name(); the page has no such helper.
      await page.addInitScript('globalThis.__name = (f) => f;');
      await page.goto(`${server.url}?character=${character}&mode=${mode}`);
      await page.waitForFunction(() => window.skeg?.ready === true && window.skeg.viewer.character !== null);
      const t = await page.evaluate((mode) => {
        const v = window.skeg!.viewer;
        v.stop();
        const c = v.character!;
        let goal = -1;
        if (mode === 'walk') c.setWalking(true);
        else goal = c.rig.setGoal('flipperL', c.rig.jointPosition('flipperL'));
        const ik: number[] = [];
        const mesh: number[] = [];
        const frame: number[] = [];
        const gl = v.stage.renderer.getContext();
        const pixel = new Uint8Array(4);
        for (let f = 0; f < 90; f++) {
          if (goal >= 0) {
            const p = c.rig.jointPosition('flipperL');
            c.rig.setGoalTarget(goal, [p[0] + 0.004 * Math.cos(f / 9), p[1] + 0.004 * Math.sin(f / 9), p[2]]);
          }
          const before = { ...v.times };
          const t0 = performance.now();
          v.update(1 / 60);
          gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel); // wait for the GPU work
          frame.push(performance.now() - t0);
          // times are moving averages; recover this frame's values from the update rule (α = 0.1).
          const a = 0.1;
          ik.push((v.times.ik - (1 - a) * before.ik) / a);
          mesh.push((v.times.mesh - (1 - a) * before.mesh) / a);
        }
        // Means, not medians: the page's clock ticks in 0.1 ms steps, and sub-tick costs only
        // show in the average.
        const mean = (x: number[]) => x.slice(20).reduce((p, q) => p + q, 0) / (x.length - 20);
        const total = mean(frame);
        return { ik: mean(ik), mesh: mean(mesh), render: total - mean(ik) - mean(mesh), total, triangles: v.times.triangles };
      }, mode);
      rows.push([character, mode, t.ik.toFixed(3), t.mesh.toFixed(2), t.render.toFixed(1), t.total.toFixed(1), t.triangles]);
      await page.close();
    }
  } finally {
    await browser.close();
    await server.close();
  }
  return {
    title: 'App frame time in Chromium (headless, SwiftShader)',
    markdown:
      table(['character', 'mode', 'IK ms', 'mesh ms', 'render ms (software GL)', 'frame ms', 'triangles'], rows) +
      '\n\nMeans over 70 frames after 20 of warm-up, 960×640, each frame waited for (readPixels). IK = gait tick or drag solve (WASM); mesh = place + polygonise + copy into the attributes; render = the rest of the frame: the three.js draw with shadows on SwiftShader (CPU), which a GPU does in a small fraction of that.',
  };
}
