// The element's public types, compiled by tsc: tests/types/element-events.ts (typed events by
// the HTMLElementEventMap augmentation, reflected properties, `@ts-expect-error` on misuse)
// compiles clean, and a use of a wrong detail field is reported as an error by name.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const TSC = join(ROOT, 'node_modules/typescript/bin/tsc');

function tsc(project: string) {
  const run = spawnSync(process.execPath, [TSC, '-p', project], { cwd: ROOT, encoding: 'utf8', timeout: 120_000 });
  return { status: run.status, output: run.stdout + run.stderr };
}

describe('<skeg-viewer> types', () => {
  it('typed events and reflected properties compile; every @ts-expect-error is an error', () => {
    const { status, output } = tsc(join(ROOT, 'tests/types/tsconfig.json'));
    expect(output).toBe('');
    expect(status).toBe(0);
  });

  it('a wrong detail field or attribute value fails the compile with a message naming it', () => {
    const dir = mkdtempSync(join(tmpdir(), 'skeg-types-'));
    try {
      const element = join(ROOT, 'web/src/element.js').replace(/\\/g, '/');
      writeFileSync(join(dir, 'wrong.ts'), [
        `import type { SkegViewerElement } from '${element}';`,
        'declare const el: SkegViewerElement;',
        "el.addEventListener('skeg-step', (e) => e.detail.joint);",
        "el.addEventListener('skeg-drag-end', (e) => e.detail.steps);",
        "el.mode = 'fly';",
        '',
      ].join('\n'));
      writeFileSync(join(dir, 'tsconfig.json'), JSON.stringify({ extends: join(ROOT, 'tsconfig.json'), compilerOptions: { noEmit: true, types: [] }, include: ['wrong.ts'] }));
      const { status, output } = tsc(join(dir, 'tsconfig.json'));
      expect(status).not.toBe(0);
      expect(output).toContain("Property 'joint' does not exist on type 'SkegStepDetail'");
      expect(output).toContain("Property 'steps' does not exist on type 'SkegDragEdgeDetail'");
      expect(output).toContain(`Type '"fly"' is not assignable to type 'ViewerMode'`);
      expect(output.match(/error TS/g)).toHaveLength(3);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });
});
