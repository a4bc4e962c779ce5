// The part of Khronos' glTF-Validator (npm gltf-validator) the tests use.
declare module 'gltf-validator' {
  interface Message { code: string; message: string; severity: number; pointer?: string }
  interface Report { issues: { numErrors: number; numWarnings: number; numInfos: number; numHints: number; messages: Message[] } }
  export function validateBytes(data: Uint8Array, options?: { maxIssues?: number; uri?: string; format?: 'glb' | 'gltf' }): Promise<Report>;
  export function version(): string;
  const validator: { validateBytes: typeof validateBytes; version: typeof version };
  export default validator;
}
