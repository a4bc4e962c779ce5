// The metaball look: the character's body polygonised by WASM each frame and copied into a
// vertex-coloured mesh (DynamicMesh) that starts at the body's buffers' size and grows with
// them, up to the body's limits. A failed frame keeps the last good mesh and is reported once
// per new message.

import { Group, Mesh, MeshStandardMaterial, Vector3, type Box3 } from 'three';
import type { Character } from '../character.js';
import type { PolygonizeOptions, PolygonizeResult } from '../body.js';
import { DynamicMesh } from '../render/dynamic-buffers.js';
import { errorMessage, FrameErrors, type ViewerCallbacks } from './callbacks.js';
import type { CharacterLook } from './character-look.js';
import type { ViewerSettings } from './settings.js';

const _v = new Vector3();

export class MetaballLook implements CharacterLook {
  readonly object = new Group();
  private readonly material = new MeshStandardMaterial({ vertexColors: true, roughness: 0.42, metalness: 0 });
  private mesh: DynamicMesh | null = null;
  private meshObject: Mesh | null = null;
  /** Reused every frame (no allocation in the frame loop). */
  private readonly options: PolygonizeOptions = {};
  private readonly result: PolygonizeResult = { vertices: 0, triangles: 0, overflow: false };
  private readonly errors: FrameErrors;

  constructor(callbacks: ViewerCallbacks) {
    this.errors = new FrameErrors(callbacks);
  }

  /** Sizes the mesh for the character's body (kept, with its growth, when the limits are the same). */
  attach(character: Character): void {
    const body = character.body;
    const { vertices: v, triangles: t } = body.limits;
    if (this.mesh && this.mesh.maxVertices === v && this.mesh.maxTriangles === t) return;
    if (this.meshObject) this.object.remove(this.meshObject);
    this.mesh?.dispose();
    this.mesh = new DynamicMesh(v, t, body.maxVertices, body.maxTriangles, true);
    this.meshObject = new Mesh(this.mesh.geometry, this.material);
    this.meshObject.castShadow = true;
    this.meshObject.receiveShadow = true;
    this.meshObject.frustumCulled = false;
    this.object.add(this.meshObject);
  }

  update(character: Character, settings: Readonly<ViewerSettings>): number {
    this.object.visible = settings.showBody;
    this.material.wireframe = settings.wireframe;
    if (!settings.showBody || !this.mesh) return 0;
    try {
      const { cellSize, resolution, iso } = settings;
      const o = this.options;
      o.iso = iso;
      o.cellSize = cellSize > 0 ? cellSize : undefined;
      o.resolution = cellSize <= 0 && resolution > 0 ? resolution : undefined;
      const r = character.polygonize(o, this.result);
      const b = character.body;
      this.mesh.update(b.positions(), b.normals(), b.indices(), r.vertices, r.triangles, b.colors());
      this.errors.ok();
      return r.triangles;
    } catch (e) {
      this.errors.fail(`${errorMessage(e)}; the viewer keeps the last good frame`);
      return 0;
    }
  }

  bounds(character: Character, out: Box3): Box3 {
    out.makeEmpty();
    // The mesh of this pose now (a millisecond or so; the last frame's may be another
    // character's: a new one is framed before its first frame).
    try {
      character.polygonize(this.options, this.result);
    } catch {
      return out; // a body that cannot be meshed (the frame says why): framed by its joints
    }
    const p = character.body.positions();
    for (let i = 0; i < 3 * this.result.vertices; i += 3) out.expandByPoint(_v.set(p[i]!, p[i + 1]!, p[i + 2]!));
    return out;
  }

  /** The mesh's attributes (null before a character): their capacity and bytes. */
  get dynamicMesh(): DynamicMesh | null {
    return this.mesh;
  }

  dispose(): void {
    this.mesh?.dispose();
    this.material.dispose();
  }
}
