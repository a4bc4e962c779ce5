// The look of an imported rigged glTF: its own skinned meshes, materials and textures, posed
// each frame from Skeg's solved pose (bone rotations and joint positions written into the file's
// joint nodes by SkinPoser; three.js skins the meshes on the GPU).

import type { Character } from '../character.js';
import type { RiggedGltf } from '../gltf/load.js';
import { SkinPoser } from '../gltf/skin-pose.js';
import type { NodeClip } from '../io/rigged-gltf.js';
import { errorMessage, FrameErrors, type ViewerCallbacks } from './callbacks.js';
import type { CharacterLook } from './character-look.js';
import type { ViewerSettings } from './settings.js';

interface Drawable {
  isMesh?: boolean;
  castShadow: boolean;
  receiveShadow: boolean;
  frustumCulled: boolean;
  geometry?: { index: { count: number } | null; getAttribute(n: string): { count: number } };
  material?: { wireframe?: boolean } | { wireframe?: boolean }[];
}

export class SkinnedLook implements CharacterLook {
  readonly object;
  /** Made before anything poses the file, so it holds the file's own rest pose. */
  private readonly poser: SkinPoser;
  private readonly errors: FrameErrors;
  private readonly meshes: Drawable[] = [];
  private readonly triangles: number;
  private wireframe = false;

  constructor(readonly imported: RiggedGltf, callbacks: ViewerCallbacks) {
    this.object = imported.object;
    this.poser = new SkinPoser(imported.rig);
    this.errors = new FrameErrors(callbacks);
    let triangles = 0;
    this.object.traverse((o) => {
      const d = o as unknown as Drawable;
      if (!d.isMesh) return;
      d.castShadow = true;
      d.receiveShadow = true;
      // Skinned meshes move away from their bind-pose bounds.
      d.frustumCulled = false;
      this.meshes.push(d);
      const g = d.geometry;
      if (g) triangles += (g.index ? g.index.count : g.getAttribute('position').count) / 3;
    });
    this.triangles = triangles;
  }

  /** A character built on this file's rig: back to the file's rest pose. */
  attach(_character: Character): void {
    this.poser.reset();
  }

  update(character: Character, settings: Readonly<ViewerSettings>): number {
    this.object.visible = settings.showBody;
    if (settings.wireframe !== this.wireframe) {
      this.wireframe = settings.wireframe;
      for (const m of this.meshes) for (const material of [m.material ?? []].flat()) material.wireframe = settings.wireframe;
    }
    if (!settings.showBody) return 0;
    try {
      this.poser.apply(character.rig.boneRotations(), character.rig.positions());
      this.errors.ok();
      return this.triangles;
    } catch (e) {
      this.errors.fail(`${errorMessage(e)}; the viewer keeps the last good pose`);
      return 0;
    }
  }

  /** The pose drawn now as a one-frame clip of the file's joint nodes (for `riggedGlb`). */
  poseClip(name: string): NodeClip {
    const nodes = this.poser.fileNodes;
    const translations = new Float32Array(3 * nodes.length);
    const rotations = new Float32Array(4 * nodes.length);
    this.poser.capture(translations, rotations, 0);
    return { name, fps: 30, nodes, translations, rotations };
  }

  /** Puts the file's nodes back at rest; the meshes and textures stay the file's (the owner may show it again). */
  dispose(): void {
    this.poser.reset();
  }
}
