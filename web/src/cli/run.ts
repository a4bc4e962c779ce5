// `skeg export`: a character file to a rigged, skinned, animated .glb (or BVH) from the command
// line, with no browser. The same clip makers and writers as the app, so the files are the same.
// Every failure is a message naming the file or option and a non-zero exit code.

import { parseCharacter, type CharacterDocument } from '../character.js';
import { keyframesClip, stillClip, walkClip } from '../anim/clips.js';
import { parseKeyframesFile } from '../anim/keyframes-file.js';
import { bvhText } from '../io/bvh.js';
import { restBodyMesh } from '../io/skinned-body.js';
import { skinnedGlb } from '../io/skinned-gltf.js';
import type { ExportClip, ExportSkeleton } from '../io/node-plan.js';
import { HELP, parseExportArgs, UsageError, type ExportRequest } from './args.js';

/** What the command reads and writes (the file system and the terminal in `main.ts`; memory in tests). */
export interface CliIo {
  readText(path: string): string;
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
    const doc = readCharacter(request.character, io);
    const { skeleton, clip } = makeClip(doc, request, io);
    const seconds = clip.roots.length / 3 / clip.fps;
    let data: Uint8Array | string;
    let detail: string;
    if (request.format === 'bvh') {
      data = bvhText(skeleton, clip);
      detail = `${skeleton.joints.length} joints`;
    } else {
      const mesh = restBodyMesh(doc) ?? undefined;
      data = await skinnedGlb({ name: doc.name, skeleton, mesh, clips: [clip], generator: `Skeg ${version}`.trim() });
      detail = `${skeleton.joints.length} joints, ${mesh ? `a skinned body of ${mesh.positions.length / 3} vertices` : 'no body'}`;
    }
    try {
      io.writeFile(request.output, data);
    } catch (e) {
      throw new Error(`${request.output}: cannot write it: ${e instanceof Error ? e.message : String(e)}`);
    }
    const size = typeof data === 'string' ? data.length : data.byteLength;
    io.out(`wrote ${request.output}: ${(size / 1024).toFixed(1)} KiB, '${clip.name}' ${clip.roots.length / 3} frames at ${clip.fps} fps (${seconds.toFixed(2)} s), ${detail}`);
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

function makeClip(doc: CharacterDocument, request: ExportRequest, io: CliIo): { skeleton: ExportSkeleton; clip: ExportClip } {
  const m = request.motion;
  // A fault in the keyframes file names that file; one in making the clip names the character.
  const named = <T>(file: string, f: () => T): T => {
    try {
      return f();
    } catch (e) {
      throw new Error(`${file}: ${e instanceof Error ? e.message : String(e)}`);
    }
  };
  if (m.kind === 'still') return named(request.character, () => stillClip(doc));
  if (m.kind === 'walk') return named(request.character, () => walkClip(doc, m.steps, { fps: request.fps, turnPerStep: (m.turnDegrees * Math.PI) / 180, inPlace: m.inPlace }));
  const text = named(m.file, () => {
    try {
      return io.readText(m.file);
    } catch (e) {
      throw new Error(`cannot read it: ${e instanceof Error ? e.message : String(e)}`);
    }
  });
  const file = named(m.file, () => parseKeyframesFile(text, doc.skeleton.joints.map((j) => j.name)));
  const options = { fps: request.fps, ...(file.secondsPerKeyframe === undefined ? {} : { secondsPerKeyframe: file.secondsPerKeyframe }) };
  return named(request.character, () => keyframesClip(doc, file.keyframes, options));
}
