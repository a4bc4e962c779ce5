// The command line's words: every option read as documented in --help, every mistake refused
// with a message naming the word and what is allowed.
import { describe, expect, it } from 'vitest';
import { HELP, parseExportArgs } from '../../web/src/cli/args.js';

describe('skeg export arguments', () => {
  it('reads the README example and defaults', () => {
    expect(parseExportArgs(['export', 'public/characters/penguin.json', '--walk', '8', '--fps', '30', '-o', 'penguin.glb'])).toEqual({
      character: 'public/characters/penguin.json', output: 'penguin.glb', format: 'glb', fps: 30, compact: false, motion: { kind: 'walk', steps: 8, turnDegrees: 0, inPlace: false },
    });
    expect(parseExportArgs(['export', 'p.json', '--walk', '8', '--compact', '-o', 'p-small.glb'])).toMatchObject({ format: 'glb', output: 'p-small.glb', compact: true });
    expect(parseExportArgs(['export', 'dir/noseguy.json'])).toMatchObject({ output: 'noseguy.glb', format: 'glb', motion: { kind: 'walk', steps: 2 } });
    expect(parseExportArgs(['export', 'p.json', '--walk', '6', '--turn=-15', '-o', 'p.bvh'])).toMatchObject({ format: 'bvh', output: 'p.bvh', motion: { turnDegrees: -15 } });
    expect(parseExportArgs(['export', 'p.json', '--walk', '4', '--in-place'])).toMatchObject({ motion: { kind: 'walk', steps: 4, inPlace: true } });
    expect(parseExportArgs(['export', 'p.json', '--keyframes', 'k.json', '--format', 'bvh'])).toMatchObject({ format: 'bvh', output: 'p.bvh', motion: { kind: 'keyframes', file: 'k.json' } });
    expect(parseExportArgs(['export', 'p.json', '--still'])).toMatchObject({ motion: { kind: 'still' } });
  });

  it('asks for help with no words, help, -h or --help', () => {
    for (const argv of [[], ['help'], ['-h'], ['--help'], ['export', '--help'], ['export', 'p.json', '-h']]) expect(parseExportArgs(argv)).toBeNull();
    expect(HELP).toContain('npx skeg export public/characters/penguin.json --walk 8 --fps 30 -o penguin.glb');
  });

  it.each([
    [['walk'], "unknown command 'walk': the command is 'export' (skeg export --help)"],
    [['export'], 'give the character file: skeg export <character.json>'],
    [['export', 'a.json', 'b.json'], 'one character file at a time, got 2: a.json, b.json'],
    [['export', 'a.json', '--walk', 'eight'], "--walk takes a number from 1 to 1000, got 'eight'"],
    [['export', 'a.json', '--walk', '2.5'], '--walk takes a whole number of steps, got 2.5'],
    [['export', 'a.json', '--walk', '0'], "--walk takes a number from 1 to 1000, got '0'"],
    [['export', 'a.json', '--fps', '0'], "--fps takes a number from 1 to 240, got '0'"],
    [['export', 'a.json', '--fps', ''], "--fps takes a number from 1 to 240, got ''"],
    [['export', 'a.json', '--turn', '45'], "--turn takes a number from -30 to 30, got '45'"],
    [['export', 'a.json', '--walk', '2', '--still'], 'give one motion: --walk, --keyframes or --still'],
    [['export', 'a.json', '--still', '--in-place'], '--turn and --in-place go with --walk'],
    [['export', 'a.json', '--in-place', '--turn', '10'], '--in-place walks straight: give no --turn'],
    [['export', 'a.json', '--format', 'fbx'], '--format is glb or bvh, got fbx'],
    [['export', 'a.json', '--still', '--format', 'bvh'], 'BVH holds motion: give --walk or --keyframes'],
    [['export', 'a.json', '--walk', '2', '--compact', '-o', 'a.bvh'], '--compact is for .glb: BVH is text'],
  ])('%j → %s', (argv, message) => {
    expect(() => parseExportArgs(argv)).toThrow(message);
  });

  it('an unknown option names itself', () => {
    expect(() => parseExportArgs(['export', 'a.json', '--wlak', '3'])).toThrow(/Unknown option '--wlak'.*\(skeg export --help\)/);
  });
});
