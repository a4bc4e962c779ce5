// The `skeg` command (package.json "bin" → bin/skeg.js → here, built into dist-lib/cli/): the
// file system and the terminal for `runCli`, and the WASM module read from beside the library.

import { readFileSync, writeFileSync } from 'node:fs';
import { initFromBytes, version } from '../wasm.js';
import { runCli } from './run.js';

/** Runs the command with `argv` (the words after `skeg`); resolves with the exit code. */
export async function main(argv: readonly string[]): Promise<number> {
  initFromBytes(readFileSync(new URL('../skeg_bg.wasm', import.meta.url)));
  return runCli(argv, {
    readText: (path) => readFileSync(path, 'utf8'),
    readBytes: (path) => readFileSync(path),
    writeFile: (path, data) => writeFileSync(path, data),
    out: (line) => process.stdout.write(`${line}\n`),
    err: (line) => process.stderr.write(`${line}\n`),
  }, version());
}
