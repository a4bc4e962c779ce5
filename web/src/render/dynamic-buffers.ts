// Dynamic three.js geometry fed from WASM views every frame: attributes (DynamicDrawUsage)
// filled by `set()` copies, drawn with `setDrawRange`. A mesh's attributes start small and
// double (amortised) when a frame needs more, up to a documented limit: the GPU buffers are
// re-created only then, never in a steady frame. Past the limit, overflow is clamped and
// reported once, never silently corrupt.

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

/** The capacity to hold `need` items: doubled from `now` until it does, at most `limit`. */
export function grownCapacity(now: number, need: number, limit: number): number {
  let c = Math.max(1, now);
  while (c < need && c < limit) c *= 2;
  return Math.min(c, limit);
}

/**
 * An indexed triangle mesh with room for `vertexCapacity` vertices and `triangleCapacity`
 * triangles now, growing up to `maxVertices` and `maxTriangles`.
 */
export class DynamicMesh {
  readonly geometry = new BufferGeometry();
  private position!: BufferAttribute;
  private normal!: BufferAttribute;
  private color!: BufferAttribute;
  private index!: BufferAttribute;
  /** Set when an update did not fit; the mesh then shows the part that fitted. */
  overflowed = false;
  /** How many times the attributes grew (for tests and diagnostics). */
  growths = 0;

  constructor(readonly maxVertices: number, readonly maxTriangles: number, vertices = maxVertices, triangles = maxTriangles, private readonly colors = false) {
    this.allocate(Math.min(vertices, maxVertices), Math.min(triangles, maxTriangles));
    this.geometry.setDrawRange(0, 0);
  }

  get vertexCapacity(): number {
    return this.position.count;
  }

  get triangleCapacity(): number {
    return this.index.count / 3;
  }

  /** Bytes of the attributes' arrays (the GPU holds as much again). */
  get bytes(): number {
    return this.position.array.byteLength * 3 + this.index.array.byteLength;
  }

  /** The per-vertex colour attribute (linear RGB); added to the geometry when made with `colors`. */
  colorAttribute(): BufferAttribute {
    return this.color;
  }

  private allocate(vertices: number, triangles: number): void {
    this.position = dynamicAttribute(new Float32Array(vertices * 3), 3);
    this.normal = dynamicAttribute(new Float32Array(vertices * 3), 3);
    this.color = dynamicAttribute(new Float32Array(vertices * 3), 3);
    this.index = dynamicAttribute(new Uint32Array(triangles * 3), 1);
    this.geometry.setAttribute('position', this.position);
    this.geometry.setAttribute('normal', this.normal);
    if (this.colors) this.geometry.setAttribute('color', this.color);
    this.geometry.setIndex(this.index);
  }

  /** Makes room for `vertices` and `triangles` (doubling, at most the limits). */
  private reserve(vertices: number, triangles: number): void {
    if (vertices <= this.vertexCapacity && triangles <= this.triangleCapacity) return;
    const v = grownCapacity(this.vertexCapacity, vertices, this.maxVertices);
    const t = grownCapacity(this.triangleCapacity, triangles, this.maxTriangles);
    if (v === this.vertexCapacity && t === this.triangleCapacity) return;
    // Frees the old GPU buffers; the new attributes are uploaded whole on the next render.
    this.geometry.dispose();
    this.allocate(v, t);
    this.growths++;
  }

  /**
   * Uploads `vertexCount` vertices and `triangleCount` triangles from WASM views, growing
   * the attributes first when they do not fit. Triangles that reference vertices past the
   * limit are not drawn.
   */
  update(positions: Float32Array, normals: Float32Array, indices: Uint32Array, vertexCount: number, triangleCount: number, colors?: Float32Array): void {
    this.reserve(vertexCount, triangleCount);
    const v = Math.min(vertexCount, this.vertexCapacity);
    const t = Math.min(triangleCount, this.triangleCapacity);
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
