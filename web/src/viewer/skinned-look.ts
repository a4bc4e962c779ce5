// The look of an imported rigged glTF: its own skinned meshes, materials and textures, posed
// each frame from Skeg's solved pose (bone rotations and joint positions written into the file's
// joint nodes by SkinPoser; three.js skins the meshes on the GPU). It also plays the file's own
// clips (three.js AnimationMixer): while one plays, the clip poses the nodes and Skeg's rig is
// read back from them, so pausing leaves the rig on that frame, ready to be posed from there.
// With "feet locked while playing" (FootLock), the feet that are down hold where they landed.

import { AnimationMixer, type Box3 } from 'three';
import type { Character } from '../character.js';
import type { RiggedGltf } from '../gltf/load.js';
import { SkinPoser } from '../gltf/skin-pose.js';
import { mapHumanoid, poseRoot } from '../gltf/humanoid.js';
import type { NodeClip } from '../io/rigged-gltf.js';
import type { ExportClip } from '../io/node-plan.js';
import { recordedNodeClip } from '../gltf/recorded-clip.js';
import { errorMessage, FrameErrors, type ViewerCallbacks } from './callbacks.js';
import type { CharacterLook } from './character-look.js';
import { characterFront } from '../gltf/hinge-limits.js';
import { CONTACT_SHARE, FootLock, legChain, SWING_LEGS_PER_SECOND } from './foot-lock.js';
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
  /** The file's clip names, in file order. */
  readonly clipNames: readonly string[];
  /** The joint clips are read from (the hips): clips translate it, not the joints below. */
  readonly clipRootName: string;
  /** Made before anything poses the file, so it holds the file's own rest pose. */
  private readonly poser: SkinPoser;
  private readonly errors: FrameErrors;
  private readonly meshes: Drawable[] = [];
  private readonly triangles: number;
  private wireframe = false;
  private mixer: AnimationMixer | null = null;
  private clip: string | null = null;
  private paused = false;
  private readonly rotations: Float32Array;
  private readonly root = new Float32Array(3);
  /** The feet the clip's foot locking holds (none when the names say no feet). */
  private readonly feet: readonly string[];
  private readonly front: readonly [number, number, number];
  private lock: FootLock | null = null;
  /** The setting, as the last frame's `update` saw it. */
  private lockFeet = false;
  /** Foot locking moved the rig this frame: the nodes must take the solved pose. */
  private locked = false;

  constructor(readonly imported: RiggedGltf, callbacks: ViewerCallbacks) {
    this.object = imported.object;
    this.poser = new SkinPoser(imported.rig);
    this.errors = new FrameErrors(callbacks);
    this.clipNames = imported.gltf.animations.map((a) => a.name);
    this.clipRootName = poseRoot(imported.rig.skeleton, mapHumanoid(imported.rig.skeleton));
    this.rotations = new Float32Array(4 * imported.rig.skeleton.bones.length);
    const map = mapHumanoid(imported.rig.skeleton);
    this.feet = [map.leftFoot, map.rightFoot].filter((f): f is string => f !== undefined);
    this.front = characterFront(imported.rig.skeleton, map);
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

  /** The clip playing or paused, or null. */
  get playing(): { name: string; paused: boolean; time: number } | null {
    const action = this.clip && this.mixer ? this.mixer.existingAction(this.imported.gltf.animations.find((a) => a.name === this.clip)!) : null;
    return this.clip ? { name: this.clip, paused: this.paused, time: action?.time ?? 0 } : null;
  }

  /**
   * Plays clip `name` from its start on `character` (built on this file's rig), which is rooted
   * at the hips while it plays.
   * @throws Error naming the clips the file has
   */
  play(name: string, character: Character): void {
    const clip = this.imported.gltf.animations.find((a) => a.name === name);
    if (!clip) throw new Error(`${this.imported.fileName} has no clip '${name}' (it has ${this.clipNames.length === 0 ? 'none' : this.clipNames.join(', ')})`);
    this.stop();
    this.mixer = new AnimationMixer(this.imported.gltf.scene);
    const action = this.mixer.clipAction(clip);
    action.play();
    this.clip = name;
    this.paused = false;
    character.rig.clearGoals();
    character.rig.setRoot(this.clipRootName);
    this.lock = this.feet.length > 0 ? this.footLock(character, clip.duration, (t) => { action.time = t; this.mixer!.update(0); }) : null;
    action.time = 0;
    this.mixer.update(0);
  }

  /** The foot lock of a clip of `duration` seconds: each foot's contact band from its heights over the clip (`seek` poses a time). */
  private footLock(character: Character, duration: number, seek: (t: number) => void): FootLock {
    const rig = character.rig;
    const low = this.feet.map(() => Infinity);
    const high = this.feet.map(() => -Infinity);
    for (let i = 0; i <= 48; i++) {
      seek((duration * i) / 48);
      this.readPose(character);
      this.feet.forEach((f, k) => {
        const y = rig.jointPosition(f)[1];
        low[k] = Math.min(low[k]!, y);
        high[k] = Math.max(high[k]!, y);
      });
    }
    const legs = this.feet.map((joint) => legChain(rig, joint, this.clipRootName));
    const feet = this.feet.map((joint, k) => {
      const hip = rig.jointPosition(this.pathUp(rig, joint, legs[k]!));
      const leg = Math.hypot(...rig.jointPosition(joint).map((v, i) => v - hip[i]!));
      return { joint, chain: legs[k]!, contactHeight: low[k]! + CONTACT_SHARE * (high[k]! - low[k]!), swingSpeed: SWING_LEGS_PER_SECOND * leg };
    });
    return new FootLock(feet, this.front);
  }

  /** The joint `bones` bones up from `joint` towards the clip's root. */
  private pathUp(rig: Character['rig'], joint: string, bones: number): string {
    const parents = new Map<string, string>();
    for (const [a, b] of this.imported.rig.skeleton.bones) parents.set(b, a);
    let at = joint;
    for (let i = 0; i < bones && parents.has(at); i++) at = parents.get(at)!;
    return rig.jointIndex(at) >= 0 ? at : joint;
  }

  /** Skeg's pose from the file's nodes as the clip left them, its root moved by the foot lock's root motion. */
  private readPose(character: Character): void {
    this.poser.read(this.rotations, character.rig.jointIndex(this.clipRootName), this.root);
    const o = this.lock?.offset ?? [0, 0, 0];
    character.rig.setPose(this.rotations, [this.root[0]! + o[0], this.root[1]! + o[1], this.root[2]! + o[2]]);
  }

  /** Turns foot locking on or off (the viewer's `lockFeet` setting; also read each frame by `update`). */
  setLockFeet(on: boolean): void {
    this.lockFeet = on;
  }

  /** True while a clip plays (or is paused) with its feet locked: the character travels with its root motion. */
  get travelling(): boolean {
    return this.locked && this.mixer !== null;
  }

  /** The foot lock of the clip playing, if any (its root motion and contacts). */
  get footLocking(): FootLock | null {
    return this.lock;
  }

  /** Pauses (or resumes) the clip: paused, the rig stays on the frame and can be posed from there. */
  pause(on = true): void {
    if (this.clip) this.paused = on;
  }

  /** Stops the clip; the pose stays where it was. */
  stop(): void {
    this.mixer?.stopAllAction();
    this.mixer = null;
    this.clip = null;
    this.paused = false;
    this.lock = null;
    this.locked = false;
  }

  /** While a clip plays: advances it and reads Skeg's pose back from the file's nodes. */
  advance(character: Character, dt: number): boolean {
    if (!this.mixer || this.paused) return false;
    this.mixer.update(dt);
    this.readPose(character);
    this.locked = this.lockFeet && this.lock !== null;
    if (this.locked) this.lock!.apply(character.rig, dt);
    else this.lock?.observe(character.rig, dt);
    return true;
  }

  bounds(_character: Character, out: Box3): Box3 {
    // Precise: the skinned vertices where the pose puts them, not the bind-pose boxes.
    this.object.updateMatrixWorld(true);
    return out.setFromObject(this.object, true);
  }

  /** A character built on this file's rig: back to the file's rest pose. */
  attach(_character: Character): void {
    this.stop();
    this.poser.reset();
  }

  update(character: Character, settings: Readonly<ViewerSettings>): number {
    this.object.visible = settings.showBody;
    this.lockFeet = settings.lockFeet;
    if (settings.wireframe !== this.wireframe) {
      this.wireframe = settings.wireframe;
      for (const m of this.meshes) for (const material of [m.material ?? []].flat()) material.wireframe = settings.wireframe;
    }
    if (!settings.showBody) return 0;
    // A playing clip has posed the nodes itself (advance read Skeg's rig from them), unless
    // the foot lock moved the rig after.
    if (this.mixer && !this.paused && !this.locked) return this.triangles;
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

  /**
   * The viewer's recording of `character` (built on this file's rig) as a clip of the file's
   * joint nodes (for `riggedGlb`); the pose drawn now stays as it is.
   * @throws Error for an empty recording or one made on another character
   */
  recordingClip(character: Character, clip: ExportClip, name = clip.name): NodeClip {
    return recordedNodeClip(this.poser, character.document.skeleton, clip, name);
  }

  /** Puts the file's nodes back at rest; the meshes and textures stay the file's (the owner may show it again). */
  dispose(): void {
    this.stop();
    this.poser.reset();
  }
}
