// The `skeg` command line: `skeg export` run in-process on the real character files (the written
// .glb passes glTF-Validator, the BVH parses), every failure a message and a non-zero exit; and
// the built command itself (bin/skeg.js → dist-lib/cli) run as a process, as `npx skeg` would.
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it, onTestFinished } from 'vitest';
import { BVHLoader } from 'three/addons/loaders/BVHLoader.js';
import { runCli, type CliIo } from '../../web/src/cli/run.js';
import { keyframesFileText } from '../../web/src/anim/keyframes-file.js';
import { Character } from '../../web/src/character.js';
import { validateGltf } from '../support/gltf-check.js';
import { gltfLoader } from '../../web/src/gltf/load.js';
import { asGltfText, withTwoBuffers } from '../support/gltf-text.js';
import { importedCharacter } from '../../web/src/gltf/imported-character.js';
import { ASSETS, assetBytes, loadAsset, loadGltfBytes } from '../support/gltf-assets.js';
import { loadSkeg } from '../support/wasm-node.js';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
/** Bytes that are neither a .glb nor JSON (invalid UTF-8). */
const NOISE = '\u00ff\u00fe garbage \u0000\u0001';
const PENGUIN = join(ROOT, 'public/characters/penguin.json');

/** An in-memory terminal and file system over the real files. */
function memoryIo(files: Record<string, string> = {}) {
  const written = new Map<string, Uint8Array | string>();
  const out: string[] = [];
  const err: string[] = [];
  const io: CliIo = {
    readText: (path) => files[path] ?? readFileSync(path, 'utf8'),
    readBytes: (path) => files[path] === undefined ? readFileSync(path) : new TextEncoder().encode(files[path]),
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

/** Asset `name` of the shared glTF files, as a path. */
const asset = (name: string) => fileURLToPath(new URL(name, ASSETS));

/** The clip names of a written .glb, as three.js reads them. */
async function clipNames(glb: Uint8Array): Promise<string[]> {
  const gltf = await gltfLoader().parseAsync(glb.slice().buffer, '');
  return gltf.animations.map((a) => a.name);
}

describe('skeg export of a rigged glTF made elsewhere', () => {
  it('RobotExpressive.glb --walk 4: the file itself with the walk added to its clips, valid', async () => {
    const t = memoryIo();
    expect(await runCli(['export', asset('RobotExpressive.glb'), '--walk', '4', '-o', 'robot-walk.glb'], t.io)).toBe(0);
    expect(t.err).toEqual([]);
    expect(t.out[0]).toMatch(/^wrote robot-walk\.glb: [\d.]+ KiB, 'walk 4 steps' \d+ frames at 30 fps \([\d.]+ s\), 52 joints, the file's own 14 clips kept$/);
    const glb = t.written.get('robot-walk.glb') as Uint8Array;
    expect((await validateGltf(glb)).messages).toEqual([]);
    const clips = await clipNames(glb);
    expect(clips).toHaveLength(15);
    expect(clips.at(-1)).toBe('walk 4 steps');
    expect(clips).toContain('Walking');
  });

  it('Fox.glb: keyframes, still and BVH; and as a .gltf with embedded data, the default output name', async () => {
    const { document } = importedCharacter(await loadAsset('Fox.glb', { fitHeight: 1.2 }));
    const c = Character.fromJSON(document);
    const first = Float32Array.from(c.rig.positions());
    const p = c.rig.jointPosition('b_LeftHand_011');
    c.rig.setGoal('b_LeftHand_011', [p[0], p[1] + 0.2, p[2]]);
    c.rig.solve({ maxSteps: 100 });
    const keys = keyframesFileText([first, c.rig.positions()], c.rig.jointNames, 0.5);
    c.dispose();
    const fox = asset('Fox.glb');
    const t = memoryIo({ 'keys.json': keys, 'Fox.gltf': await asGltfText(assetBytes('Fox.glb')) });
    expect(await runCli(['export', fox, '--keyframes', 'keys.json', '-o', 'k.glb'], t.io)).toBe(0);
    const own = ['Survey', 'Walk', 'Run'];
    expect((await validateGltf(t.written.get('k.glb') as Uint8Array)).messages).toEqual([]);
    expect(await clipNames(t.written.get('k.glb') as Uint8Array)).toEqual([...own, 'keyframes']);
    expect(await runCli(['export', fox, '--still', '-o', 's.glb'], t.io)).toBe(0);
    expect(await clipNames(t.written.get('s.glb') as Uint8Array)).toEqual([...own, 'pose']);
    expect(await runCli(['export', fox, '--walk', '2', '-o', 'fox.bvh'], t.io)).toBe(0);
    const bvh = new BVHLoader().parse(t.written.get('fox.bvh') as string);
    expect(bvh.skeleton.bones.length).toBeGreaterThanOrEqual(23);
    expect(bvh.clip.duration).toBeGreaterThan(1);
    expect(await runCli(['export', 'Fox.gltf', '--walk', '2'], t.io)).toBe(0);
    const fromText = t.written.get('Fox-skeg.glb') as Uint8Array;
    expect((await validateGltf(fromText)).messages).toEqual([]);
    expect(await clipNames(fromText)).toEqual([...own, 'walk 2 steps']);
    expect(t.err).toEqual([]);
  });

  it.each([
    [['export', 'missing.glb'], /^skeg: missing\.glb: cannot read it: ENOENT/],
    [['export', 'text.glb'], /^skeg: text\.glb: it is neither a \.glb nor a \.gltf \(JSON\) file$/],
    [['export', 'outside.gltf'], /^skeg: outside\.gltf: buffer 0 is in another file \('fox\.bin'\): load a \.glb, or a \.gltf with embedded buffers$/],
    [['export', 'empty.glb'], /^skeg: empty\.glb: the file is empty$/],
    [['export', 'noise.gltf'], /^skeg: noise\.gltf: it is neither a \.glb nor a \.gltf \(JSON\) file$/],
    [['export', 'broken.gltf'], /^skeg: broken\.gltf: it is not a glTF file \(a \.glb, or \.gltf JSON\): its JSON is broken \([^"]*\)$/],
    [['export', 'Fox.glb', '--keyframes', 'keys.json'], /^skeg: keys\.json: keyframe 0 lacks joints /],
  ])('%j exits 1 with a message and writes nothing', async (argv, message) => {
    const t = memoryIo({ 'text.glb': 'not a glTF at all', 'outside.gltf': '{"asset": {"version": "2.0"}, "buffers": [{"uri": "fox.bin", "byteLength": 8}]}', 'keys.json': '{"keyframes": [{}]}', 'empty.glb': '', 'noise.gltf': NOISE, 'broken.gltf': '{"asset": {"version": "2.0"}, "nodes": [\u0001 garbage' });
    const args = argv.map((w) => (w === 'Fox.glb' ? asset(w) : w));
    expect(await runCli(args, t.io)).toBe(1);
    expect(t.err).toHaveLength(1);
    expect(t.err[0]).toMatch(message);
    expect(t.written.size).toBe(0);
  });
});

/** A child process's bound: the longest one here (the robot's walk) takes about 2 s. */
const CHILD_TIMEOUT = 60_000;

describe('one reader for the app and the command line', () => {
  it('a .gltf with two embedded buffers is read by both (before, the command line said "GLB must have 0–1 buffers")', async () => {
    const text = withTwoBuffers(await asGltfText(assetBytes('Fox.glb')));
    expect((JSON.parse(text) as { buffers: unknown[] }).buffers).toHaveLength(2);
    const t = memoryIo({ 'Fox2.gltf': text });
    expect(await runCli(['export', 'Fox2.gltf', '--walk', '2'], t.io)).toBe(0);
    expect(t.err).toEqual([]);
    const out = t.written.get('Fox2-skeg.glb') as Uint8Array;
    expect((await validateGltf(out)).messages).toEqual([]);
    expect(await clipNames(out)).toEqual(['Survey', 'Walk', 'Run', 'walk 2 steps']);
    // The app's loader reads the same file to the same rig.
    const app = await loadGltfBytes(new TextEncoder().encode(text).buffer as ArrayBuffer, 'Fox2.gltf');
    expect(app.rig.skeleton.joints.length).toBe((await loadAsset('Fox.glb')).rig.skeleton.joints.length);
  });

  it.each([['empty.glb', new Uint8Array(0)], ['noise.gltf', new TextEncoder().encode(NOISE)], ['noise.glb', Uint8Array.from({ length: 64 }, (_, i) => (i * 37 + 200) & 255)]])('%s: the same message from the app\'s loader and the command line', async (name, bytes) => {
    const fromApp = await loadGltfBytes(bytes.slice().buffer, name).then(() => 'read', (e: Error) => e.message);
    const t = memoryIo();
    t.io.readBytes = () => bytes;
    expect(await runCli(['export', name], t.io)).toBe(1);
    expect(t.err).toEqual([`skeg: ${fromApp}`]);
    expect(fromApp).toMatch(new RegExp(`^${name.replace('.', '\\.')}: (the file is empty|it is neither a \\.glb nor a \\.gltf \\(JSON\\) file)$`));
  });
});

describe('the built command (bin/skeg.js)', () => {
  it('writes a file that validates, prints --help, and exits non-zero on a bad argument', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'skeg-cli-'));
    onTestFinished(() => rmSync(dir, { recursive: true, force: true }));
    const out = join(dir, 'noseguy.glb');
    const stdout = execFileSync(process.execPath, [join(ROOT, 'bin/skeg.js'), 'export', join(ROOT, 'public/characters/noseguy.json'), '--walk', '4', '--in-place', '--compact', '-o', out], { encoding: 'utf8', timeout: CHILD_TIMEOUT });
    expect(stdout).toMatch(/^wrote .*noseguy\.glb: .*, compact\n$/);
    expect((await validateGltf(new Uint8Array(readFileSync(out)))).messages).toEqual([]);
    // A rigged .glb made elsewhere, read in Node by the bundled command (no DOM).
    const robot = join(dir, 'robot-walk.glb');
    expect(execFileSync(process.execPath, [join(ROOT, 'bin/skeg.js'), 'export', asset('RobotExpressive.glb'), '--walk', '2', '-o', robot], { encoding: 'utf8', timeout: CHILD_TIMEOUT })).toMatch(/^wrote .*robot-walk\.glb: .*'walk 2 steps'.*, the file's own 14 clips kept\n$/);
    expect((await validateGltf(new Uint8Array(readFileSync(robot)))).messages).toEqual([]);
    expect(execFileSync(process.execPath, [join(ROOT, 'bin/skeg.js'), '--help'], { encoding: 'utf8', timeout: CHILD_TIMEOUT })).toContain('skeg export <character.json> [options]');
    const bad = spawnSync(process.execPath, [join(ROOT, 'bin/skeg.js'), 'export', 'x.json', '--fps', 'fast'], { encoding: 'utf8', timeout: CHILD_TIMEOUT });
    expect(bad.status).toBe(2);
    expect(bad.stderr).toBe("skeg: --fps takes a number from 1 to 240, got 'fast'\n");
  });
});
