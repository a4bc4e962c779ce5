#!/usr/bin/env node
// `npx skeg export …`: see `npx skeg --help`. The command is built into dist-lib/cli/ by
// `npm run build:lib` (and by the test setup).
import { existsSync } from 'node:fs';

const cli = new URL('../dist-lib/cli/skeg.js', import.meta.url);
if (!existsSync(cli)) {
  process.stderr.write('skeg: the command is not built: run npm run build:lib in the package folder\n');
  process.exit(1);
}
const { main } = await import(cli.href);
process.exitCode = await main(process.argv.slice(2));
