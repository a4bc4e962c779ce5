// Which WASM build ships: the release module (rust/pkg, `npm run build:wasm`) is the simd128 one
// and carries no test hook; the hooks live only in the test build (rust/pkg-test,
// `npm run build:wasm:test`, the `test-hooks` cargo feature), checked here too so that the
// "no hook" assertions look for a name that exists.
import binaryen from 'binaryen';
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { Body } from '../../web/src/body.js';
import { loadSkeg, WASM_PATH } from '../support/wasm-node.js';

beforeAll(loadSkeg);

const pkg = (dir: string, file: string) => new URL(`../../rust/${dir}/${file}`, import.meta.url);
const HOOK = /debugPanic|debug_panic/i;

/** Export names of a module's bytes, as the host sees them. */
function exportNames(bytes: BufferSource): string[] {
  return WebAssembly.Module.exports(new WebAssembly.Module(bytes)).map((e) => e.name);
}

describe('the release module', () => {
  it('is the simd128 build: v128 instructions in its code, and it says so', () => {
    const bytes = readFileSync(WASM_PATH);
    expect(WebAssembly.validate(bytes)).toBe(true);
    const module = binaryen.readBinary(bytes);
    const text = module.emitText();
    module.dispose();
    // glam's Vec3A / Vec4 and the mesher's 4-lane kernels: thousands of v128 instructions.
    const simd = text.match(/\b(v128|f32x4|i32x4)\.[a-z_]+/g) ?? [];
    console.log(`release module: ${bytes.length} bytes, ${simd.length} simd128 instructions`);
    expect(simd.length).toBeGreaterThan(1000); // measured 2481
    expect(new Set(simd)).toContain('f32x4.mul');
    expect(Body.simd).toBe(true);
  });

  it('has no test hook in its exports, its JS glue or its .d.ts; the test build has them', () => {
    const release = exportNames(readFileSync(WASM_PATH));
    expect(release.length).toBeGreaterThan(100);
    expect(release.filter((n) => HOOK.test(n))).toEqual([]);
    for (const file of ['skeg.js', 'skeg.d.ts', 'skeg_bg.wasm.d.ts']) {
      expect(readFileSync(pkg('pkg', file), 'utf8'), `rust/pkg/${file}`).not.toMatch(HOOK);
    }
    const test = exportNames(readFileSync(pkg('pkg-test', 'skeg_bg.wasm')));
    expect(test.filter((n) => HOOK.test(n)).sort()).toEqual(['debugPanic', 'rawrig_debugPanic']);
    expect(readFileSync(pkg('pkg-test', 'skeg.d.ts'), 'utf8')).toMatch(/debugPanic\(message: string\): void/);
    // Apart from the hooks, the two builds export the same names.
    expect(test.filter((n) => !HOOK.test(n))).toEqual(release);
  });
});
