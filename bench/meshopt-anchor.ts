// The anchor the compact export is measured against: EXT_meshopt_compression (glTF-Transform's
// extension over the `meshoptimizer` encoder) applied on top of a .glb. Not shipped (see
// BENCHMARKS.md, Export): measured here so the choice stays a number.
import { WebIO } from '@gltf-transform/core';
import { EXTMeshoptCompression, KHRMeshQuantization } from '@gltf-transform/extensions';
import { MeshoptEncoder } from 'meshoptimizer';
import { validateGltf } from '../tests/support/gltf-check.js';

/** `glb` rewritten with its buffer views meshopt-compressed (lossless on what is already quantised), and glTF-Validator's counts on it. */
export async function meshoptGlb(glb: Uint8Array): Promise<{ bytes: Uint8Array; ms: number; errors: number; warnings: number }> {
  await MeshoptEncoder.ready;
  const io = new WebIO().registerExtensions([KHRMeshQuantization, EXTMeshoptCompression]).registerDependencies({ 'meshopt.encoder': MeshoptEncoder });
  const t0 = performance.now();
  const doc = await io.readBinary(glb);
  doc.createExtension(EXTMeshoptCompression).setRequired(true).setEncoderOptions({ method: EXTMeshoptCompression.EncoderMethod.QUANTIZE });
  const bytes = await io.writeBinary(doc);
  const ms = performance.now() - t0;
  const report = await validateGltf(bytes);
  return { bytes, ms, errors: report.errors, warnings: report.warnings };
}
