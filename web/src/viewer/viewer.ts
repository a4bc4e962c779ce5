// A Skeg viewer: one character on a stage, in interactive mode (drag joints, pins, root) or
// walk mode (keyboard walking, rails, follow camera). Shared by the demo app and the
// <skeg-viewer> element. Per frame: one IK call (gait tick or solve), one mesh call
// (place + polygonise), copies into fixed-capacity attributes, one render; nothing allocated.

import {
  BufferGeometry, Float32BufferAttribute, LineBasicMaterial, LineSegments, Mesh, MeshStandardMaterial, Vector3,
} from 'three';
import { Character, parseCharacter, type CharacterDocument } from '../character.js';
import type { KernelName, PolygonizeOptions, PolygonizeResult } from '../body.js';
import type { SolveResult } from '../rig.js';
import { DynamicMesh } from '../render/dynamic-buffers.js';
import { SkeletonView } from '../render/skeleton-view.js';
import { JointDrag } from '../controls/joint-drag.js';
import { bindingFor, type KeyAction } from '../controls/keys.js';
import { Stage } from './stage.js';
import { BUILT_IN_CHARACTERS, isBuiltIn } from '../characters.js';

export { CHARACTER_NAMES } from '../characters.js';

export type ViewerMode = 'interactive' | 'walk';

/** What the panel and the URL control. */
export interface ViewerSettings {
  mode: ViewerMode;
  /** Cell size of the body's grid in metres; 0 = the character file's. */
  cellSize: number;
  /** Cells along the body's longest side (used when `cellSize` is 0); 0 = the file's. */
  resolution: number;
  /** Iso value of the body surface. */
  iso: number;
  /** Kernel of the body's sources: 'file' keeps each source's own. */
  kernel: KernelName | 'file';
  showSkeleton: boolean;
  showBody: boolean;
  wireframe: boolean;
  /** IK iterations per frame while dragging. */
  solverSteps: number;
  /** Damping gain of the solver (λ = max(λmin, gain · |error|)). */
  damping: number;
  /** Camera follows the character in walk mode. */
  follow: boolean;
  /** Walk continuously (walk mode) without a key held. */
  autoWalk: boolean;
}

export const DEFAULT_SETTINGS: ViewerSettings = {
  mode: 'walk',
  cellSize: 0,
  resolution: 0,
  iso: 0.5,
  kernel: 'file',
  showSkeleton: false,
  showBody: true,
  wireframe: false,
  solverSteps: 4,
  damping: 0.3,
  follow: true,
  autoWalk: false,
};

/** Frame-time split in milliseconds (exponential moving averages). */
export interface FrameTimes {
  ik: number;
  mesh: number;
  render: number;
  frame: number;
  fps: number;
  triangles: number;
}

export interface ViewerCallbacks {
  /** A walk step finished (`steps` completed so far). */
  onStep?(steps: number): void;
  /** A joint was dragged to `target` (model space, metres). */
  onDrag?(joint: string, target: [number, number, number]): void;
  /** Something went wrong; the viewer keeps the last good state. */
  onError?(message: string): void;
  /** The status line changed. */
  onStatus?(text: string): void;
  /** Settings changed from inside (keys). */
  onSettings?(settings: ViewerSettings): void;
  /** The character changed. */
  onCharacter?(character: Character): void;
}


const TURN_STEP = (15 * Math.PI) / 180;
const MAX_JOINTS = 512;
const EMPTY = new Float32Array(0);
const _v = new Vector3();
const _w = new Vector3();

/** The seed's 1/r² kernel with the same visible radius as the polynomial one (iso ≈ 0.5). */
function withKernel(doc: CharacterDocument, kernel: ViewerSettings['kernel'], iso: number): CharacterDocument {
  if (kernel === 'file') return doc;
  const sources = doc.body.sources.map((s) => {
    const radius = s.radius ?? 1;
    if (kernel === 'inverseSquare') {
      // Polynomial: s(1 − d²/R²)³ = iso at d ≈ 0.454 R (iso 0.5). 1/d²: strength' / d² = iso.
      const visible = 0.454 * radius;
      return { ...s, kernel, strength: (s.strength ?? 1) * iso * visible * visible };
    }
    return { ...s, kernel };
  });
  return { ...doc, body: { ...doc.body, kernel: kernel === 'three' ? 'polynomial' : kernel, sources } };
}

/** Resolves a character URL against the page. */
export function characterUrl(url: string, base: string | URL = document.baseURI): string {
  return new URL(url, base).href;
}

/**
 * A built-in character by name (no fetch), or a character file fetched from a URL, parsed,
 * with messages a user can act on.
 */
export async function fetchCharacter(nameOrUrl: string, base?: string | URL): Promise<CharacterDocument> {
  if (isBuiltIn(nameOrUrl)) return BUILT_IN_CHARACTERS[nameOrUrl];
  let url: string;
  try {
    url = characterUrl(nameOrUrl, base);
  } catch {
    throw new Error(`'${nameOrUrl}' is neither a built-in character (${Object.keys(BUILT_IN_CHARACTERS).join(', ')}) nor a URL`);
  }
  let response: Response;
  try {
    response = await fetch(url);
  } catch (e) {
    throw new Error(`could not fetch character '${nameOrUrl}' (${url}): ${e instanceof Error ? e.message : String(e)}`);
  }
  if (!response.ok) throw new Error(`could not fetch character '${nameOrUrl}': HTTP ${response.status} for ${url}`);
  const text = await response.text();
  try {
    return parseCharacter(text);
  } catch (e) {
    throw new Error(`${url}: ${e instanceof Error ? e.message : String(e)}`);
  }
}

export class Viewer {
  readonly stage: Stage;
  settings: ViewerSettings;
  character: Character | null = null;
  readonly times: FrameTimes = { ik: 0, mesh: 0, render: 0, frame: 0, fps: 0, triangles: 0 };
  /** The last interactive solve (null in walk mode or when idle). */
  lastSolve: SolveResult | null = null;
  /** Frames drawn so far. */
  frames = 0;
  status = '';
  /** Joints pinned by the user (indices), each held by a goal. */
  readonly pins = new Map<number, number>();
  paused = false;

  private readonly skeleton = new SkeletonView(MAX_JOINTS, 0.022);
  private bodyMesh: DynamicMesh | null = null;
  private bodyObject: Mesh | null = null;
  private readonly bodyMaterial = new MeshStandardMaterial({ vertexColors: true, roughness: 0.42, metalness: 0 });
  private readonly rails: LineSegments;
  private readonly railPositions = new Float32Array(12);
  private readonly drag: JointDrag;
  /** Reused every frame by the mesh step (no allocation in the frame loop). */
  private readonly meshOptions: PolygonizeOptions = {};
  private readonly meshResult: PolygonizeResult = { vertices: 0, triangles: 0, overflow: false };
  private dragGoal = -1;
  private walkHeld = new Set<string>();
  private lastSteps = 0;
  private lastTime = -1;
  private readonly followOffset = new Vector3();
  private disposed = false;
  /** The last IK-step and mesh-step errors reported ('' after a good step). */
  private ikError = '';
  private meshError = '';

  constructor(container: HTMLElement, settings: Partial<ViewerSettings> = {}, readonly callbacks: ViewerCallbacks = {}, background?: string) {
    this.settings = { ...DEFAULT_SETTINGS, ...settings };
    this.stage = new Stage(container, { background });
    this.stage.scene.add(this.skeleton.group);
    const railGeometry = new BufferGeometry();
    railGeometry.setAttribute('position', new Float32BufferAttribute(this.railPositions, 3));
    this.rails = new LineSegments(railGeometry, new LineBasicMaterial({ color: 0xffd27a, transparent: true, opacity: 0.75 }));
    this.rails.frustumCulled = false;
    this.stage.scene.add(this.rails);
    this.drag = new JointDrag(this.stage.renderer.domElement, this.stage.camera, {
      positions: () => (this.character && this.settings.mode === 'interactive' ? this.character.rig.positions() : EMPTY),
      onHover: (j) => this.refreshJointStates(j),
      onStart: (j, e) => this.startDrag(j, e),
      onMove: (j, target) => this.moveDrag(j, target),
      onEnd: () => this.endDrag(),
    });
  }

  /** The canvas (focusable: keys go to it when the owner wires them). */
  get canvas(): HTMLCanvasElement {
    return this.stage.renderer.domElement;
  }

  // ---- characters ----

  /** Loads a character by name (built-in) or URL; on error the current one stays. */
  async load(nameOrUrl: string, base?: string | URL): Promise<Character> {
    const doc = await fetchCharacter(nameOrUrl, base).catch((e: unknown) => this.fail(e));
    return this.setCharacter(doc);
  }

  /**
   * Replaces the character with one built from `doc` (object or JSON text).
   * @throws Error (and reports it through onError) when the file is invalid; the current
   *   character stays
   */
  setCharacter(input: CharacterDocument | string): Character {
    let character: Character;
    try {
      const doc = parseCharacter(input);
      character = Character.fromJSON(withKernel(doc, this.settings.kernel, this.settings.iso));
      // Keep the original document (not the kernel-converted one) for later rebuilds.
      (character as { document: CharacterDocument }).document = doc;
    } catch (e) {
      this.fail(e);
    }
    this.character?.dispose();
    this.character = character;
    this.pins.clear();
    this.dragGoal = -1;
    this.lastSteps = 0;
    this.lastSolve = null;
    this.ensureMeshCapacity(character);
    this.applySolverSettings();
    this.skeleton.clearStates();
    this.refreshJointStates(-1);
    this.resetCamera();
    this.updateWalking();
    this.update(0);
    this.setStatus(`${character.name}: ${this.settings.mode === 'walk' ? (character.gait ? 'Space to step, hold W to walk' : 'no gait: switch to interactive mode') : 'drag a joint'}`);
    this.callbacks.onCharacter?.(character);
    return character;
  }

  private fail(e: unknown): never {
    const message = e instanceof Error ? e.message : String(e);
    this.callbacks.onError?.(message);
    throw e instanceof Error ? e : new Error(message);
  }

  private ensureMeshCapacity(character: Character): void {
    const v = character.body.maxVertices;
    const t = character.body.maxTriangles;
    if (this.bodyMesh && this.bodyMesh.maxVertices === v && this.bodyMesh.maxTriangles === t) return;
    if (this.bodyObject) this.stage.scene.remove(this.bodyObject);
    this.bodyMesh?.dispose();
    this.bodyMesh = new DynamicMesh(v, t);
    this.bodyMesh.geometry.setAttribute('color', this.bodyMesh.colorAttribute());
    this.bodyObject = new Mesh(this.bodyMesh.geometry, this.bodyMaterial);
    this.bodyObject.castShadow = true;
    this.bodyObject.receiveShadow = true;
    this.bodyObject.frustumCulled = false;
    this.stage.scene.add(this.bodyObject);
  }

  /** Rebuilds the character from its file (rest pose), keeping settings. */
  reset(): void {
    if (this.character) this.setCharacter(this.character.document);
  }

  // ---- settings ----

  /** Changes settings; a kernel change rebuilds the character (rest pose). */
  applySettings(patch: Partial<ViewerSettings>): void {
    const before = this.settings;
    this.settings = { ...before, ...patch };
    if (patch.mode !== undefined && patch.mode !== before.mode) this.enterMode(patch.mode);
    if (patch.autoWalk !== undefined && patch.autoWalk !== before.autoWalk) this.updateWalking();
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
    this.bodyMaterial.wireframe = this.settings.wireframe;
    this.refreshJointStates(this.drag.hovered);
    this.callbacks.onSettings?.(this.settings);
  }

  private applySolverSettings(): void {
    if (!this.character) return;
    try {
      this.character.rig.setSettings({ dampingGain: this.settings.damping });
    } catch (e) {
      this.callbacks.onError?.(e instanceof Error ? e.message : String(e));
    }
  }

  private enterMode(mode: ViewerMode): void {
    if (!this.character) return;
    this.endDrag();
    this.walkHeld.clear();
    if (mode === 'walk') {
      // The walk starts from the rest pose, standing on its rails.
      this.setCharacter(this.character.document);
    } else {
      this.character.gait?.setWalking(false);
      this.character.gait?.finish();
      this.character.rig.clearGoals();
      this.pins.clear();
      this.setStatus('drag a joint; Shift+click pins it, Alt+click makes it the root');
    }
  }

  // ---- dragging (interactive mode) ----

  private jointName(j: number): string {
    return this.character!.rig.jointNames[j]!;
  }

  private startDrag(j: number, e: PointerEvent): boolean {
    const c = this.character;
    if (!c || this.settings.mode !== 'interactive') return false;
    const name = this.jointName(j);
    if (e.shiftKey) {
      this.togglePin(name);
      return false;
    }
    if (e.altKey || e.ctrlKey || e.metaKey) {
      this.setRoot(name);
      return false;
    }
    if (c.rig.root !== name) {
      const p = c.rig.positions();
      this.dragGoal = c.rig.setGoal(name, [p[3 * j]!, p[3 * j + 1]!, p[3 * j + 2]!]);
    }
    this.refreshJointStates(j);
    return true;
  }

  private moveDrag(j: number, target: Vector3): void {
    const c = this.character;
    if (!c) return;
    const name = this.jointName(j);
    try {
      if (c.rig.root === name) {
        // The root is the fixed point of IK: dragging it carries the whole skeleton.
        const p = c.rig.positions();
        c.rig.translate([target.x - p[3 * j]!, target.y - p[3 * j + 1]!, target.z - p[3 * j + 2]!]);
      } else if (this.dragGoal >= 0) {
        c.rig.setGoalTarget(this.dragGoal, target);
      }
      this.callbacks.onDrag?.(name, [target.x, target.y, target.z]);
    } catch (e) {
      this.callbacks.onError?.(e instanceof Error ? e.message : String(e));
    }
  }

  private endDrag(): void {
    if (this.dragGoal >= 0 && this.character) {
      try {
        this.character.rig.removeGoal(this.dragGoal);
      } catch {
        /* the goal went with a rebuilt character */
      }
    }
    this.dragGoal = -1;
    this.refreshJointStates(this.drag.hovered);
  }

  /** Pins (or unpins) a joint where it is now. */
  pinJoint(name: string, on = true): void {
    const c = this.requireCharacter();
    const j = c.rig.jointIndex(name);
    const existing = this.pins.get(j);
    if (existing !== undefined) {
      c.rig.removeGoal(existing);
      this.pins.delete(j);
    }
    if (on) {
      const p = c.rig.positions();
      this.pins.set(j, c.rig.setGoal(name, [p[3 * j]!, p[3 * j + 1]!, p[3 * j + 2]!], { weight: 4 }));
    }
    this.refreshJointStates(this.drag.hovered);
    this.setStatus(on ? `pinned ${name}` : `unpinned ${name}`);
  }

  togglePin(name: string): void {
    const j = this.requireCharacter().rig.jointIndex(name);
    this.pinJoint(name, !this.pins.has(j));
  }

  /** Makes `name` the root: the fixed point of every IK motion. */
  setRoot(name: string): void {
    this.requireCharacter().rig.setRoot(name);
    this.refreshJointStates(this.drag.hovered);
    this.setStatus(`root: ${name}`);
  }

  /** Sets the pose from bone rotations (x, y, z, w per bone) and the root's position. */
  setPose(rotations: ArrayLike<number>, rootPosition: [number, number, number]): void {
    this.requireCharacter().rig.setPose(rotations, rootPosition);
    this.update(0);
  }

  private requireCharacter(): Character {
    if (!this.character) throw new Error('no character is loaded');
    return this.character;
  }

  private refreshJointStates(hovered: number): void {
    const c = this.character;
    if (!c) return;
    const root = c.rig.jointIndex(c.rig.root);
    for (let j = 0; j < c.rig.jointCount; j++) {
      const state = j === this.drag.dragging ? 'dragged' : this.pins.has(j) ? 'pinned' : j === root ? 'root' : j === hovered ? 'hovered' : 'normal';
      this.skeleton.setState(j, state);
    }
  }

  // ---- walking ----

  /** One walk step (walk mode). */
  step(): void {
    const c = this.requireCharacter();
    if (!c.gait) throw new Error(`${c.name} has no gait: it can be posed but not walked`);
    if (this.settings.mode !== 'walk') this.applySettings({ mode: 'walk' });
    this.character!.walk();
  }

  /** Keyboard input: call from keydown and keyup; returns true when the key was used. */
  handleKey(e: KeyboardEvent, down: boolean): boolean {
    const binding = bindingFor(e);
    if (!binding) return false;
    if (binding.mode && binding.mode !== this.settings.mode) return false;
    e.preventDefault();
    if (binding.hold) {
      if (down) this.walkHeld.add(e.code);
      else this.walkHeld.delete(e.code);
      this.updateWalking();
      return true;
    }
    if (!down || (e.repeat && binding.action !== 'zoomIn' && binding.action !== 'zoomOut')) return true;
    try {
      this.act(binding.action);
    } catch (err) {
      this.callbacks.onError?.(err instanceof Error ? err.message : String(err));
    }
    return true;
  }

  /** Forgets held keys (focus lost): continuous walking stops unless auto-walk is on. */
  releaseKeys(): void {
    this.walkHeld.clear();
    this.updateWalking();
  }

  private updateWalking(): void {
    const c = this.character;
    if (!c?.gait || this.settings.mode !== 'walk') return;
    c.gait.setWalking(this.settings.autoWalk || this.walkHeld.size > 0);
  }

  /** Turns user input (orbit, joint dragging) on or off; keys are the owner's to route. */
  setInteractive(on: boolean): void {
    this.stage.controls.enabled = on;
    this.drag.enabled = on;
  }

  /** Performs a key action (also used by the panel's buttons). */
  act(action: KeyAction): void {
    const c = this.character;
    const cam = this.stage.camera;
    const target = this.stage.controls.target;
    switch (action) {
      case 'step':
        this.step();
        break;
      case 'turnLeft':
        c?.gait?.turn(TURN_STEP);
        break;
      case 'turnRight':
        c?.gait?.turn(-TURN_STEP);
        break;
      case 'follow':
        this.applySettings({ follow: !this.settings.follow });
        break;
      case 'cameraFront':
        cam.position.copy(target).add(_v.set(0, 0.5, 2.6));
        break;
      case 'cameraSide':
        cam.position.copy(target).add(_v.set(2.6, 0.5, 0));
        break;
      case 'cameraTop':
        cam.position.copy(target).add(_v.set(0.01, 3, 0.01));
        break;
      case 'zoomIn':
      case 'zoomOut':
        cam.position.sub(target).multiplyScalar(action === 'zoomIn' ? 0.9 : 1 / 0.9).add(target);
        break;
      case 'mode':
        this.applySettings({ mode: this.settings.mode === 'walk' ? 'interactive' : 'walk' });
        break;
      case 'body':
        this.applySettings({ showBody: !this.settings.showBody });
        break;
      case 'skeleton':
        this.applySettings({ showSkeleton: !this.settings.showSkeleton });
        break;
      case 'wireframe':
        this.applySettings({ wireframe: !this.settings.wireframe });
        break;
      case 'reset':
        this.reset();
        break;
      case 'nextCharacter':
      case 'help':
      case 'walk':
      case 'record':
      case 'saveKeyframe':
      case 'playKeyframes':
        break; // handled by the owner (app / element) or by hold
    }
  }

  resetCamera(): void {
    const c = this.character;
    const head = c ? this.headPosition() : _w.set(0, 0.5, 0);
    this.stage.controls.target.set(head.x, Math.max(0.35, head.y * 0.55), head.z);
    this.stage.camera.position.copy(this.stage.controls.target).add(_v.set(1.5, 0.75, 2.1));
    this.followOffset.copy(this.stage.camera.position).sub(this.stage.controls.target);
    this.stage.controls.update();
  }

  private headPosition(): Vector3 {
    const c = this.character!;
    const p = c.rig.positions();
    const h = c.gait ? c.gait.joints()[2] : 0;
    return _w.set(p[3 * h]!, p[3 * h + 1]!, p[3 * h + 2]!);
  }

  // ---- the frame ----

  private setStatus(text: string): void {
    if (text === this.status) return;
    this.status = text;
    this.callbacks.onStatus?.(text);
  }

  /** Advances by `dt` seconds and redraws (the owner's animation loop calls this). */
  update(dt: number): void {
    const c = this.character;
    if (this.disposed) return;
    if (!c) {
      this.stage.render(); // an empty stage (e.g. the first character failed to load)
      return;
    }
    const t0 = performance.now();
    try {
      if (this.settings.mode === 'walk') {
        if (c.gait) c.tick(dt);
      } else if (c.rig.goalCount > 0) {
        this.lastSolve = c.rig.solve({ maxSteps: this.settings.solverSteps, tolerance: 1e-4, stepAngle: 0.1 });
      }
      this.ikError = '';
    } catch (e) {
      // As for the mesh step below: one report per new message, not one per frame.
      const message = e instanceof Error ? e.message : String(e);
      if (message !== this.ikError) this.callbacks.onError?.(message);
      this.ikError = message;
    }
    const t1 = performance.now();
    let triangles = 0;
    if (this.settings.showBody && this.bodyMesh) {
      try {
        const { cellSize, resolution, iso } = this.settings;
        const o = this.meshOptions;
        o.iso = iso;
        o.cellSize = cellSize > 0 ? cellSize : undefined;
        o.resolution = cellSize <= 0 && resolution > 0 ? resolution : undefined;
        const r = c.polygonize(o, this.meshResult);
        triangles = r.triangles;
        const b = c.body;
        this.bodyMesh.update(b.positions(), b.normals(), b.indices(), r.vertices, r.triangles, b.colors());
        this.meshError = '';
      } catch (e) {
        // The mesh keeps its last good frame and the loop goes on; one report per new message.
        const message = `${e instanceof Error ? e.message : String(e)}; the viewer keeps the last good frame`;
        if (message !== this.meshError) this.callbacks.onError?.(message);
        this.meshError = message;
      }
    }
    if (this.bodyObject) this.bodyObject.visible = this.settings.showBody;
    const t2 = performance.now();
    // Interactive mode always shows the skeleton: its joints are what the user drags.
    const skeleton = this.settings.showSkeleton || this.settings.mode === 'interactive';
    this.skeleton.group.visible = skeleton;
    if (skeleton) this.skeleton.update(c.rig.positions(), c.rig.bones());
    this.updateWalkView(c);
    this.stage.render();
    const t3 = performance.now();
    const a = this.frames === 0 ? 1 : 0.1;
    this.times.ik += a * (t1 - t0 - this.times.ik);
    this.times.mesh += a * (t2 - t1 - this.times.mesh);
    this.times.render += a * (t3 - t2 - this.times.render);
    this.times.triangles = triangles;
    this.frames++;
  }

  private updateWalkView(c: Character): void {
    const walk = this.settings.mode === 'walk' && c.gait !== null;
    this.rails.visible = walk;
    const head = this.headPosition();
    this.stage.followShadow(head.x, head.z);
    if (!walk) {
      if (this.lastSolve) {
        const s = this.lastSolve;
        this.setStatus(`solver: ${s.status === 'maxSteps' ? 'moving' : s.status} · error ${(s.error * 1000).toFixed(1)} mm · ${s.steps} steps`);
      }
      return;
    }
    const s = c.gait!.stateBuffer();
    // Rails: two segments ±4 m around the head along the walking direction.
    const [dx, dz] = [s[19]!, s[21]!];
    for (let k = 0; k < 2; k++) {
      const o = 13 + 3 * k;
      const along = (head.x - s[o]!) * dx + (head.z - s[o + 2]!) * dz;
      for (let e = 0; e < 2; e++) {
        const t = along + (e === 0 ? -4 : 4);
        const w = 6 * k + 3 * e;
        this.railPositions[w] = s[o]! + t * dx;
        this.railPositions[w + 1] = s[o + 1]! + 0.003;
        this.railPositions[w + 2] = s[o + 2]! + t * dz;
      }
    }
    this.rails.geometry.getAttribute('position').needsUpdate = true;
    const steps = s[3]!;
    if (steps !== this.lastSteps) {
      this.lastSteps = steps;
      this.callbacks.onStep?.(steps);
    }
    if (this.settings.follow) {
      const target = this.stage.controls.target;
      _v.set(head.x, target.y, head.z).sub(target).multiplyScalar(0.08);
      target.add(_v);
      this.stage.camera.position.add(_v);
    }
    const phase = ['standing', 'swing', 'shift'][s[0]!] ?? 'standing';
    this.setStatus(`step ${steps} · ${phase}${s[4]! > 0 ? ' (+1 queued)' : ''} · heading ${Math.round((s[2]! * 180) / Math.PI)}° · head dip ${(Math.max(0, s[11]!) * 1000).toFixed(2)} mm`);
  }

  /** Runs `update` from requestAnimationFrame until `stop()`. */
  start(): void {
    this.stage.renderer.setAnimationLoop((now) => {
      const dt = this.lastTime < 0 ? 0 : Math.min(0.1, (now - this.lastTime) / 1000);
      if (this.lastTime >= 0) {
        const a = 0.05;
        this.times.frame += a * (now - this.lastTime - this.times.frame);
        this.times.fps = 1000 / Math.max(1e-3, this.times.frame);
      }
      this.lastTime = now;
      if (!this.paused) this.update(dt);
    });
  }

  stop(): void {
    this.stage.renderer.setAnimationLoop(null);
    this.lastTime = -1;
  }

  /** A joint's position on the canvas in CSS pixels (for tests and tooltips). */
  jointScreenPosition(name: string): [number, number] {
    const c = this.requireCharacter();
    const j = c.rig.jointIndex(name);
    const p = c.rig.positions();
    _v.set(p[3 * j]!, p[3 * j + 1]!, p[3 * j + 2]!).project(this.stage.camera);
    const canvas = this.canvas;
    return [((_v.x + 1) / 2) * canvas.clientWidth, ((1 - _v.y) / 2) * canvas.clientHeight];
  }

  /** Releases the character, GPU resources, listeners and the WebGL context. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.stop();
    this.drag.dispose();
    this.character?.dispose();
    this.character = null;
    this.skeleton.dispose();
    this.bodyMesh?.dispose();
    this.bodyMaterial.dispose();
    this.rails.geometry.dispose();
    (this.rails.material as LineBasicMaterial).dispose();
    this.stage.dispose();
  }
}
