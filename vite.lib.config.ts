// `npm run build:lib`: the library in dist-lib/, in three builds (SKEG_LIB=module|standalone|inline):
//   module:     dist-lib/skeg.js (everything: Rig, Body, Character, Viewer, the element class)
//               and dist-lib/skeg-viewer.js (defines <skeg-viewer> on import), for bundlers;
//               three is a peer dependency (imported as 'three'), WASM beside: skeg_bg.wasm
//   standalone: dist-lib/standalone/skeg-viewer.js, three bundled in, for a plain HTML page
//               (<script type="module" src>, no import map), WASM beside
//   inline:     dist-lib/inline/skeg-viewer.js, one file: three bundled, WASM inlined (base64)
// Types: tsconfig.lib.json (scripts/build-lib.sh runs all of it).
import { readFileSync } from 'node:fs';
import { defineConfig, type Plugin } from 'vite';

/**
 * Vite's library mode inlines every `new URL('…', import.meta.url)` asset as base64. For the
 * default entries the WASM file should sit beside the modules instead: hide the literal from
 * the asset plugin and emit the file under its own name. The inline entry gets the bytes as
 * base64 from a virtual module instead.
 */
/** The module that skeg-viewer-inline.ts imports: the WASM file as a base64 string. */
const INLINE_ID = 'virtual:skeg-wasm-base64';

function wasmBeside(emit: boolean): Plugin {
  return {
    name: 'skeg-wasm-beside',
    enforce: 'pre',
    transform(code, id) {
      if (!id.replace(/\\/g, '/').endsWith('rust/pkg/skeg.js')) return null;
      const out = code.replace("new URL('skeg_bg.wasm', import.meta.url)", "new URL(['skeg_bg', 'wasm'].join('.'), import.meta.url)");
      if (out === code) this.error('rust/pkg/skeg.js no longer loads skeg_bg.wasm by new URL(…): update vite.lib.config.ts');
      return { code: out, map: null };
    },
    resolveId(id) {
      return id === INLINE_ID ? '\0' + INLINE_ID : null;
    },
    load(id) {
      if (id !== '\0' + INLINE_ID) return null;
      return `export default ${JSON.stringify(readFileSync('rust/pkg/skeg_bg.wasm').toString('base64'))};`;
    },
    generateBundle() {
      if (emit) this.emitFile({ type: 'asset', fileName: 'skeg_bg.wasm', source: readFileSync('rust/pkg/skeg_bg.wasm') });
    },
  };
}

/** Packages the module build leaves to the consumer's bundler (peer or ordinary dependencies). */
function isDependency(id: string): boolean {
  return ['three', '@gltf-transform/core', 'lil-gui'].some((name) => id === name || id.startsWith(name + '/'));
}

const target = process.env.SKEG_LIB ?? 'module';
const entries: Record<string, Record<string, string>> = {
  module: { skeg: 'web/src/index.ts', 'skeg-viewer': 'web/src/skeg-viewer.ts' },
  standalone: { 'skeg-viewer': 'web/src/skeg-viewer.ts' },
  inline: { 'skeg-viewer': 'web/src/skeg-viewer-inline.ts' },
};
if (!entries[target]) throw new Error(`SKEG_LIB must be module, standalone or inline, got ${target}`);

export default defineConfig({
  publicDir: false,
  plugins: [wasmBeside(target !== 'inline')],
  build: {
    outDir: target === 'module' ? 'dist-lib' : `dist-lib/${target}`,
    emptyOutDir: target === 'module',
    target: 'es2022',
    sourcemap: true,
    lib: { entry: entries[target]!, formats: ['es'] },
    rollupOptions: {
      // The module build imports its dependencies (three, glTF-Transform, lil-gui for createPanel)
      // so that the app bundling it holds one copy of each; the element itself needs no lil-gui.
      external: target === 'module' ? isDependency : undefined,
      // The standalone and inline files are final (no bundler after them): minified whitespace
      // and all (Vite keeps a library's whitespace for a later bundler's tree-shaking). The
      // inline build stays one file: the export code it loads on demand is inlined.
      output: {
        chunkFileNames: '[name]-[hash].js',
        ...(target === 'module' ? {} : { minify: true }),
        ...(target === 'inline' ? { inlineDynamicImports: true } : {}),
      },
    },
  },
});
