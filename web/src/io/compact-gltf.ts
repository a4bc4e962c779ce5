// The compact variant of the skinned glTF (`compact: true`): the same document with its big
// arrays in small integers, as glTF 2.0 core and KHR_mesh_quantization allow, so any player
// that reads quantised meshes (three.js GLTFLoader out of the box and Blender, both
// checked) reads it with no decoder:
// - positions: int16, normalised to the body's bounding cube (one step is its size / 65534,
//   0.03 mm for a 2 m body). A skinned mesh's node transform is ignored by players, so the
//   dequantisation (cube centre + uniform scale) goes into every inverse bind matrix instead
//   (as glTF-Transform's quantize() does for skins); uniform, so the skinned normals keep
//   their directions;
// - normals: int8 normalised (0.5° steps), colours and weights: uint8 normalised, weights
//   summing to exactly 255 per vertex; joints uint8 and indices uint16 when they fit;
// - animation rotations: int16 normalised (glTF core), 1.5e-5 per component.
// Times and the root's translation stay float (core requires float times).

import { Extension } from '@gltf-transform/core';

/**
 * KHR_mesh_quantization for glTF-Transform: it has no properties, only its name in
 * `extensionsUsed` / `extensionsRequired` (what @gltf-transform/extensions' class does, without
 * that package).
 */
export class KHRMeshQuantization extends Extension {
  static override readonly EXTENSION_NAME = 'KHR_mesh_quantization';
  override readonly extensionName = 'KHR_mesh_quantization';
  read(): this {
    return this;
  }
  write(): this {
    return this;
  }
}

/** Positions as int16 normalised, with the transform back to metres: `p = offset + scale · q / 32767`. */
export interface QuantisedPositions {
  array: Int16Array;
  offset: [number, number, number];
  scale: number;
}

/** `positions` (x, y, z per vertex, metres) quantised into their bounding cube. */
export function quantisePositions(positions: Float32Array): QuantisedPositions {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i++) {
    const c = i % 3;
    lo[c] = Math.min(lo[c]!, positions[i]!);
    hi[c] = Math.max(hi[c]!, positions[i]!);
  }
  if (positions.length === 0) lo.fill(0), hi.fill(0);
  const offset: [number, number, number] = [(lo[0]! + hi[0]!) / 2, (lo[1]! + hi[1]!) / 2, (lo[2]! + hi[2]!) / 2];
  const scale = Math.max(hi[0]! - lo[0]!, hi[1]! - lo[1]!, hi[2]! - lo[2]!) / 2 || 1;
  const array = new Int16Array(positions.length);
  for (let i = 0; i < positions.length; i++) array[i] = Math.round(((positions[i]! - offset[i % 3]!) / scale) * 32767);
  return { array, offset, scale };
}

/** Unit vectors as int8 normalised. */
export function quantiseNormals(normals: Float32Array): Int8Array {
  return Int8Array.from(normals, (v) => Math.round(Math.max(-1, Math.min(1, v)) * 127));
}

/** Colours (0 … 1) as uint8 normalised. */
export function quantiseColors(colors: Float32Array): Uint8Array {
  return Uint8Array.from(colors, (v) => Math.round(Math.max(0, Math.min(1, v)) * 255));
}

/** Weights (four per vertex, summing to 1) as uint8 normalised summing to exactly 255; the largest takes the rounding. */
export function quantiseWeights(weights: Float32Array): Uint8Array {
  const out = new Uint8Array(weights.length);
  for (let v = 0; v < weights.length; v += 4) {
    const sum = weights[v]! + weights[v + 1]! + weights[v + 2]! + weights[v + 3]!;
    let big = v;
    let rest = 0;
    for (let c = 0; c < 4; c++) {
      out[v + c] = sum > 0 ? Math.round((weights[v + c]! / sum) * 255) : c === 0 ? 255 : 0;
      if (out[v + c]! > out[big]!) big = v + c;
    }
    for (let c = 0; c < 4; c++) if (v + c !== big) rest += out[v + c]!;
    out[big] = 255 - rest;
  }
  return out;
}

/** Unit quaternions (x, y, z, w) as int16 normalised. */
export function quantiseRotations(rotations: Float32Array): Int16Array {
  return Int16Array.from(rotations, (v) => Math.round(Math.max(-1, Math.min(1, v)) * 32767));
}

/** The smallest unsigned array holding `values` (uint8, uint16, else uint32). */
export function smallestUint(values: Uint16Array | Uint32Array, max: number): Uint8Array | Uint16Array | Uint32Array {
  if (max < 256) return Uint8Array.from(values);
  if (max < 65536) return Uint16Array.from(values);
  return Uint32Array.from(values);
}
