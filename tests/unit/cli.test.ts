// The `skeg` command line: `skeg export` run in-process on the real character files (the written
// .glb passes glTF-Validator, the BVH parses), every failure a message and a non-zero exit; and
// the built command itself (bin/skeg.js → dist-lib/cli) run as a process, as `npx skeg` would.
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { BVHLoader } from 'three/addons/loaders/BVHLoader.js';
import { runCli, type CliIo } from '../../web/src/cli/run.js';
import { keyframesFileText } from '../../web/src/anim/keyframes-file.js';
import { Character } from '../../web/src/character.js';
import { validateGltf } from '../support/gltf-check.js';
import { loadSkeg } from '../support/wasm-node.js';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const PENGUIN = join(ROOT, 'public/characters/penguin.json');

/** An in-memory terminal and file system over the real files. */
function memoryIo(files: Record<string, string> = {}) {
  const written = new Map<string, Uint8Array | string>();
  const out: string[] = [];
  const err: string[] = [];
  const io: CliIo = {
    readText: (path) => files[path] ?? readFileSync(path, 'utf8'),
    writeFile: (path, data) => void written.set(path, data),
    out: (line) => void out.push(line),
    err: (line) => void err.push(line),
  };
  return { io, written, out, err };
}

beforeAll(loadSkeg);

describe('skeg export, in process', () => {
  it('the README example writes a valid skinned, animated .glb', async () => {
    const t = memoryIo();
    expect(await runCli(['export', PENGUIN, '--walk', '8', '--fps', '30', '-o', 'penguin.glb'], t.io, '0.1.0')).toBe(0);
    const glb = t.written.get('penguin.glb') as Uint8Array;
    const report = await validateGltf(glb);
    expect(report.messages).toEqual([]);
    expect(t.out[0]).toMatch(/^wrote penguin\.glb: [\d.]+ KiB, 'walk 8 steps' \d+ frames at 30 fps \([\d.]+ s\), 14 joints, a skinned body of \d+ vertices$/);
    expect(t.err).toEqual([]);
  });

  it('--compact writes a valid .glb under half the size', async () => {
    const t = memoryIo();
    expect(await runCli(['export', PENGUIN, '--walk', '8', '-o', 'float.glb'], t.io)).toBe(0);
    expect(await runCli(['export', PENGUIN, '--walk', '8', '--compact', '-o', 'small.glb'], t.io)).toBe(0);
    const small = t.written.get('small.glb') as Uint8Array;
    expect((await validateGltf(small)).messages).toEqual([]);
    // Measured: 0.455 of the float file for this walk.
    expect(small.byteLength / (t.written.get('float.glb') as Uint8Array).byteLength).toBeLessThan(0.5);
    expect(t.out[1]).toMatch(/^wrote small\.glb: [\d.]+ KiB, .*, a skinned body of \d+ vertices, compact$/);
  });

  it('keyframes, still and BVH', async () => {
    const c = Character.fromJSON(readFileSync(PENGUIN, 'utf8'));
    const first = Float32Array.from(c.rig.positions());
    c.rig.setGoal('flipperR', [-0.3, 0.7, 0.1]);
    c.rig.solve({ maxSteps: 100 });
    const keys = keyframesFileText([first, c.rig.positions()], c.rig.jointNames, 0.5);
    c.dispose();
    const t = memoryIo({ 'keys.json': keys });
    expect(await runCli(['export', PENGUIN, '--keyframes', 'keys.json', '-o', 'k.bvh'], t.io)).toBe(0);
    const { clip } = new BVHLoader().parse(t.written.get('k.bvh') as string);
    expect(clip.duration).toBeGreaterThan(0.45);
    expect(await runCli(['export', PENGUIN, '--still', '-o', 's.glb'], t.io)).toBe(0);
    expect((await validateGltf(t.written.get('s.glb') as Uint8Array)).errors).toBe(0);
  });

  it.each([
    [['export', 'missing.json'], 1, /^skeg: missing\.json: cannot read it: ENOENT/],
    [['export', 'bad.json'], 1, /^skeg: bad\.json: character file is not valid JSON/],
    [['export', PENGUIN, '--keyframes', 'keys.json'], 1, /^skeg: keys\.json: keyframe 0 lacks joints 'footL', 'footR', 'kneeL', 'kneeR', 'hip', …$/],
    [['export', 'still.json', '--walk', '2'], 1, /^skeg: still\.json: still has no gait in its file: it can be posed but not walked$/],
    [['export', PENGUIN, '--walk', '-3'], 2, /^skeg: Option '--walk' argument is ambiguous/],
    [['export'], 2, /^skeg: give the character file/],
  ])('%j exits %i with a message', async (argv, code, message) => {
    const penguin = JSON.parse(readFileSync(PENGUIN, 'utf8'));
    const { gait: _, ...still } = { ...penguin, name: 'still' };
    const t = memoryIo({ 'bad.json': '{"name": "x",', 'keys.json': '{"keyframes": [{}]}', 'still.json': JSON.stringify(still) });
    expect(await runCli(argv, t.io)).toBe(code);
    expect(t.err).toHaveLength(1);
    expect(t.err[0]).toMatch(message);
    expect(t.written.size).toBe(0);
  });
});

describe('the built command (bin/skeg.js)', () => {
  it('writes a file that validates, prints --help, and exits non-zero on a bad argument', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'skeg-cli-'));
    const out = join(dir, 'noseguy.glb');
    const stdout = execFileSync(process.execPath, [join(ROOT, 'bin/skeg.js'), 'export', join(ROOT, 'public/characters/noseguy.json'), '--walk', '4', '--in-place', '--compact', '-o', out], { encoding: 'utf8' });
    expect(stdout).toMatch(/^wrote .*noseguy\.glb: .*, compact\n$/);
    expect((await validateGltf(new Uint8Array(readFileSync(out)))).messages).toEqual([]);
    expect(execFileSync(process.execPath, [join(ROOT, 'bin/skeg.js'), '--help'], { encoding: 'utf8' })).toContain('skeg export <character.json> [options]');
    const bad = spawnSync(process.execPath, [join(ROOT, 'bin/skeg.js'), 'export', 'x.json', '--fps', 'fast'], { encoding: 'utf8' });
    expect(bad.status).toBe(2);
    expect(bad.stderr).toBe("skeg: --fps takes a number from 1 to 240, got 'fast'\n");
  });
});
