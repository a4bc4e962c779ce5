// Checks a glTF file with Khronos' glTF-Validator, the reference other tools trust.
import validator from 'gltf-validator';

/** Errors and warnings of `glb` (infos and hints are not counted), with one line per issue. */
export async function validateGltf(glb: Uint8Array): Promise<{ errors: number; warnings: number; messages: string[] }> {
  const report = await validator.validateBytes(glb, { maxIssues: 1000 });
  const messages = report.issues.messages.filter((m) => m.severity <= 1).map((m) => `${m.code} ${m.pointer ?? ''} ${m.message}`);
  return { errors: report.issues.numErrors, warnings: report.issues.numWarnings, messages };
}
