// A metaball character's body for a skinned export: polygonised once in the rest pose (on a
// fresh character, so the viewer's pose is untouched) with its skinning weights, as the glTF
// writer takes it. The clips then move it by the bones, as Skeg moves its sources.

import { Character, type CharacterDocument } from '../character.js';
import type { PolygonizeOptions } from '../body.js';
import type { ExportMesh } from './skinned-gltf.js';

/**
 * The rest-pose body of `doc` with four bones and weights per vertex; null for a character
 * without a body (no sources).
 *
 * # Errors
 * Throws the character's validation message, or when the mesh overflows its buffers.
 */
export function restBodyMesh(doc: CharacterDocument, options: PolygonizeOptions = {}): ExportMesh | null {
  if (doc.body.sources.length === 0) return null;
  const c = Character.fromJSON(doc);
  try {
    const { vertices, triangles, overflow } = c.polygonize(options);
    if (overflow) throw new Error(`${c.name}'s body needs more than ${c.body.maxVertices} vertices or ${c.body.maxTriangles} triangles at this resolution: choose a larger cell size`);
    if (vertices === 0) return null;
    const { joints, weights } = c.body.skinWeights();
    return {
      positions: c.body.positions().slice(0, 3 * vertices),
      normals: c.body.normals().slice(0, 3 * vertices),
      colors: c.body.colors().slice(0, 3 * vertices),
      indices: c.body.indices().slice(0, 3 * triangles),
      joints,
      weights,
    };
  } finally {
    c.dispose();
  }
}
