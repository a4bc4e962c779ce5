// Fixed-capacity three.js geometry fed from WASM views every frame: attributes are sized once
// to a documented maximum (DynamicDrawUsage), filled by `set()` copies (no allocation), drawn
// with `setDrawRange`. Overflow is clamped and reported once, never silently corrupt.

import { BufferAttribute, BufferGeometry, DynamicDrawUsage } from 'three';

function dynamicAttribute(array: Float32Array | Uint32Array, itemSize: number): BufferAttribute {
  const attribute = new BufferAttribute(array, itemSize);
  attribute.setUsage(DynamicDrawUsage);
  return attribute;
}

/** Copies `source[0..count]` into `attribute` and marks only that range for upload. */
function upload(attribute: BufferAttribute, source: ArrayLike<number> & { subarray(a: number, b: number): ArrayLike<number> }, count: number): void {
  (attribute.array as Float32Array | Uint32Array).set(source.subarray(0, count));
  attribute.clearUpdateRanges();
  attribute.addUpdateRange(0, count);
  attribute.needsUpdate = true;
}

/** An indexed triangle mesh with room for `maxVertices` vertices and `maxTriangles` triangles. */
export class DynamicMesh {
  readonly geometry = new BufferGeometry();
  private readonly position: BufferAttribute;
  private readonly normal: BufferAttribute;
  private readonly color: BufferAttribute;
  private readonly index: BufferAttribute;
  /** Set when an update did not fit; the mesh then shows the part that fitted. */
  overflowed = false;

  constructor(readonly maxVertices: number, readonly maxTriangles: number) {
    this.position = dynamicAttribute(new Float32Array(maxVertices * 3), 3);
    this.normal = dynamicAttribute(new Float32Array(maxVertices * 3), 3);
    this.color = dynamicAttribute(new Float32Array(maxVertices * 3), 3);
    this.index = dynamicAttribute(new Uint32Array(maxTriangles * 3), 1);
    this.geometry.setAttribute('position', this.position);
    this.geometry.setAttribute('normal', this.normal);
    this.geometry.setIndex(this.index);
    this.geometry.setDrawRange(0, 0);
  }

  /** The per-vertex colour attribute (linear RGB); add it to the geometry to use vertex colours. */
  colorAttribute(): BufferAttribute {
    return this.color;
  }

  /**
   * Uploads `vertexCount` vertices and `triangleCount` triangles from WASM views.
   * Triangles that reference vertices past the capacity are not drawn.
   */
  update(positions: Float32Array, normals: Float32Array, indices: Uint32Array, vertexCount: number, triangleCount: number, colors?: Float32Array): void {
    const v = Math.min(vertexCount, this.maxVertices);
    const t = Math.min(triangleCount, this.maxTriangles);
    const overflow = v < vertexCount || t < triangleCount;
    if (overflow && !this.overflowed) {
      console.warn(`DynamicMesh: ${vertexCount} vertices / ${triangleCount} triangles exceed capacity ${this.maxVertices} / ${this.maxTriangles}; drawing part of the mesh`);
    }
    this.overflowed = overflow;
    upload(this.position, positions, v * 3);
    upload(this.normal, normals, v * 3);
    if (colors) upload(this.color, colors, v * 3);
    // Vertex overflow would leave indices pointing past the attribute: draw nothing then.
    const drawn = v < vertexCount ? 0 : t;
    upload(this.index, indices, drawn * 3);
    this.geometry.setDrawRange(0, drawn * 3);
    // No bounding-sphere pass per frame (O(n)): meshes using this geometry set frustumCulled = false.
  }

  dispose(): void {
    this.geometry.dispose();
  }
}

/** Line segments between joints: `maxPoints` positions, `maxSegments` index pairs. */
export class DynamicLines {
  readonly geometry = new BufferGeometry();
  private readonly position: BufferAttribute;
  private readonly index: BufferAttribute;

  constructor(readonly maxPoints: number, readonly maxSegments: number) {
    this.position = dynamicAttribute(new Float32Array(maxPoints * 3), 3);
    this.index = dynamicAttribute(new Uint32Array(maxSegments * 2), 1);
    this.geometry.setAttribute('position', this.position);
    this.geometry.setIndex(this.index);
    this.geometry.setDrawRange(0, 0);
  }

  /** Uploads the joint positions (3 floats each) and the segment index pairs. */
  update(positions: Float32Array, segments: Uint32Array): void {
    const points = Math.min(positions.length / 3, this.maxPoints);
    const pairs = Math.min(segments.length / 2, this.maxSegments);
    if (points < positions.length / 3 || pairs < segments.length / 2) {
      throw new RangeError(`DynamicLines: ${positions.length / 3} points / ${segments.length / 2} segments exceed capacity ${this.maxPoints} / ${this.maxSegments}`);
    }
    upload(this.position, positions, points * 3);
    upload(this.index, segments, pairs * 2);
    this.geometry.setDrawRange(0, pairs * 2);
    this.geometry.computeBoundingSphere();
  }

  dispose(): void {
    this.geometry.dispose();
  }
}
