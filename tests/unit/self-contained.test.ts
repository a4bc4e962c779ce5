// A clone stands on its own: no tracked file reaches outside the repository. Every relative
// path written in a tracked text file (`../x` in code, a Markdown link, a shell line) is
// resolved against that file's folder and must stay inside the repository; no absolute path
// names this machine's folders; the files the tests read (tests/assets/) are tracked, with
// their credits.
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { dirname, join, relative, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const TEXT = /\.(ts|mts|mjs|js|json|md|sh|py|rs|toml|html|css|yml|yaml|txt)$|^\.ci\/|(^|\/)\.gitignore$/;

/** The tracked files (git ls-files), as repository-relative paths. */
function trackedFiles(): string[] {
  const out = execFileSync('git', ['ls-files', '-z'], { cwd: ROOT, encoding: 'utf8', timeout: 30_000 });
  return out.split('\0').filter((f) => f.length > 0);
}

// Files whose relative paths are resolved from another folder than their own: vite.config.ts
// has `root: 'web'`.
const BASE: Record<string, string> = { 'vite.config.ts': 'web' };

/** Relative paths in `text` that climb out of `file`'s folder and out of the repository. */
function pathsOutside(file: string, text: string, root = ROOT): string[] {
  const found: string[] = [];
  const base = BASE[file] ?? dirname(file);
  // `../` runs, as written in code, Markdown links and shell lines.
  for (const m of text.matchAll(/(?<![\w.])((?:\.\.\/)+(?:\.\.(?![\w.]))?)([\w@.${}*/-]*)/g)) {
    const target = resolve(root, base, m[1]!);
    const rel = relative(root, target);
    if (rel.startsWith('..') || rel.startsWith(sep)) found.push(`${m[1]}${m[2]}`);
  }
  // The folders of the machine the repository was made on.
  for (const m of text.matchAll(/\/work\/(?:main|shared)\b[\w/.-]*/g)) found.push(m[0]);
  return found;
}

describe('the repository stands on its own', () => {
  it('no tracked file names a path outside the repository', () => {
    const files = trackedFiles().filter((f) => TEXT.test(f) && f !== 'package-lock.json');
    expect(files.length).toBeGreaterThan(250);
    const outside: string[] = [];
    for (const f of files) {
      const text = readFileSync(join(ROOT, f), 'utf8');
      for (const p of pathsOutside(f, text)) outside.push(`${f}: ${p}`);
    }
    expect(outside).toEqual([]);
  });

  it('the check finds a path that climbs out, and passes one that stays in', () => {
    // Written with `up(n)` so that this file itself holds no such path.
    const up = (n: number) => '../'.repeat(n);
    const machine = ['', 'work', 'shared', 'assets', 'Fox.glb'].join('/');
    expect(pathsOutside('tests/support/x.ts', `new URL('${up(3)}shared/assets/', import.meta.url)`)).toEqual([`${up(3)}shared/assets/`]);
    expect(pathsOutside('README.md', `see [the assets](${up(1)}shared/assets/README.md)`)).toEqual([`${up(1)}shared/assets/README.md`]);
    expect(pathsOutside('tests/support/x.ts', `new URL('${up(1)}assets/', import.meta.url)`)).toEqual([]);
    expect(pathsOutside('tests/e2e/x.ts', `new URL('${up(1)}..', import.meta.url)`)).toEqual([]);
    expect(pathsOutside('tests/e2e/x.ts', `new URL('${up(2)}..', import.meta.url)`)).toEqual([`${up(2)}..`]);
    expect(pathsOutside('rust/src/gait/tests.rs', `include_str!("${up(3)}public/characters/penguin.json")`)).toEqual([]);
    expect(pathsOutside('vite.config.ts', `publicDir: '${up(1)}public'`)).toEqual([]);
    expect(pathsOutside('scripts/a.sh', `cp ${machine} .`)).toEqual([machine]);
  });

  it('every environment switch read is named SKEG_* (or is a library’s own)', () => {
    // proptest reads these two itself; the test command sets the seed.
    const libraries = new Set(['PROPTEST_CASES', 'PROPTEST_RNG_SEED']);
    const read = /process\.env\.([A-Za-z_][\w]*)|process\.env\[['"]([\w]+)['"]\]|env::var(?:_os)?\("([\w]+)"\)/g;
    const found: string[] = [];
    for (const f of trackedFiles().filter((f) => /\.(ts|mts|mjs|js|rs)$/.test(f))) {
      for (const m of readFileSync(join(ROOT, f), 'utf8').matchAll(read)) {
        const name = m[1] ?? m[2] ?? m[3]!;
        if (!name.startsWith('SKEG_') && !libraries.has(name)) found.push(`${f}: ${name}`);
      }
    }
    expect(found).toEqual([]);
  });

  it('the rigged files the tests use are tracked in tests/assets/, each credited in its README', () => {
    const tracked = new Set(trackedFiles());
    const readme = readFileSync(join(ROOT, 'tests/assets/README.md'), 'utf8');
    for (const name of ['Fox.glb', 'RobotExpressive.glb']) {
      expect(tracked.has(`tests/assets/${name}`), name).toBe(true);
      const row = readme.split('\n').find((l) => l.startsWith(`| ${name} |`));
      expect(row, `${name}'s row in tests/assets/README.md`).toBeDefined();
      expect(row).toMatch(/CC0 1\.0|CC BY 4\.0/);
    }
    // The Fox's rigging and animation are CC BY 4.0: its credit names the author.
    expect(readme).toMatch(/Fox\.glb.*@tomkranis.*CC BY 4\.0/);
  });
});
