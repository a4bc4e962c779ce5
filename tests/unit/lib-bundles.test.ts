// What the library build (dist-lib/, `bash scripts/build-lib.sh`) ships: no copy of lil-gui in
// any bundle (the module build imports it, only for createPanel; the element needs none), three
// once in each bundled build and never in the module build, types for every code entry of
// package.json "exports", and a package that can be published (not private, MIT LICENSE,
// CHANGELOG).
import { existsSync, readFileSync, readdirSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const LIB = join(ROOT, 'dist-lib');
const pkg = JSON.parse(readFileSync(join(ROOT, 'package.json'), 'utf8'));
const text = (path: string) => readFileSync(join(ROOT, path), 'utf8');

/** Strings found once in each library's own code (not in code that only imports it). */
const SIGNATURE = {
  lilGui: 'lil-gui-name-',
  three: 'Multiple instances of Three.js being imported',
};
const count = (haystack: string, needle: string) => haystack.split(needle).length - 1;

const moduleFiles = existsSync(LIB) ? readdirSync(LIB).filter((f) => f.endsWith('.js')) : [];

describe('the library bundles', () => {
  it('the signatures are found in the libraries themselves', () => {
    expect(count(text('node_modules/lil-gui/dist/lil-gui.esm.js'), SIGNATURE.lilGui)).toBe(1);
    expect(count(text('node_modules/three/build/three.core.js'), SIGNATURE.three)).toBe(1);
  });

  it('the module build bundles neither lil-gui nor three: it imports them', () => {
    expect(moduleFiles).toEqual(expect.arrayContaining(['skeg.js', 'skeg-viewer.js']));
    for (const file of moduleFiles) {
      const code = text(`dist-lib/${file}`);
      expect(count(code, SIGNATURE.lilGui), file).toBe(0);
      expect(count(code, SIGNATURE.three), file).toBe(0);
    }
    expect(text('dist-lib/skeg.js')).toMatch(/from "lil-gui"/);
  });

  it('the element imports no lil-gui; the standalone and inline builds hold three once and no lil-gui', () => {
    const element = text('dist-lib/skeg-viewer.js');
    const chunks = [...element.matchAll(/from "\.\/([^"]+)"/g)].map((m) => m[1]!);
    for (const file of ['skeg-viewer.js', ...chunks]) expect(text(`dist-lib/${file}`), file).not.toMatch(/from "lil-gui"/);
    // The standalone build is its entry and the chunks beside it (the export code and
    // glTF-Transform load on the first export); the inline build is one file.
    expect(readdirSync(join(LIB, 'inline')).filter((f) => f.endsWith('.js'))).toEqual(['skeg-viewer.js']);
    for (const dir of ['standalone', 'inline']) {
      const files = readdirSync(join(LIB, dir)).filter((f) => f.endsWith('.js'));
      const code = files.map((f) => text(`dist-lib/${dir}/${f}`)).join('\n');
      expect(count(code, SIGNATURE.lilGui), dir).toBe(0);
      expect(count(code, SIGNATURE.three), dir).toBe(1);
      expect(code, dir).not.toMatch(/from ?"(three|lil-gui|@gltf-transform\/core)"/);
    }
  });

  it('the element\'s first download holds no export code: glTF-Transform and the exporters load on the first export', () => {
    // The module build: what the element entry imports statically, chunk by chunk.
    const seen = new Set<string>();
    const visit = (file: string) => {
      if (seen.has(file)) return;
      seen.add(file);
      for (const m of text(`dist-lib/${file}`).matchAll(/from ?"\.\/([^"]+)"/g)) visit(m[1]!);
    };
    visit('skeg-viewer.js');
    const first = [...seen].map((f) => text(`dist-lib/${f}`)).join('\n');
    expect(first).not.toMatch(/from ?"@gltf-transform\/core"/);
    expect(first).toMatch(/import\("\.\/animation-export-[\w-]+\.js"\)/);
    // The standalone entry and what it imports statically hold no glTF-Transform ("glTF-Transform ${VERSION}", its generator).
    const standalone = new Set<string>();
    const visitStandalone = (file: string) => {
      if (standalone.has(file)) return;
      standalone.add(file);
      for (const m of text(`dist-lib/standalone/${file}`).matchAll(/from ?"\.\/([^"]+)"/g)) visitStandalone(m[1]!);
    };
    visitStandalone('skeg-viewer.js');
    const all = readdirSync(join(LIB, 'standalone')).filter((f) => f.endsWith('.js'));
    const lazy = all.filter((f) => !standalone.has(f));
    expect(lazy.length).toBeGreaterThanOrEqual(1);
    expect([...standalone].some((f) => text(`dist-lib/standalone/${f}`).includes('glTF-Transform'))).toBe(false);
    expect(lazy.some((f) => text(`dist-lib/standalone/${f}`).includes('glTF-Transform'))).toBe(true);
    const size = (files: Iterable<string>) => [...files].reduce((n, f) => n + readFileSync(join(LIB, 'standalone', f)).byteLength, 0);
    const gzip = (files: Iterable<string>) => [...files].reduce((n, f) => n + gzipSync(readFileSync(join(LIB, 'standalone', f)), { level: 9 }).byteLength, 0);
    console.log(`standalone: a page with one viewer downloads ${size(standalone)} B of JS (${gzip(standalone)} B gzipped) in ${standalone.size} files; on the first export ${size(lazy)} B more (${lazy.join(', ')})`);
    // Measured 828 301 B (215 705 gzipped); before the export code was split off and the
    // standalone build minified, 1 093 950 B in one file (gzip -9: 255 710).
    expect(size(standalone)).toBeLessThan(0.9e6);
    const inline = readFileSync(join(LIB, 'inline', 'skeg-viewer.js')).byteLength;
    console.log(`inline: one file of ${inline} B (the WASM and the export code in it)`);
    expect(inline).toBeLessThan(1.6e6); // measured 1 500 380 B (1 668 027 before the minifying)
  });
});

describe('the package', () => {
  it('has types for every code entry of "exports", and every file it names exists', () => {
    const entries = Object.entries(pkg.exports as Record<string, string | { types?: string; import: string }>);
    const code = entries.filter(([, t]) => (typeof t === 'string' ? t : t.import).endsWith('.js'));
    expect(code.map(([name]) => name)).toEqual(['.', './element', './standalone', './inline']);
    for (const [name, target] of code) {
      expect(typeof target, name).toBe('object');
      const { types, import: js } = target as { types: string; import: string };
      expect(existsSync(join(ROOT, js)), js).toBe(true);
      expect(existsSync(join(ROOT, types)), types).toBe(true);
    }
    expect(existsSync(join(ROOT, pkg.types))).toBe(true);
    // The inline entry's declarations do not leak its build-time virtual module.
    expect(text((pkg.exports['./inline'] as { types: string }).types)).not.toContain('virtual:');
  });

  it('can be published: not private, MIT LICENSE, a CHANGELOG with 0.1.0, three a peer dependency', () => {
    expect(pkg.private).toBeUndefined();
    expect(pkg.license).toBe('MIT');
    expect(text('LICENSE')).toMatch(/^MIT License\n\nCopyright \(c\) \d{4} the Skeg for the web authors\n/);
    expect(text('CHANGELOG.md')).toMatch(new RegExp(`^## \\[${pkg.version.replace(/\./g, '\\.')}\\] - \\d{4}-\\d{2}-\\d{2}$`, 'm'));
    expect(pkg.files).toEqual(expect.arrayContaining(['dist-lib', 'LICENSE', 'CHANGELOG.md', 'README.md']));
    expect(pkg.peerDependencies.three).toMatch(/^>=0\.\d+\.\d+/);
    expect(pkg.dependencies.three).toBeUndefined();
    // The repository is developed with a three of the peer range (its newest, tested by tests/e2e/package.test.ts).
    const low = Number(pkg.peerDependencies.three.match(/^>=0\.(\d+)/)[1]);
    expect(Number(pkg.devDependencies.three.split('.')[1])).toBeGreaterThanOrEqual(low);
  });
});
