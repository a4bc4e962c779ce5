// The command line's words: `skeg export <character.json> [options]`, parsed and checked before
// anything is read, so a mistyped option is reported with what is allowed, not half-run.

import { parseArgs } from 'node:util';

/** What `skeg export` was asked for. */
export interface ExportRequest {
  character: string;
  output: string;
  format: 'glb' | 'bvh';
  /** Exactly one motion: a walk, keyframes, or a still pose. */
  motion: { kind: 'walk'; steps: number; turnDegrees: number; inPlace: boolean } | { kind: 'keyframes'; file: string; secondsPerKeyframe?: number } | { kind: 'still' };
  fps: number;
  /** A compact .glb (quantised mesh, int16 rotations). */
  compact: boolean;
}

/** A parse that failed: the message for stderr, and the exit code. */
export class UsageError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'UsageError';
  }
}

export const HELP = `skeg export <character.json> [options]
  Writes a Skeg character as a rigged, skinned, animated glTF (.glb) or as BVH motion.
  A rigged .glb / .gltf made elsewhere is read too: the motion is added to the file itself as
  a clip (its own meshes, skins and clips kept).

Motion (one of):
  --walk N            N walk steps one after the other (default: --walk 2)
    --turn DEG        turn before each step after the first, degrees, -30 to 30: + to the
                      character's left, --turn=-15 to its right
    --in-place        walk on the spot: the clip loops (its last frame meets its first)
  --keyframes FILE    keyframes played back by IK: {"keyframes": [{"joint": [x, y, z], …}, …],
                      "secondsPerKeyframe": 1}
  --still             the rest pose, one frame

Output:
  -o, --output FILE   the file to write (default: the character's name + .glb or .bvh;
                      for a glTF input, its name + -skeg.glb)
  --format glb|bvh    default: from the output's extension, else glb
  --fps N             frames per second of the clip, 1 to 240 (default 30)
  --compact           a .glb under half the size: quantised mesh (KHR_mesh_quantization) and
                      int16 rotations; three.js and Blender read it as it is
  -h, --help          this text

Examples:
  npx skeg export public/characters/penguin.json --walk 8 --fps 30 -o penguin.glb
  npx skeg export public/characters/noseguy.json --walk 4 --in-place -o noseguy-loop.glb
  npx skeg export public/characters/penguin.json --walk 6 --turn 15 --format bvh
  npx skeg export RobotExpressive.glb --walk 4 -o robot-walk.glb
  npx skeg export public/characters/penguin.json --walk 8 --compact -o penguin-small.glb
`;

/**
 * Parses `argv` (the words after `skeg`); returns null when help was asked for.
 *
 * # Errors
 * `UsageError` naming the bad word and what is allowed.
 */
export function parseExportArgs(argv: readonly string[]): ExportRequest | null {
  const [command, ...rest] = argv;
  if (command === undefined || command === '-h' || command === '--help' || command === 'help') return null;
  if (command !== 'export') throw new UsageError(`unknown command '${command}': the command is 'export' (skeg export --help)`);
  let parsed;
  try {
    parsed = parseArgs({
      args: [...rest],
      allowPositionals: true,
      strict: true,
      options: {
        walk: { type: 'string' },
        turn: { type: 'string' },
        'in-place': { type: 'boolean' },
        keyframes: { type: 'string' },
        still: { type: 'boolean' },
        output: { type: 'string', short: 'o' },
        format: { type: 'string' },
        fps: { type: 'string' },
        compact: { type: 'boolean' },
        help: { type: 'boolean', short: 'h' },
      },
    });
  } catch (e) {
    throw new UsageError(`${e instanceof Error ? e.message : String(e)} (skeg export --help)`);
  }
  const { values: v, positionals } = parsed;
  if (v.help) return null;
  if (positionals.length !== 1) throw new UsageError(positionals.length === 0 ? 'give the character file: skeg export <character.json>' : `one character file at a time, got ${positionals.length}: ${positionals.join(', ')}`);
  const motions = [v.walk !== undefined, v.keyframes !== undefined, v.still === true].filter(Boolean).length;
  if (motions > 1) throw new UsageError('give one motion: --walk, --keyframes or --still');
  if ((v.turn !== undefined || v['in-place']) && (v.keyframes !== undefined || v.still)) throw new UsageError('--turn and --in-place go with --walk');
  const fps = number('--fps', v.fps ?? '30', 1, 240);
  let motion: ExportRequest['motion'];
  if (v.still) motion = { kind: 'still' };
  else if (v.keyframes !== undefined) motion = { kind: 'keyframes', file: v.keyframes };
  else {
    const steps = number('--walk', v.walk ?? '2', 1, 1000);
    if (!Number.isInteger(steps)) throw new UsageError(`--walk takes a whole number of steps, got ${v.walk}`);
    const turnDegrees = number('--turn', v.turn ?? '0', -30, 30);
    if (v['in-place'] && turnDegrees !== 0) throw new UsageError('--in-place walks straight: give no --turn');
    motion = { kind: 'walk', steps, turnDegrees, inPlace: v['in-place'] === true };
  }
  const format = v.format ?? (v.output?.toLowerCase().endsWith('.bvh') ? 'bvh' : 'glb');
  if (format !== 'glb' && format !== 'bvh') throw new UsageError(`--format is glb or bvh, got ${format}`);
  if (format === 'bvh' && motion.kind === 'still') throw new UsageError('BVH holds motion: give --walk or --keyframes');
  if (format === 'bvh' && v.compact) throw new UsageError('--compact is for .glb: BVH is text');
  const character = positionals[0]!;
  const gltf = /\.(glb|gltf)$/i.test(character);
  const output = v.output ?? `${character.replace(/^.*[\\/]/, '').replace(/\.(json|glb|gltf)$/i, '')}${gltf ? '-skeg' : ''}.${format}`;
  return { character, output, format, motion, fps, compact: v.compact === true };
}

function number(option: string, text: string, min: number, max: number): number {
  const n = Number(text);
  if (text.trim() === '' || !Number.isFinite(n) || n < min || n > max) throw new UsageError(`${option} takes a number from ${min} to ${max}, got '${text}'`);
  return n;
}
