// The metaball body: sources (balls, capsules) in blend groups, polygonised in WASM by sparse
// marching cubes into buffers that start small and double when a mesh does not fit (up to
// the limits); positions, normals, colours and indices are read as views over WASM memory
// (no copy; rebuilt when the buffers move).

import { RawBody } from '../../rust/pkg/skeg.js';
import { GRID_STATS, LIMITS } from './generated/layout.js';
import { f32View, u32View, wasmExports, type WasmView } from './wasm.js';

/** Fall-off laws: (1 − r²/R²)³ (default), the seed's 1/r² with cut-off, three.js MarchingCubes' field. */
export type KernelName = 'polynomial' | 'inverseSquare' | 'three';

const KERNEL_CODES: Record<KernelName, number> = { polynomial: 0, inverseSquare: 1, three: 2 };

/** A colour: CSS hex `#rgb` / `#rrggbb` (sRGB), or linear `[r, g, b]` in [0, 1]. */
export type ColorLike = string | readonly [number, number, number];

export interface BodyOptions {
  /** Vertex capacity the buffers may grow to (default `LIMITS.DEFAULT_MAX_VERTICES`, 131 072; 36 bytes each; they start at 4 096). */
  maxVertices?: number;
  /** Triangle capacity the buffers may grow to (default `LIMITS.DEFAULT_MAX_TRIANGLES`, 262 144; 12 bytes each; they start at 8 192). */
  maxTriangles?: number;
}

export interface SourceOptions {
  /** Group name or index (default group 0). */
  group?: string | number;
  kernel?: KernelName;
  /** Support radius in metres (default 1; ignored by the 'three' kernel). */
  radius?: number;
  /** The 'three' kernel's subtract (three.js uses 12). */
  subtract?: number;
  /** The source's colour (default: its group's). */
  color?: ColorLike;
}

export interface GroupOptions {
  color?: ColorLike;
  /** Names of existing groups this one blends (sums) with. */
  blendsWith?: readonly string[];
}

export interface PolygonizeOptions {
  /** Cells along the longest side of the box. */
  resolution?: number;
  /** Cell size in metres (wins over `resolution`; anchors the lattice in model space). */
  cellSize?: number;
  /** Iso value (> 0; default the document's or 0.5). */
  iso?: number;
}

export interface PolygonizeResult {
  vertices: number;
  triangles: number;
  /** The mesh did not fit the buffers and was cut short (still a valid mesh). */
  overflow: boolean;
}

/** What `Body.forRig` needs from a rig (the library's `Rig` fits). */
export interface RigLike {
  readonly jointNames: readonly string[] | (() => readonly string[]);
  bones(): ArrayLike<number> | readonly (readonly [number, number])[];
  positions(): Float32Array;
  boneRotations(): Float32Array;
  /** Rest pose (x, y, z per joint); when absent the current positions are taken as rest. */
  readonly restPositions?: ArrayLike<number> | (() => ArrayLike<number>);
}

/** A body document (see README.md, "Body file format"). */
export interface BodyDocument {
  groups?: { name: string; color?: ColorLike; blendsWith?: string[] }[];
  sources: {
    kind: 'ball' | 'capsule';
    bone?: [string, string];
    center?: [number, number, number];
    from?: [number, number, number];
    to?: [number, number, number];
    radius?: number;
    strength?: number;
    subtract?: number;
    group?: string;
    color?: ColorLike;
    kernel?: KernelName;
  }[];
  iso?: number;
  cellSize?: number;
  resolution?: number;
  kernel?: KernelName;
}

/** A property's value, or the result of calling it as a method of `owner`. */
function valueOf<T>(owner: object, v: T | (() => T)): T {
  return typeof v === 'function' ? (v as () => T).call(owner) : v;
}

function flatBones(bones: ArrayLike<number> | readonly (readonly [number, number])[]): Uint32Array {
  const list = Array.from(bones as ArrayLike<number | readonly [number, number]>);
  return Uint32Array.from(list.flatMap((b) => (typeof b === 'number' ? [b] : [b[0], b[1]])));
}

/** sRGB hex → linear RGB (as the Rust document parser does); arrays pass through. */
function linear(color: ColorLike | undefined): [number, number, number] {
  if (color === undefined) return [-1, 0, 0];
  if (typeof color !== 'string') return [color[0], color[1], color[2]];
  const m = /^#([0-9a-f]{3}|[0-9a-f]{6})$/i.exec(color);
  if (!m) throw new Error(`colour '${color}' must be #rgb or #rrggbb`);
  const h = m[1]!.length === 3 ? [...m[1]!].map((c) => c + c).join('') : m[1]!;
  const toLinear = (c: number) => (c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4);
  return [0, 2, 4].map((i) => toLinear(parseInt(h.slice(i, i + 2), 16) / 255)) as [number, number, number];
}

/** A metaball body owned by WASM. */
export class Body {
  private raw: RawBody | null;
  private rig: RigLike | null = null;
  private readonly positionsView: WasmView<Float32Array>;
  private readonly normalsView: WasmView<Float32Array>;
  private readonly colorsView: WasmView<Float32Array>;
  private readonly indicesView: WasmView<Uint32Array>;
  private readonly posePositions: WasmView<Float32Array>;
  private readonly poseRotations: WasmView<Float32Array>;

  /**
   * An empty body with one group, "default".
   * @throws Error when a capacity is out of range
   */
  constructor(options: BodyOptions = {}, raw?: RawBody) {
    wasmExports();
    this.raw = raw ?? new RawBody(options.maxVertices ?? LIMITS.DEFAULT_MAX_VERTICES, options.maxTriangles ?? LIMITS.DEFAULT_MAX_TRIANGLES);
    const r = () => this.live();
    this.positionsView = f32View(() => r().positionsPtr(), () => r().positionsLen());
    this.normalsView = f32View(() => r().normalsPtr(), () => r().normalsLen());
    this.colorsView = f32View(() => r().colorsPtr(), () => r().colorsLen());
    this.indicesView = u32View(() => r().indicesPtr(), () => r().indicesLen());
    this.posePositions = f32View(() => r().posePositionsPtr(), () => r().posePositionsLen());
    this.poseRotations = f32View(() => r().poseRotationsPtr(), () => r().poseRotationsLen());
  }

  /**
   * A body that follows `rig`: each source of `doc` is attached to a bone by its joint names.
   * Call `place()` (then `polygonize()`) after each rig update.
   * @throws Error with a precise message ("source 3: bone hip–toe does not exist")
   */
  static forRig(rig: RigLike, doc: BodyDocument | string, options: BodyOptions = {}): Body {
    wasmExports();
    const names = [...valueOf(rig, rig.jointNames)];
    const rest = rig.restPositions === undefined ? rig.positions() : valueOf(rig, rig.restPositions);
    const raw = RawBody.fromDoc(
      typeof doc === 'string' ? doc : JSON.stringify(doc),
      names,
      flatBones(rig.bones()),
      Float32Array.from(rest),
      options.maxVertices ?? LIMITS.DEFAULT_MAX_VERTICES,
      options.maxTriangles ?? LIMITS.DEFAULT_MAX_TRIANGLES,
    );
    const body = new Body(options, raw);
    body.rig = rig;
    body.place();
    return body;
  }

  private live(): RawBody {
    if (!this.raw) throw new Error('this Body was disposed');
    return this.raw;
  }

  /** True when the WASM module was built with simd128. */
  static get simd(): boolean {
    wasmExports();
    return RawBody.simd();
  }

  /** Adds a blend group; returns its index. */
  addGroup(name: string, options: GroupOptions = {}): number {
    const [r, g, b] = linear(options.color);
    const raw = this.live();
    const index = raw.addGroup(name, r, g, b);
    for (const other of options.blendsWith ?? []) raw.setBlend(index, this.groupIndex(other));
    return index;
  }

  /** Makes two groups blend (sum) with each other. */
  setBlend(a: string | number, b: string | number): void {
    this.live().setBlend(this.groupIndex(a), this.groupIndex(b));
  }

  private groupIndex(group: string | number | undefined): number {
    if (group === undefined) return 0;
    if (typeof group === 'number') return group;
    const i = this.live().groupIndex(group);
    if (i < 0) throw new Error(`group '${group}' does not exist`);
    return i;
  }

  /** Removes every source (groups stay) and detaches the body from its rig. */
  clear(): void {
    this.live().clear();
    this.rig = null;
  }

  /**
   * Adds a ball at (x, y, z) metres; returns its index.
   * @throws Error on NaN, zero strength, non-positive radius, unknown group or kernel
   */
  addBall(x: number, y: number, z: number, strength: number, options: SourceOptions = {}): number {
    const [r, g, b] = linear(options.color);
    return this.live().addBall(x, y, z, strength, options.radius ?? 1, options.subtract ?? 0, this.groupIndex(options.group), KERNEL_CODES[options.kernel ?? 'polynomial'] ?? 99, r, g, b);
  }

  /** Adds a capsule from `from` to `to` (metres); returns its index. */
  addCapsule(from: readonly [number, number, number], to: readonly [number, number, number], strength: number, options: SourceOptions = {}): number {
    const [r, g, b] = linear(options.color);
    return this.live().addCapsule(from[0], from[1], from[2], to[0], to[1], to[2], strength, options.radius ?? 1, options.subtract ?? 0, this.groupIndex(options.group), KERNEL_CODES[options.kernel ?? 'polynomial'] ?? 99, r, g, b);
  }

  /**
   * Moves the bound sources to a pose: by default the rig's current `positions()` and
   * `boneRotations()`, copied into WASM-owned input buffers (no allocation).
   * @throws Error when the body is not bound or the pose has the wrong size or NaN
   */
  place(positions?: ArrayLike<number>, rotations?: ArrayLike<number>): void {
    const raw = this.live();
    if (!raw.bound) throw new Error('this body is not bound to a rig (use Body.forRig)');
    const p = positions ?? this.rig?.positions();
    const q = rotations ?? this.rig?.boneRotations();
    if (!p || !q) throw new Error('place() needs positions and rotations (no rig attached)');
    const pv = this.posePositions.get();
    const qv = this.poseRotations.get();
    if (p.length !== pv.length) throw new Error(`pose has ${p.length} position numbers, expected ${pv.length}`);
    if (q.length !== qv.length) throw new Error(`pose has ${q.length} rotation numbers, expected ${qv.length}`);
    pv.set(p);
    qv.set(q);
    raw.placeFromPose();
  }

  /** Polygonises a fixed box instead of the sources' support box (surfaces are cut at its sides). */
  setBounds(min: readonly [number, number, number], max: readonly [number, number, number]): void {
    this.live().setBounds(min[0], min[1], min[2], max[0], max[1], max[2]);
  }

  /** Back to the box derived from the sources. */
  clearBounds(): void {
    this.live().clearBounds();
  }

  /**
   * Polygonises the field into the WASM-owned buffers (one call per frame). Pass `out` to have
   * the counts written into it (no allocation in a frame loop); otherwise a new object.
   * @throws Error on a bad iso / resolution or a grid above 1024 cells per axis
   */
  polygonize(options: PolygonizeOptions = {}, out: PolygonizeResult = { vertices: 0, triangles: 0, overflow: false }): PolygonizeResult {
    const raw = this.live();
    raw.polygonize(options.iso ?? 0, options.cellSize ?? 0, options.resolution ?? 0);
    out.vertices = raw.vertexCount;
    out.triangles = raw.triangleCount;
    out.overflow = raw.overflow;
    return out;
  }

  get vertexCount(): number {
    return this.live().vertexCount;
  }

  get triangleCount(): number {
    return this.live().triangleCount;
  }

  get overflow(): boolean {
    return this.live().overflow;
  }

  /** The vertex capacity now (the views hold 3 × this); it doubles when a mesh does not fit. */
  get maxVertices(): number {
    return this.live().maxVertices;
  }

  /** The triangle capacity now. */
  get maxTriangles(): number {
    return this.live().maxTriangles;
  }

  /** The capacities the buffers may grow to (the options' `maxVertices`, `maxTriangles`). */
  get limits(): { vertices: number; triangles: number } {
    const r = this.live();
    return { vertices: r.vertexLimit, triangles: r.triangleLimit };
  }

  /** Bytes of WASM memory held by the mesh buffers now. */
  get bufferBytes(): number {
    return this.live().bufferBytes;
  }

  get sourceCount(): number {
    return this.live().sourceCount;
  }

  /** Last grid: cells [x, y, z], cell size (m), bricks in the box, touched by a source, evaluated. */
  gridStats(): { cells: [number, number, number]; cellSize: number; bricks: number; touched: number; evaluated: number } {
    const s = this.live().gridStats();
    const G = GRID_STATS;
    return { cells: [s[G.CELLS]!, s[G.CELLS + 1]!, s[G.CELLS + 2]!], cellSize: s[G.CELL_SIZE]!, bricks: s[G.BRICKS]!, touched: s[G.TOUCHED]!, evaluated: s[G.EVALUATED]! };
  }

  /** Vertex positions (x, y, z, metres): a full-capacity view; the first `vertexCount` are valid. */
  positions(): Float32Array {
    return this.positionsView.get();
  }

  /** Unit outward normals, 3 per vertex (view, as `positions`). */
  normals(): Float32Array {
    return this.normalsView.get();
  }

  /** Linear RGB colours, 3 per vertex (view, as `positions`). */
  colors(): Float32Array {
    return this.colorsView.get();
  }

  /** Triangle indices, counter-clockwise from outside; the first `3 · triangleCount` are valid. */
  indices(): Uint32Array {
    return this.indicesView.get();
  }

  /**
   * Skinning weights of the mesh made by the last `polygonize` (for a skinned export, not per
   * frame): four bone indices per vertex in the rig's bone order, and their weights (summing to
   * 1), from each source's contribution within the blend set that makes the surface there.
   * Copies. Only for a body made from a document (`Body.forRig`).
   * @throws Error for a body not bound to a rig
   */
  skinWeights(): { joints: Uint16Array; weights: Float32Array } {
    const raw = this.live();
    const n = raw.skinWeights();
    const memory = wasmExports().memory.buffer;
    return {
      joints: new Uint16Array(memory, raw.skinJointsPtr(), 4 * n).slice(),
      weights: new Float32Array(memory, raw.skinWeightsPtr(), 4 * n).slice(),
    };
  }

  /** Frees the WASM object; the instance is unusable afterwards. Safe to call twice. */
  dispose(): void {
    this.raw?.free();
    this.raw = null;
    this.rig = null;
  }
}
