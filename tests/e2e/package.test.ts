// The package as a user gets it: `npm pack` of the repository (after `bash scripts/build-lib.sh`),
// installed into a fresh Vite + TypeScript app written in a temp folder outside the repository,
// type-checked there (`tsc --noEmit`, skipLibCheck off: the shipped .d.ts must hold, the typed
// event must type-check), built with `vite build`, served on 127.0.0.1 and opened in Chromium,
// where a <skeg-viewer> must draw and walk. Run against the oldest and the newest three.js of
// the peer range, pinned as the dev dependencies `three-oldest` and `three-newest` (npm
// aliases, in the lockfile, so the root install has put them in npm's cache and the same
// commit tests the same versions offline; `bash scripts/bump-three.sh` moves the newest).
import { execFileSync, spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { launch, OUTPUT_DIR, type Browser } from '../support/browser.js';
import { serveStatic } from '../support/static-server.js';
import { ASSETS } from '../support/gltf-assets.js';
import { viewerDrawnFraction } from '../support/viewer-pixels.js';

const REPO = fileURLToPath(new URL('../..', import.meta.url));
const pkg = JSON.parse(readFileSync(join(REPO, 'package.json'), 'utf8'));
const devVersion = (name: string) => (pkg.devDependencies[name] as string).replace(/^[~^]/, '');
const WORK = mkdtempSync(join(tmpdir(), 'skeg-consumer-'));
let tarball = '';
let browser: Browser;

function run(command: string, args: string[], cwd: string): string {
  try {
    return execFileSync(command, args, { cwd, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], timeout: 180_000, env: { ...process.env, npm_config_update_notifier: 'false' } });
  } catch (e) {
    const err = e as { stdout?: string; stderr?: string; message: string };
    throw new Error(`${command} ${args.join(' ')} failed in ${cwd}:\n${err.stdout ?? ''}\n${err.stderr ?? err.message}`);
  }
}

/** Runs `command` and returns everything it printed, stdout then stderr (warnings go there). */
function runAll(command: string, args: string[], cwd: string): string {
  const r = spawnSync(command, args, { cwd, encoding: 'utf8', timeout: 180_000, env: { ...process.env, npm_config_update_notifier: 'false' } });
  if (r.status !== 0) throw new Error(`${command} ${args.join(' ')} failed in ${cwd} (status ${r.status}):\n${r.stdout}\n${r.stderr}`);
  return `${r.stdout}\n${r.stderr}`;
}

/**
 * The JS and WASM a page of the app's build downloads before any export or glTF import: the
 * entry script of dist/index.html and every chunk it imports statically (not `import()`).
 */
function initialDownload(dir: string): { js: number; wasm: number; files: string[] } {
  const dist = join(dir, 'dist');
  const html = readFileSync(join(dist, 'index.html'), 'utf8');
  const entry = /<script type="module"[^>]*src="\/?([^"]+)"/.exec(html)?.[1];
  if (!entry) throw new Error('no module script in dist/index.html');
  const seen = new Set<string>();
  const visit = (file: string) => {
    if (seen.has(file)) return;
    seen.add(file);
    const code = readFileSync(join(dist, file), 'utf8');
    for (const m of code.matchAll(/(?:^|[;}\s])import\s*(?:[^'"()]*?from\s*)?["']\.\/([^"']+\.js)["']/g)) visit(join(file, '..', m[1]!).replace(/^\.\//, ''));
  };
  visit(entry);
  const files = [...seen];
  const js = files.reduce((n, f) => n + statSync(join(dist, f)).size, 0);
  const wasm = readdirSync(join(dist, 'assets')).filter((f) => f.endsWith('.wasm')).reduce((n, f) => n + statSync(join(dist, 'assets', f)).size, 0);
  return { js, wasm, files };
}

/** The three.js version pinned by dev dependency `alias` (`npm:three@x.y.z`). */
function pinnedThree(alias: 'three-oldest' | 'three-newest'): string {
  const spec = pkg.devDependencies[alias] as string | undefined;
  const version = /^npm:three@(\d+\.\d+\.\d+)$/.exec(spec ?? '')?.[1];
  if (!version) throw new Error(`package.json's devDependencies.${alias} must be npm:three@x.y.z, got ${spec}`);
  return version;
}

/** `version`'s minor number, and the peer range's lowest (`>=0.N.0`). */
const minor = (version: string) => Number(version.split('.')[1]);
const peerMinimum = () => minor(/^>=(\d+\.\d+\.\d+)$/.exec(pkg.peerDependencies.three)![1]!);

const MAIN_TS = `
import 'skeg/element';
import type { SkegViewerElement } from 'skeg/element';
import { REVISION } from 'three';

const el = document.querySelector('skeg-viewer') as SkegViewerElement;
const steps: number[] = [];
el.addEventListener('skeg-step', (e) => steps.push(e.detail.steps));
// @ts-expect-error a step's detail has no joint
el.addEventListener('skeg-step', (e) => e.detail.joint);
el.mode = 'walk';
Object.assign(window, { steps, threeRevision: REVISION });
`;

const INDEX_HTML = `<!doctype html>
<html lang="en">
  <head><meta charset="utf-8" /><title>A consumer of skeg</title><link rel="icon" href="data:," /></head>
  <body>
    <skeg-viewer character="penguin" resolution="32" style="width: 480px; height: 360px"></skeg-viewer>
    <script type="module" src="./main.ts"></script>
  </body>
</html>
`;

const TSCONFIG = {
  compilerOptions: {
    target: 'ES2022', module: 'ESNext', moduleResolution: 'Bundler', lib: ['ES2023', 'DOM', 'DOM.Iterable'],
    strict: true, noEmit: true, skipLibCheck: false, types: [],
  },
  include: ['main.ts'],
};

/** Writes a fresh Vite + TypeScript app using the tarball and `three@three`, and installs it. */
function createApp(name: string, three: string, withTypes: boolean): string {
  const dir = join(WORK, name);
  mkdirSync(dir);
  const devDependencies: Record<string, string> = { vite: devVersion('vite') };
  if (withTypes) Object.assign(devDependencies, { typescript: devVersion('typescript'), '@types/three': devVersion('@types/three') });
  writeFileSync(join(dir, 'package.json'), JSON.stringify({ name: `skeg-consumer-${name}`, private: true, type: 'module', dependencies: { skeg: `file:${tarball}`, three }, devDependencies }, null, 2));
  writeFileSync(join(dir, 'index.html'), INDEX_HTML);
  writeFileSync(join(dir, 'main.ts'), MAIN_TS);
  writeFileSync(join(dir, 'tsconfig.json'), JSON.stringify(TSCONFIG, null, 2));
  // A rigged glTF made by others, served by the app: GLTFLoader and skinning with this three.
  mkdirSync(join(dir, 'public'));
  copyFileSync(fileURLToPath(new URL('Fox.glb', ASSETS)), join(dir, 'public/Fox.glb'));
  run('npm', ['install', '--no-audit', '--no-fund', '--prefer-offline', '--loglevel', 'error'], dir);
  return dir;
}

/** Serves the app's build and checks a viewer draws, walks and shows a glTF; returns what the page saw. */
async function showInChromium(dir: string, shot: string) {
  const server = await serveStatic(join(dir, 'dist'), '/');
  const page = await browser.newPage(640, 480);
  try {
    await page.goto(server.url, { waitUntil: 'load' });
    await page.waitForFunction(() => (document.querySelector('skeg-viewer') as any)?.viewerInstance?.frames > 3, null, { timeout: 60_000 });
    const drawn = await viewerDrawnFraction(page);
    await page.evaluate(() => (document.querySelector('skeg-viewer') as any).step());
    await page.waitForFunction(() => (window as any).steps.length > 0, null, { timeout: 60_000 });
    await page.screenshot({ path: join(OUTPUT_DIR, shot) });
    const seen = await page.evaluate(() => ({
      frames: (document.querySelector('skeg-viewer') as any).viewerInstance.frames as number,
      steps: (window as any).steps as number[],
      revision: (window as any).threeRevision as string,
      character: (document.querySelector('skeg-viewer') as any).character.name as string,
    }));
    // The Fox, loaded by the src attribute: the file's own skinned meshes, posed by Skeg.
    const fox = await page.evaluate(
      () =>
        new Promise<string>((resolve) => {
          const el = document.querySelector('skeg-viewer') as any;
          el.addEventListener('skeg-ready', (e: CustomEvent) => resolve(e.detail.character), { once: true });
          el.addEventListener('skeg-error', (e: CustomEvent) => resolve(`error: ${e.detail.message}`), { once: true });
          el.src = 'Fox.glb';
        }),
    );
    await page.waitForFunction((f) => (document.querySelector('skeg-viewer') as any).viewerInstance.frames > f + 3, seen.frames, { timeout: 60_000 });
    const foxDrawn = await viewerDrawnFraction(page);
    await page.screenshot({ path: join(OUTPUT_DIR, shot.replace('.png', '-fox.png')) });
    return { ...seen, drawn, fox, foxDrawn };
  } finally {
    await page.close();
    await server.close();
  }
}

/** The page ran `three` and showed the penguin drawn and walking, then the Fox, with no error. */
function expectShown(seen: Awaited<ReturnType<typeof showInChromium>>, three: string): void {
  expect(seen.revision).toBe(three.split('.')[1]);
  expect(seen.character).toBe('penguin');
  expect(seen.frames).toBeGreaterThan(3);
  expect(seen.drawn).toBeGreaterThan(0.05);
  expect(seen.steps).toContain(1);
  expect(seen.fox).not.toMatch(/^error/);
  expect(seen.foxDrawn).toBeGreaterThan(0.01);
  expect(browser.errors).toEqual([]);
}

beforeAll(() => {
  if (!existsSync(join(REPO, 'dist-lib/skeg-viewer.js'))) throw new Error('dist-lib/ is not built: run bash scripts/build-lib.sh first');
  tarball = join(WORK, run('npm', ['pack', '--pack-destination', WORK, '--loglevel', 'error'], REPO).trim().split('\n').pop()!);
  return launch().then((b) => void (browser = b));
});

afterAll(async () => {
  await browser?.close();
  rmSync(WORK, { recursive: true, force: true });
});

describe('the npm package in a fresh Vite + TypeScript app', () => {
  it('packs what an app needs: the entries, their types, the WASM, LICENSE and CHANGELOG', () => {
    const files = run('tar', ['-tzf', tarball], WORK).split('\n');
    for (const [entry, target] of Object.entries(pkg.exports as Record<string, string | { types: string; import: string }>)) {
      if (typeof target === 'string') {
        if (!target.includes('*')) expect(files, entry).toContain(`package/${target.slice(2)}`);
        continue;
      }
      expect(files, `${entry} import`).toContain(`package/${target.import.slice(2)}`);
      expect(files, `${entry} types`).toContain(`package/${target.types.slice(2)}`);
    }
    expect(files).toEqual(expect.arrayContaining(['package/LICENSE', 'package/CHANGELOG.md', 'package/README.md', 'package/dist-lib/skeg_bg.wasm', 'package/public/characters/penguin.json']));
    expect(files.filter((f) => f.startsWith('package/tests/') || f.startsWith('package/rust/src/'))).toEqual([]);
    // No source maps (they were 1.3 MB of the 5.6 MB unpacked); sizes as BENCHMARKS.md "Package" says.
    expect(files.filter((f) => f.endsWith('.map'))).toEqual([]);
    const unpacked = run('tar', ['-tvzf', tarball], WORK).split('\n').filter(Boolean).reduce((n, l) => n + Number(l.trim().split(/\s+/)[2]), 0);
    const packed = statSync(tarball).size;
    console.log(`npm pack: ${packed} B packed, ${unpacked} B unpacked, ${files.filter(Boolean).length} files`);
    expect(packed).toBeLessThan(1.45e6);
    expect(unpacked).toBeLessThan(4.4e6);
  });

  it('tests the ends of the peer range: the oldest pinned is its lowest, the newest the dev build', () => {
    expect(pinnedThree('three-oldest')).toBe(/^>=(.*)$/.exec(pkg.peerDependencies.three)![1]);
    expect(minor(pinnedThree('three-newest'))).toBeGreaterThanOrEqual(peerMinimum());
    // The library is built and type-checked against the newest pinned three.
    expect(pkg.devDependencies.three).toBe(pinnedThree('three-newest'));
  });

  it('type-checks, builds and shows a walking viewer and a rigged glTF with the newest three of the range', async () => {
    const newest = pinnedThree('three-newest');
    const dir = createApp('newest', newest, true);
    run(process.execPath, [join(dir, 'node_modules/typescript/bin/tsc'), '--noEmit', '-p', dir], dir);
    const log = runAll(process.execPath, [join(dir, 'node_modules/vite/bin/vite.js'), 'build', '--logLevel', 'warn'], dir);
    // What a page with one viewer downloads first; glTF-Transform and the export code come with
    // the first export (measured: see BENCHMARKS.md, "Package").
    const first = initialDownload(dir);
    const lazy = readdirSync(join(dir, 'dist/assets')).filter((f) => f.endsWith('.js') && !first.files.includes(`assets/${f}`));
    console.log(`consumer app (three ${newest}): the page downloads ${first.js} B of JS in ${first.files.length} file(s) and ${first.wasm} B of WASM; on demand: ${lazy.join(', ')}`);
    // A consumer's build says nothing: no warning (before, glTF-Transform's node:fs and node:path,
    // imported by the element's export code, were "externalized for browser compatibility").
    // Vite's own size note on the app's chunk (three.js alone is most of 500 kB) is the app's to
    // tune (build.chunkSizeWarningLimit), not the package's: it is the one line let through.
    const size = /chunks are larger than 500 kB|builtin:vite-reporter|chunkSizeWarningLimit/;
    expect(log.split('\n').filter((l) => /warn|externalized|\(!\)|\[plugin/i.test(l) && !size.test(l))).toEqual([]);
    // The WASM file is found and emitted by the app's bundler (new URL('skeg_bg.wasm', import.meta.url)).
    expect(readdirSync(join(dir, 'dist/assets')).filter((f) => f.endsWith('.wasm'))).toHaveLength(1);
    expect(first.files.some((f) => readFileSync(join(dir, 'dist', f), 'utf8').includes('glTF-Transform'))).toBe(false); // its asset generator string: glTF-Transform is not in the first download
    expect(lazy.length).toBeGreaterThanOrEqual(1);
    expectShown(await showInChromium(dir, 'package-consumer-newest-three.png'), newest);
  });

  it('builds and shows a walking viewer and a rigged glTF with the oldest three of the range', async () => {
    const oldest = pinnedThree('three-oldest');
    const dir = createApp('oldest', oldest, false);
    run(process.execPath, [join(dir, 'node_modules/vite/bin/vite.js'), 'build', '--logLevel', 'error'], dir);
    expectShown(await showInChromium(dir, 'package-consumer-oldest-three.png'), oldest);
  });
});
