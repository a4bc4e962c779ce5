// The `skeg` command line for Node (bin/skeg.js imports it): web/src/cli/main.ts bundled with
// the library code it uses into dist-lib/cli/skeg.js; three and glTF-Transform stay imports
// (package dependencies), the WASM is read from dist-lib/skeg_bg.wasm at run time.
import { defineConfig } from 'vite';

export default defineConfig({
  publicDir: false,
  build: {
    outDir: 'dist-lib/cli',
    emptyOutDir: true,
    target: 'node20',
    sourcemap: true,
    ssr: 'web/src/cli/main.ts',
    rollupOptions: {
      external: (id) => id === 'three' || id.startsWith('three/') || id.startsWith('@gltf-transform/') || id.startsWith('node:'),
      output: { entryFileNames: 'skeg.js', format: 'es' },
    },
  },
});
