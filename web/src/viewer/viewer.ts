// A Skeg viewer: one character on a stage, in interactive mode (drag joints, pins, root) or
// walk mode (keyboard walking, rails, follow camera). Shared by the demo app and the
// <skeg-viewer> element. The Viewer is a coordinator: each feature is a module with one job
// (character-loader, pointer-posing, key-actions, camera-rig, status-line, the character's
// look, ik-step, walk-view, frame-times), and the Viewer owns the character, the settings and
// the frame. Per frame: one IK call (gait tick or solve), one mesh call (place + polygonise),
// copies into attributes (grown only when a mesh needs more), one render; nothing allocated.

import { Box3, Vector3 } from 'three';
import type { Character, CharacterDocument } from '../character.js';
import type { SolveResult } from '../rig.js';
import type { KeyAction } from '../controls/keys.js';
import { SkeletonView } from '../render/skeleton-view.js';
import { PoseRecorder } from '../anim/pose-recorder.js';
import { documentRoot } from '../anim/clips.js';
import { report, type ViewerCallbacks } from './callbacks.js';
import { CameraRig } from './camera-rig.js';
import { CharacterLoader, isGltfUrl } from './character-loader.js';
import type { CharacterLook } from './character-look.js';
import { FrameTimer, type FrameTimes } from './frame-times.js';
import { IkStep } from './ik-step.js';
import { jointExtent, jointPosition } from './joints.js';
import { KeyActions } from './key-actions.js';
import { KeyboardPosing } from './keyboard-posing.js';
import { MetaballLook } from './metaball-look.js';
// The export code (glTF-Transform, BVH, the skinned body) loads on the first export only.
import type { AnimationExportOptions } from './animation-export.js';
import type { RiggedGltf } from '../gltf/load.js';
import { ImportedFile } from './imported-file.js';
import type { HumanoidRoles } from '../gltf/humanoid.js';
import { PointerPosing } from './pointer-posing.js';
import { BuildMode } from './build-mode.js';
import { DEFAULT_SETTINGS, type ViewerMode, type ViewerSettings } from './settings.js';
import { Stage, type StageOptions } from './stage.js';
import { StatusLine } from './status-line.js';
import { WalkView } from './walk-view.js';
import { ViewerHistory } from '../session/viewer-history.js';

// The viewer's vocabulary, named here for the public entry (web/src/index.ts).
export { CHARACTER_NAMES } from '../characters.js';
export { DEFAULT_SETTINGS, type ViewerMode, type ViewerSettings } from './settings.js';
export type { ViewerCallbacks } from './callbacks.js';
export type { FrameTimes } from './frame-times.js';
export { characterUrl, fetchCharacter } from './character-loader.js';

const MAX_JOINTS = 512;

const _v = new Vector3();
const _box = new Box3();

export class Viewer {
  readonly stage: Stage;
  settings: ViewerSettings;
  character: Character | null = null;
  /** The last interactive solve (null in walk mode or when idle). */
  get lastSolve(): SolveResult | null { return this.ik.lastSolve; }
  /** Frames drawn so far. */
  frames = 0;
  paused = false;

  private readonly loader: CharacterLoader;
  private readonly statusLine: StatusLine;
  private readonly cameraRig: CameraRig;
  private readonly posing: PointerPosing;
  private readonly keys: KeyActions;
  /** Build mode: growing the character out of balls. */
  readonly build: BuildMode;
  private framing = true;
  /** Keyboard posing ([ ] select, arrows and PageUp/PageDown move, Enter pins). */
  readonly keyPosing: KeyboardPosing;
  /** An imported glTF's loading, clips and mapping. */
  private readonly imported: ImportedFile;
  /** The metaball body, the look of characters from Skeg files. */
  private readonly metaballLook: MetaballLook;
  /** The current character's look: the metaball body, or an imported file's skinned meshes. */
  private look: CharacterLook;
  private readonly skeleton = new SkeletonView(MAX_JOINTS, 0.022);
  /** The walk's rails, shadow, steps, follow and status, each frame. */
  private readonly walkView: WalkView;
  private readonly timer = new FrameTimer();
  /** The last 10 s of the character's motion, for "export the last seconds". */
  readonly recording = new PoseRecorder(10, 30);
  private readonly ik: IkStep;
  /** Undo / redo (session/viewer-history.ts): a step per drag, root change, reset, load, edit. */
  readonly history: ViewerHistory;
  private disposed = false;

  constructor(container: HTMLElement, settings: Partial<ViewerSettings> = {}, readonly callbacks: ViewerCallbacks = {}, background?: string, stage: StageOptions = {}) {
    this.settings = { ...DEFAULT_SETTINGS, ...settings };
    this.stage = new Stage(container, { ...stage, background });
    this.loader = new CharacterLoader(callbacks);
    this.statusLine = new StatusLine(callbacks);
    this.cameraRig = new CameraRig(this.stage);
    this.history = new ViewerHistory(this, callbacks);
    this.posing = new PointerPosing(this.canvas, this.stage.camera, this.skeleton, this, this.statusLine, this.history.posingCallbacks);
    this.build = new BuildMode(this.canvas, this.stage.camera, this, this.skeleton, this.statusLine, callbacks, {
      onEdit: (label) => {
        this.commitEdit(label);
        callbacks.onBuildEdit?.(label);
      },
    });
    this.keyPosing = new KeyboardPosing(this, this.posing, this.stage.camera, this.statusLine);
    this.imported = new ImportedFile(this, { status: this.statusLine, posing: this.posing, history: this.history, look: () => this.look });
    this.keys = new KeyActions(this, this.cameraRig);
    // Skeg characters look like their metaball body; an imported glTF brings its own look.
    this.metaballLook = new MetaballLook(callbacks);
    this.look = this.metaballLook;
    this.ik = new IkStep(callbacks);
    this.walkView = new WalkView(this.stage, this.cameraRig, this.statusLine, callbacks);
    this.stage.scene.add(this.skeleton.group, this.walkView.object, this.look.object, this.build.object);
  }

  /** The canvas (focusable: keys go to it when the owner wires them). */
  get canvas(): HTMLCanvasElement {
    return this.stage.canvas;
  }

  /** The status line's text. */
  get status(): string {
    return this.statusLine.text;
  }

  get times(): FrameTimes {
    return this.timer.times;
  }

  /** Joints pinned by the user (indices), each held by a goal. */
  get pins(): Map<number, number> {
    return this.posing.pins;
  }

  /**
   * The selected joint (a tap on it, or [ ] in interactive mode) and whether it is pinned or the
   * root, or null: what the toolbar's Pin and Root act on; `onSelect` tells of each change.
   */
  get selection(): { joint: string; pinned: boolean; root: boolean } | null {
    const c = this.character;
    const j = this.posing.selected;
    if (!c || this.settings.mode !== 'interactive' || j < 0 || j >= c.rig.jointCount) return null;
    const joint = c.rig.jointNames[j]!;
    return { joint, pinned: this.posing.pins.has(j), root: c.rig.root === joint };
  }

  // ---- characters ----

  /**
   * Loads a character by name (built-in) or URL: a character file, or a rigged glTF (.glb,
   * .gltf with embedded buffers). On error the current one stays.
   */
  async load(nameOrUrl: string, base?: string | URL): Promise<Character> {
    if (isGltfUrl(nameOrUrl)) {
      const url = new URL(nameOrUrl, base ?? globalThis.location?.href);
      const bytes = await this.loader.fetchBytes(url);
      return this.loadGltf(bytes, decodeURIComponent(url.pathname.replace(/^.*\//, '')) || url.href);
    }
    const character = this.setCharacter(await this.loader.fetch(nameOrUrl, base));
    this.history.commit(`load ${character.name}`);
    return character;
  }

  /**
   * Shows a rigged glTF (the bytes of `fileName`) as the character: its skins become the rig,
   * its meshes the look (see web/src/gltf/, imported-file.ts). On error (no skin, a broken file)
   * the current character stays and the message names the file.
   */
  loadGltf(bytes: ArrayBuffer, fileName: string): Promise<Character> {
    return this.imported.load(bytes, fileName);
  }

  /**
   * The character as an animated, skinned .glb (see animation-export.ts): the keyframes given,
   * else the walk, else the current pose (an imported file: itself with that clip added).
   */
  async exportAnimation(options?: AnimationExportOptions): Promise<{ bytes: Uint8Array; note: string }> {
    const character = this.requireCharacter();
    const look = this.look;
    const { animationGlb } = await import('./animation-export.js');
    return animationGlb(character, look, options);
  }

  /** The clips of an imported glTF ([] for other characters), and the one playing or paused (or null). */
  get clips(): readonly string[] { return this.imported.clips; }
  get clip(): { name: string; paused: boolean; time: number } | null { return this.imported.clip; }

  /** Plays an imported file's clip (null stops it); `pause` holds its frame, to pose from. @throws Error for no such clip */
  playClip(name: string | null, pause = false): void {
    this.imported.playClip(name, pause);
  }

  /** An imported character's humanoid mapping (role → joint), or null; `setMapping` derives the walk again (remapCharacter, which throws for a joint it does not have). */
  get mapping(): HumanoidRoles | null { return this.imported.mapping; }
  setMapping(roles: HumanoidRoles): void {
    this.imported.setMapping(roles);
  }

  /** The rigged glTF the current character was imported from, or null. */
  get importedGltf(): RiggedGltf | null { return this.imported.file; }

  /**
   * Replaces the character with one built from `doc` (object or JSON text), drawn by `look`
   * (default: the metaball body; the current imported look when `doc` is the current
   * character's document, as on reset and mode changes).
   * @throws Error (and reports it through onError) when the file is invalid; the current
   *   character stays
   */
  setCharacter(input: CharacterDocument | string, look?: CharacterLook): Character {
    const character = this.loader.build(input, this.settings);
    const next = look ?? (this.character && input === this.character.document ? this.look : this.metaballLook);
    if (next !== this.look) {
      this.stage.scene.remove(this.look.object);
      if (this.look !== this.metaballLook) this.look.dispose();
      this.look = next;
      this.stage.scene.add(next.object);
    }
    this.character?.dispose();
    this.character = character;
    this.recording.reset(documentRoot(character.rig, character.document.skeleton));
    this.walkView.attach(character);
    this.ik.lastSolve = null;
    this.look.attach(character);
    this.applySolverSettings();
    this.posing.attach();
    this.build.attach();
    if (this.framing) this.resetCamera();
    this.keys.syncWalking();
    this.update(0);
    this.statusLine.loaded(character, this.settings.mode);
    this.callbacks.onCharacter?.(character);
    return character;
  }

  /** A builder edit: `setCharacter(doc)` with the camera left where it is. */
  rebuild(doc: CharacterDocument | string): Character {
    this.framing = false;
    try {
      return this.setCharacter(doc);
    } finally {
      this.framing = true;
    }
  }

  /** Rebuilds the character from its file (rest pose), keeping settings. */
  reset(): void {
    if (this.character) this.setCharacter(this.character.document);
    this.history.commit('reset');
  }

  /** Undo / redo (every mode; false when there is none); `commitEdit`: an edit (builder, import, keyframe) as one step. */
  undo(): boolean { return this.history.undo(); }
  redo(): boolean { return this.history.redo(); }
  get canUndo(): boolean { return this.history.canUndo; }
  get canRedo(): boolean { return this.history.canRedo; }
  commitEdit(label: string): boolean { return this.history.commit(label); }
  /** For the history: no undo during a pointer drag; a joint held by the keys is let go first. */
  settleForUndo(): boolean {
    if (this.posing.dragging || this.build.dragging) return false;
    this.keyPosing.release();
    return true;
  }

  // ---- settings ----

  /** Changes settings; a kernel change rebuilds the character (rest pose). */
  applySettings(patch: Partial<ViewerSettings>): void {
    const before = this.settings;
    this.settings = { ...before, ...patch };
    if (patch.mode !== undefined && patch.mode !== before.mode) this.enterMode(patch.mode);
    if (patch.autoWalk !== undefined && patch.autoWalk !== before.autoWalk) this.keys.syncWalking();
    if ((patch.kernel !== undefined && patch.kernel !== before.kernel) || (patch.iso !== undefined && before.kernel === 'inverseSquare' && patch.iso !== before.iso)) {
      if (this.character) {
        try {
          this.setCharacter(this.character.document);
        } catch {
          this.settings = { ...this.settings, kernel: before.kernel };
        }
      }
    }
    this.applySolverSettings();
    if (patch.naturalPosing !== undefined || patch.mode !== undefined) this.posing.applyMobility();
    this.posing.refresh();
    this.callbacks.onSettings?.(this.settings);
  }

  private applySolverSettings(): void {
    if (!this.character) return;
    try {
      this.character.rig.setSettings({ dampingGain: this.settings.damping });
    } catch (e) {
      report(this.callbacks, e);
    }
  }

  private enterMode(mode: ViewerMode): void {
    const c = this.character;
    if (!c) return;
    this.posing.end();
    this.keys.forgetHeld();
    if (mode === 'walk' || mode === 'build') {
      // The walk starts from the rest pose, standing on its rails; building edits the rest pose.
      this.setCharacter(c.document);
      this.build.showHint();
    } else {
      c.gait?.setWalking(false);
      c.gait?.finish();
      c.rig.clearGoals();
      this.posing.pins.clear(); // their goals went with the rest
      this.statusLine.set('drag a joint; Shift+click pins it, Alt+click makes it the root');
    }
  }

  // ---- posing and walking (the feature modules do the work) ----

  /** Pins (or unpins) a joint where it is now. */
  pinJoint(name: string, on = true): void {
    this.posing.pinJoint(name, on);
  }

  togglePin(name: string): void {
    this.posing.togglePin(name);
  }

  /** Makes `name` the root: the fixed point of every IK motion. */
  setRoot(name: string): void {
    this.posing.setRoot(name);
  }

  /** Sets the pose from bone rotations (x, y, z, w per bone) and the root's position. */
  setPose(rotations: ArrayLike<number>, rootPosition: [number, number, number]): void {
    this.requireCharacter().rig.setPose(rotations, rootPosition);
    this.update(0);
  }

  /** One walk step (switches to walk mode). */
  step(): void {
    const c = this.requireCharacter();
    if (!c.gait) throw new Error(`${c.name} has no gait: it can be posed but not walked`);
    if (this.settings.mode !== 'walk') this.applySettings({ mode: 'walk' });
    this.character!.walk();
  }

  /** Keyboard input: call from keydown and keyup; returns true when the key was used. */
  handleKey(e: KeyboardEvent, down: boolean): boolean {
    return this.keys.handleKey(e, down);
  }

  /** Forgets held keys (focus lost): continuous walking stops unless auto-walk is on. */
  releaseKeys(): void {
    this.keys.release();
  }

  /** Performs a key action (also used by the panel's buttons). */
  act(action: KeyAction): void {
    this.keys.act(action);
  }

  /** Turns user input (orbit, joint dragging) on or off; keys are the owner's to route. */
  setInteractive(on: boolean): void {
    this.cameraRig.enabled = on;
    this.posing.enabled = on;
    this.build.enabled = on;
  }

  /** Reduced motion (prefers-reduced-motion): no camera easing (orbit damping, follow drift). */
  set reducedMotion(on: boolean) {
    this.cameraRig.reducedMotion = on;
  }

  /** Frames the character (or the empty stage). */
  resetCamera(): void {
    const c = this.character;
    if (!c) return this.cameraRig.frame(null);
    this.cameraRig.frameBox(this.walkView.head(c, _v), jointExtent(c.rig.positions()), this.look.bounds(c, _box));
  }

  private requireCharacter(): Character {
    if (!this.character) throw new Error('no character is loaded');
    return this.character;
  }

  // ---- the frame ----

  /** Advances by `dt` seconds and redraws (the owner's animation loop calls this). */
  update(dt: number): void {
    const c = this.character;
    if (this.disposed) return;
    if (!c) {
      this.stage.render(); // an empty stage (e.g. the first character failed to load)
      return;
    }
    const t0 = performance.now();
    this.ik.run(c, dt, this.settings, this.look);
    this.recording.record(c.rig, dt);
    const t1 = performance.now();
    const triangles = this.look.update(c, this.settings);
    const t2 = performance.now();
    // Interactive and build modes always show the skeleton: its joints are what the user drags.
    const skeleton = this.settings.showSkeleton || this.settings.mode !== 'walk';
    this.skeleton.group.visible = skeleton;
    if (skeleton) this.skeleton.update(c.rig.positions(), c.rig.bones());
    this.walkView.update(c, this.settings, this.look, this.lastSolve, this.ik.settled);
    this.stage.render();
    this.timer.record(this.frames === 0, t0, t1, t2, performance.now(), triangles);
    this.frames++;
  }

  /** Runs `update` from requestAnimationFrame until `stop()`. */
  start(): void {
    this.stage.surface.setAnimationLoop((now) => {
      const dt = this.timer.tick(now);
      if (!this.paused) this.update(dt);
    });
  }

  stop(): void {
    this.stage.surface.setAnimationLoop(null);
    this.timer.stop();
  }

  /** A joint's position on the canvas in CSS pixels (for tests and tooltips). */
  jointScreenPosition(name: string): [number, number] {
    const c = this.requireCharacter();
    jointPosition(c, c.rig.jointIndex(name), _v).project(this.stage.camera);
    const canvas = this.canvas;
    return [((_v.x + 1) / 2) * canvas.clientWidth, ((1 - _v.y) / 2) * canvas.clientHeight];
  }

  /** Releases the character, GPU resources, listeners and the WebGL context. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.stop();
    this.posing.dispose();
    this.build.dispose();
    this.character?.dispose();
    this.character = null;
    this.skeleton.dispose();
    if (this.look !== this.metaballLook) this.look.dispose();
    this.metaballLook.dispose();
    this.walkView.dispose();
    this.stage.dispose();
  }
}
