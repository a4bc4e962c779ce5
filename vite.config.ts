// The demo app: web/ is the root, public/ its static files, dist/ the static site.
// `base: './'` makes every URL in the built site relative, so dist/ works from any folder of
// any static server; the WASM file is emitted as an asset beside the scripts.
import { defineConfig } from 'vite';

export default defineConfig({
  root: 'web',
  base: './',
  publicDir: '../public',
  build: {
    outDir: '../dist',
    emptyOutDir: true,
    target: 'es2022',
    assetsInlineLimit: 0,
    chunkSizeWarningLimit: 1024,
  },
  server: { host: '127.0.0.1' },
  preview: { host: '127.0.0.1' },
});
