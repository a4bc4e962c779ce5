// Importing the library where there is no DOM (Node, server-side rendering) is harmless: every
// built entry of package.json "exports" (and the `skeg` command's module) is imported in a plain
// Node child process, with no HTMLElement, customElements, window or document, and must load,
// export its names and define nothing global. Needs `bash scripts/build-lib.sh` first.
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { describe, expect, it } from 'vitest';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const pkg = JSON.parse(readFileSync(join(ROOT, 'package.json'), 'utf8')) as { exports: Record<string, string | { import: string }> };

/** The JavaScript entries of "exports" (not the WASM file or the character documents). */
const ENTRIES = Object.entries(pkg.exports)
  .map(([name, target]) => [name, typeof target === 'string' ? target : target.import] as const)
  .filter(([, file]) => file.endsWith('.js'));

/** Imports `file` in a fresh Node process and prints what it exported and what it left global. */
function importInNode(file: string) {
  const script = `
    const before = new Set(Object.getOwnPropertyNames(globalThis));
    const m = await import(${JSON.stringify(pathToFileURL(file).href)});
    if (typeof m.defineSkegViewer === 'function') m.defineSkegViewer('skeg-ssr-check');
    const added = Object.getOwnPropertyNames(globalThis).filter((k) => !before.has(k));
    console.log(JSON.stringify({ exports: Object.keys(m), added, dom: [typeof window, typeof document, typeof HTMLElement, typeof customElements] }));
  `;
  const run = spawnSync(process.execPath, ['--input-type=module', '-e', script], { cwd: ROOT, encoding: 'utf8', timeout: 60_000 });
  const last = run.stdout.trim().split('\n').pop() ?? '';
  return { status: run.status, stderr: run.stderr, report: run.status === 0 ? (JSON.parse(last) as { exports: string[]; added: string[]; dom: string[] }) : null };
}

describe('the library where there is no DOM', () => {
  it('lists the entries to check (package.json exports: ., ./element, ./standalone, ./inline)', () => {
    expect(ENTRIES.map(([name]) => name)).toEqual(expect.arrayContaining(['.', './element', './standalone', './inline']));
  });

  it.each([...ENTRIES, ['skeg (command line)', './dist-lib/cli/skeg.js'] as const])('imports %s (%s) in plain Node with exit 0 and no error', (_name, file) => {
    const path = join(ROOT, file);
    expect(existsSync(path), `${file} is missing: run bash scripts/build-lib.sh`).toBe(true);
    const { status, stderr, report } = importInNode(path);
    expect(stderr).toBe('');
    expect(status).toBe(0);
    expect(report!.dom).toEqual(['undefined', 'undefined', 'undefined', 'undefined']);
    // Nothing global appears (no window or customElements stand-in leaks into the server).
    expect(report!.added).toEqual([]);
    if (!file.includes('cli')) {
      expect(report!.exports).toEqual(expect.arrayContaining(['SkegViewerElement', 'defineSkegViewer']));
    }
  });

  it('the check itself fails on a module that touches customElements at import time', () => {
    const run = spawnSync(process.execPath, ['--input-type=module', '-e', "customElements.define('x-y', class {});"], { encoding: 'utf8', timeout: 60_000 });
    expect(run.status).not.toBe(0);
    expect(run.stderr).toContain('ReferenceError: customElements is not defined');
  });
});
