// `skeg export`: a character file to a rigged, skinned, animated .glb (or BVH) from the command
// line, with no browser. The same clip makers and writers as the app, so the files are the same.
// Every failure is a message naming the file or option and a non-zero exit code.

import { parseCharacter, type CharacterDocument } from '../character.js';
import { parseKeyframesFile } from '../anim/keyframes-file.js';
import { exportCharacter, type CharacterExport, type ExportMotion } from '../io/character-export.js';
import { HELP, parseExportArgs, UsageError, type ExportRequest } from './args.js';
import { exportGltfInput, isGltfInput } from './gltf-input.js';

/** What the command reads and writes (the file system and the terminal in `main.ts`; memory in tests). */
export interface CliIo {
  readText(path: string): string;
  readBytes(path: string): Uint8Array;
  writeFile(path: string, data: Uint8Array | string): void;
  out(line: string): void;
  err(line: string): void;
}

/** Exit codes: 0 done, 1 a file or the export failed, 2 bad arguments. */
export const EXIT = { ok: 0, failed: 1, usage: 2 } as const;

/** Runs `skeg <argv…>`; resolves with the exit code. `version` names the generator in the file. */
export async function runCli(argv: readonly string[], io: CliIo, version = ''): Promise<number> {
  let request: ExportRequest | null;
  try {
    request = parseExportArgs(argv);
  } catch (e) {
    io.err(`skeg: ${e instanceof UsageError ? e.message : String(e)}`);
    return EXIT.usage;
  }
  if (!request) {
    io.out(HELP);
    return EXIT.ok;
  }
  try {
    let result: CharacterExport & { ownClips?: string[] };
    if (isGltfInput(request.character)) {
      result = await exportGltfInput(request, io.readBytes, (doc) => readMotion(doc, request, io));
    } else {
      const doc = readCharacter(request.character, io);
      const motion = readMotion(doc, request, io);
      try {
        result = await exportCharacter(doc, motion, { format: request.format, fps: request.fps, generator: `Skeg ${version}`.trim(), compact: request.compact });
      } catch (e) {
        throw new Error(`${request.character}: ${e instanceof Error ? e.message : String(e)}`);
      }
    }
    const { data, skeleton, clip, vertices, ownClips } = result;
    try {
      io.writeFile(request.output, data);
    } catch (e) {
      throw new Error(`${request.output}: cannot write it: ${e instanceof Error ? e.message : String(e)}`);
    }
    const size = typeof data === 'string' ? data.length : data.byteLength;
    const body = request.format === 'bvh' ? '' : ownClips ? `, the file's own ${ownClips.length} clips kept` : vertices > 0 ? `, a skinned body of ${vertices} vertices` : ', no body';
    const compact = request.compact ? ', compact' : '';
    io.out(`wrote ${request.output}: ${(size / 1024).toFixed(1)} KiB, '${clip.name}' ${clip.roots.length / 3} frames at ${clip.fps} fps (${(clip.roots.length / 3 / clip.fps).toFixed(2)} s), ${skeleton.joints.length} joints${body}${compact}`);
    return EXIT.ok;
  } catch (e) {
    io.err(`skeg: ${e instanceof Error ? e.message : String(e)}`);
    return EXIT.failed;
  }
}

function readCharacter(path: string, io: CliIo): CharacterDocument {
  let text: string;
  try {
    text = io.readText(path);
  } catch (e) {
    throw new Error(`${path}: cannot read it: ${e instanceof Error ? e.message : String(e)}`);
  }
  try {
    return parseCharacter(text);
  } catch (e) {
    throw new Error(`${path}: ${e instanceof Error ? e.message : String(e)}`);
  }
}

/** The motion asked for; a keyframes file's faults name that file. */
function readMotion(doc: CharacterDocument, request: ExportRequest, io: CliIo): ExportMotion {
  const m = request.motion;
  if (m.kind === 'still') return { kind: 'pose' };
  if (m.kind === 'walk') return { kind: 'walk', steps: m.steps, turnPerStep: (m.turnDegrees * Math.PI) / 180, inPlace: m.inPlace };
  try {
    let text: string;
    try {
      text = io.readText(m.file);
    } catch (e) {
      throw new Error(`cannot read it: ${e instanceof Error ? e.message : String(e)}`);
    }
    const file = parseKeyframesFile(text, doc.skeleton.joints.map((j) => j.name));
    return { kind: 'keyframes', keyframes: file.keyframes, ...(file.secondsPerKeyframe === undefined ? {} : { secondsPerKeyframe: file.secondsPerKeyframe }) };
  } catch (e) {
    throw new Error(`${m.file}: ${e instanceof Error ? e.message : String(e)}`);
  }
}
