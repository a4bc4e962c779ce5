// `npm run bench`: runs every bench/*.bench.ts (alphabetical), prints each section and writes
// them all to BENCHMARKS.md. A bench module's default export returns { title, markdown }.
import { readdirSync, writeFileSync } from 'node:fs';
import { cpus } from 'node:os';
import { fileURLToPath, pathToFileURL } from 'node:url';

export interface BenchSection {
  title: string;
  markdown: string;
}

const here = fileURLToPath(new URL('.', import.meta.url));
const only = process.argv.slice(2);
const files = readdirSync(here)
  .filter((f) => f.endsWith('.bench.ts'))
  .filter((f) => only.length === 0 || only.some((o) => f.includes(o)))
  .sort();

const sections: BenchSection[] = [];
for (const file of files) {
  const mod = (await import(pathToFileURL(here + file).href)) as { default: () => Promise<BenchSection> };
  console.log(`\n## ${file}`);
  const section = await mod.default();
  console.log(`\n### ${section.title}\n\n${section.markdown}`);
  sections.push(section);
}

const machine = `${cpus().length} × ${cpus()[0]?.model ?? 'unknown CPU'}, Node ${process.version}`;
const header = `# Benchmarks\n\nWritten by \`npm run bench\` on ${new Date().toISOString().slice(0, 10)} (${machine}).\nSingle-threaded; WASM is the release build (simd128). Each anchor runs in the same Node process on the same inputs.\n`;
if (only.length === 0) {
  writeFileSync(new URL('../BENCHMARKS.md', import.meta.url), header + sections.map((s) => `\n## ${s.title}\n\n${s.markdown}\n`).join(''));
  console.log('\nwrote BENCHMARKS.md');
} else {
  console.log('\n(partial run: BENCHMARKS.md not written)');
}
