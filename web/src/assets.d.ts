// The WASM module as base64, provided by vite.lib.config.ts to skeg-viewer-inline.ts.
declare module 'virtual:skeg-wasm-base64' {
  const base64: string;
  export default base64;
}
