// Build mode: growing a character out of balls with the pointer, ZSpheres-like. Drag out from a
// ball to grow a child joint (a bone; mirrored, two), Shift+drag a ball to move it in the rest
// pose, the wheel over a ball (or [ ]) sizes it, Delete removes the selected joint and its
// subtree; the panel and keys mark the feet, head and front, parts, colours and capsules. Every
// edit is a function of web/src/build/ on the character document, then the character is rebuilt
// from the new document (WASM validates it; the same mesher draws it), so the document always
// describes what is shown. `onEdit(label)` is called once per completed edit (one drag = one edit).

import { Vector3, type Camera, type Plane } from 'three';
import type { Character, CharacterDocument } from '../character.js';
import { JointDrag } from '../controls/joint-drag.js';
import type { SkeletonView } from '../render/skeleton-view.js';
import { BuildError, MAX_RADIUS, MIN_BONE, MIN_RADIUS, distance, draft, hasCapsules, radiusOf } from '../build/document.js';
import { addJoint, deleteJoint, moveJoint, setCapsules, setRadius } from '../build/edit.js';
import { markFeet, markFront, markHead, markOf } from '../build/gait-marks.js';
import { blendOf, colorOf, setBlend, setColor, type PartBlend } from '../build/parts.js';
import { template, type TemplateName } from '../build/templates.js';
import { BuildHandles, surfaceRadius } from './build-handles.js';
import { BuildKnob } from './build-knob.js';
import { errorMessage, type ViewerCallbacks } from './callbacks.js';
import type { ViewerSettings } from './settings.js';
import type { StatusLine } from './status-line.js';

const EMPTY = new Float32Array(0);
/**
 * A drag moves on the axis plane through the joint that the camera faces, when the view is
 * within 35° of that axis (the fixed views 1, 2, 3 look 11° down): what the user sees is where
 * it lands, at the joint's depth. Else on the camera-facing plane.
 */
const AXIS_COS = Math.cos((35 * Math.PI) / 180);
/** With mirror on, a target this close on screen (CSS pixels) to the middle plane x = 0 lands on it. */
export const MIDDLE_SNAP_PX = 10;
const _d = new Vector3();
const _a = new Vector3();
const _b = new Vector3();

/** The wheel's radius factor per pixel of `deltaY` (a notch of 100: × 0.86). */
const WHEEL = 0.0015;
/** Wheel turns closer together than this (ms) are one edit. */
const WHEEL_EDIT_MS = 400;

/** What build mode reads from and asks of its viewer. */
export interface BuildHost {
  readonly character: Character | null;
  readonly settings: Readonly<Pick<ViewerSettings, 'mode'>>;
  /** Rebuilds the character from `doc` without moving the camera. @throws Error (reported) when invalid; the current stays */
  rebuild(doc: CharacterDocument): Character;
  resetCamera(): void;
}

export interface BuildModeOptions {
  /** Called after each completed edit (one drag, one wheel turn, one key or button) with what it did. */
  onEdit?(label: string): void;
}

export type BuildMark = 'feet' | 'head' | 'front';

/** A pointer gesture under way: growing a bone from `joint`, or moving `joint`. */
interface Gesture {
  kind: 'grow' | 'move';
  joint: string;
  start: CharacterDocument;
  made: string[] | null;
  changed: boolean;
  /** The latest pointer target not applied yet (moves are applied once per animation frame). */
  target: [number, number, number] | null;
  frame: number;
}

export class BuildMode {
  /** Edits apply to the mirror twin too (X-mirror). */
  mirror = true;
  /** The selected joint (by name), or null. */
  selected: string | null = null;
  /** Milliseconds of the last edit: the model's edit, the rebuild (WASM checks, body) and one frame. */
  lastEditMs = 0;
  private readonly handles: BuildHandles;
  private readonly drag: JointDrag;
  private gesture: Gesture | null = null;
  private hovered = -1;
  private wheelTimer: ReturnType<typeof setTimeout> | undefined;
  private wheelPending = false;
  private enabledFlag = true;
  private readonly knob: BuildKnob;

  constructor(
    private readonly canvas: HTMLElement,
    private readonly camera: Camera,
    private readonly host: BuildHost,
    private readonly skeleton: SkeletonView,
    private readonly status: StatusLine,
    private readonly callbacks: ViewerCallbacks,
    private readonly options: BuildModeOptions = {},
  ) {
    this.handles = new BuildHandles(skeleton.maxJoints);
    // Made before the JointDrag: a press on the knob sizes the ball rather than growing one.
    this.knob = new BuildKnob(canvas, camera, this.handles, {
      selected: () => (this.active && this.enabledFlag && !this.gesture ? this.selected : null),
      iso: () => this.host.character?.document.body.iso ?? 0.5,
      size: (name, radius, final) => {
        if (final) {
          this.options.onEdit?.('ball radius');
          this.showHint('sized');
        } else {
          this.flushWheel();
          this.edit('ball radius', (doc) => setRadius(doc, name, clampRadius(radius), { mirror: this.mirror }), false);
        }
      },
    });
    this.drag = new JointDrag(canvas, camera, {
      positions: () => (this.active ? this.host.character!.rig.positions() : EMPTY),
      onHover: (j) => {
        this.hovered = j;
        this.refresh();
      },
      onStart: (j, e) => this.start(j, e),
      onMove: (_j, target) => this.queueMove(this.snapToMiddle([target.x, target.y, target.z])),
      onEnd: () => this.end(),
      dragPlane: (j, cam, out) => this.dragPlane(j, cam, out),
    });
    this.drag.pickRadius = 22;
    canvas.addEventListener('wheel', this.wheel, { capture: true, passive: false });
  }

  /** The balls drawn over the body (add to the scene once). */
  get object(): BuildHandles['object'] {
    return this.handles.object;
  }

  /** Where the selected ball's size knob is on the canvas (CSS pixels), or null. */
  knobScreenPosition(): [number, number] | null {
    return this.active ? this.knob.screenPosition() : null;
  }

  /** Pointer building on or off (with the viewer's other input). */
  set enabled(on: boolean) {
    this.enabledFlag = on;
    this.drag.enabled = on;
  }

  /** A pointer gesture (grow, move, the knob) is under way. */
  get dragging(): boolean {
    return this.gesture !== null || this.knob.dragging;
  }

  /** In build mode with a character. */
  get active(): boolean {
    return this.host.settings.mode === 'build' && this.host.character !== null;
  }

  private get doc(): CharacterDocument {
    const c = this.host.character;
    if (!c) throw new BuildError('no character is loaded');
    return c.document;
  }

  /** A character was (re)built: keep the selection if its joint is still there, redraw the balls. */
  attach(): void {
    const c = this.host.character;
    if (this.selected !== null && !c?.rig.jointNames.includes(this.selected)) this.selected = null;
    this.hovered = -1;
    this.refresh();
  }

  // ---- edits (keys, panel, gestures) ----

  /**
   * Applies `op` to the document and rebuilds the character; `label` goes to `onEdit` when
   * `final`. A refused edit shows its message and changes nothing. Returns whether it applied.
   */
  edit(label: string, op: (doc: CharacterDocument) => CharacterDocument, final = true): boolean {
    if (!this.host.character) return false;
    if (final) this.flushWheel();
    const t0 = performance.now();
    let next: CharacterDocument;
    try {
      next = op(this.doc);
    } catch (e) {
      this.status.set(errorMessage(e));
      if (!(e instanceof BuildError)) this.callbacks.onError?.(errorMessage(e));
      return false;
    }
    try {
      this.host.rebuild(next);
    } catch {
      return false; // reported by the viewer; the last good character stays
    }
    this.lastEditMs = performance.now() - t0;
    if (final) this.options.onEdit?.(label);
    this.showHint(label);
    return true;
  }

  /** Starts again from a template (the camera frames it). */
  useTemplate(name: TemplateName): void {
    this.selected = null;
    if (this.edit(`template ${name}`, () => template(name))) this.host.resetCamera();
  }

  /** Grows a child of `parent` at `position` (model space, metres); returns the new joints' names. */
  grow(parent: string, position: readonly number[]): string[] {
    let names: string[] = [];
    const done = this.edit('grow a bone', (doc) => {
      const added = addJoint(doc, parent, position, { mirror: this.mirror });
      names = added.names;
      return added.doc;
    });
    if (!done) return [];
    this.selected = names[0]!;
    this.refresh();
    this.showHint(`grew ${names.join(' and ')}`);
    return names;
  }

  moveJoint(name: string, position: readonly number[]): boolean {
    return this.edit('move a joint', (doc) => moveJoint(doc, name, position, { mirror: this.mirror }));
  }

  select(name: string | null): void {
    if (name !== null) this.host.character?.rig.jointIndex(name); // throws for an unknown joint
    this.selected = name;
    this.refresh();
    this.showHint();
  }

  setMirror(on: boolean): void {
    this.mirror = on;
    this.showHint(`mirror ${on ? 'on' : 'off'}`);
  }

  get capsules(): boolean {
    return this.host.character ? hasCapsules(draft(this.doc)) : false;
  }

  setCapsules(on: boolean): void {
    this.edit(`capsules ${on ? 'on' : 'off'}`, (doc) => setCapsules(doc, on));
  }

  /** The selected joint's ball support radius (metres; 0 without a selection). */
  get radius(): number {
    return this.selected !== null && this.host.character ? radiusOf(draft(this.doc), this.selected) : 0;
  }

  /** Sets the selected ball's radius; `final` false while a slider or the wheel is still moving. */
  setRadius(r: number, final = true): void {
    const name = this.requireSelected('size');
    if (name === null) return;
    this.edit('ball radius', (doc) => setRadius(doc, name, r, { mirror: this.mirror }), final);
  }

  /** Scales the selected ball (the [ and ] keys). */
  scaleSelected(factor: number): void {
    if (this.requireSelected('size') === null) return;
    this.setRadius(clampRadius(this.radius * factor));
  }

  deleteSelected(): void {
    const name = this.requireSelected('delete');
    if (name === null) return;
    if (!this.edit(`delete ${name}`, (doc) => deleteJoint(doc, name, { mirror: this.mirror }))) return;
    this.selected = null;
    this.refresh();
    this.showHint(`deleted ${name} and its subtree`);
  }

  /** Marks the selected joint (and its twin, for the feet) for the walk. */
  mark(kind: BuildMark): void {
    const name = this.requireSelected(`mark as the ${kind}`);
    if (name === null) return;
    const op = kind === 'feet' ? (d: CharacterDocument) => markFeet(d, name) : kind === 'head' ? (d: CharacterDocument) => markHead(d, name) : (d: CharacterDocument) => markFront(d, name);
    this.edit(`mark the ${kind}`, op);
  }

  get blend(): PartBlend {
    return this.selected !== null && this.host.character ? blendOf(this.doc, this.selected) : 'joined';
  }

  setBlend(blend: PartBlend): void {
    const name = this.requireSelected('change its part');
    if (name !== null) this.edit('part', (doc) => setBlend(doc, name, blend, { mirror: this.mirror }));
  }

  get color(): string {
    return this.selected !== null && this.host.character ? colorOf(this.doc, this.selected) : '#b0b4bc';
  }

  setColor(color: string): void {
    const name = this.requireSelected('colour it');
    if (name !== null) this.edit('colour', (doc) => setColor(doc, name, color, { mirror: this.mirror }));
  }

  private requireSelected(what: string): string | null {
    if (this.selected === null) this.status.set(`select a ball first (click it) to ${what}`);
    return this.selected;
  }

  /** The status line's hint: what to do next (after `done`, when given). */
  showHint(done?: string): void {
    if (!this.active) return;
    const c = this.host.character!;
    const n = c.rig.jointCount;
    const head = done ? `${done} · ` : '';
    const walk = c.gait ? 'M: walk it' : 'select a foot and press T to mark the feet, then M to walk';
    if (this.selected === null) {
      this.status.set(`${head}Build (${n} joints, mirror ${this.mirror ? 'on' : 'off'} (L), capsules ${this.capsules ? 'on' : 'off'} (C)): drag out from a ball to grow a bone · click a ball to select it · Shift+drag moves it · wheel sizes it · ${walk}`);
    } else {
      const mark = markOf(c.document, this.selected);
      this.status.set(`${head}selected ${this.selected}${mark ? ` (${mark})` : ''}: drag from it to grow · Shift+drag moves · its knob, the wheel or [ ] size it · Del deletes · T feet, Y head, U front · ${walk}`);
    }
  }

  // ---- pointer gestures ----

  /** The axis plane through joint `j` that `camera` faces within 35° (see AXIS_COS), into `out`. */
  private dragPlane(j: number, camera: Camera, out: Plane): boolean {
    const c = this.host.character;
    if (!this.active || !c) return false;
    camera.getWorldDirection(_d);
    const ax = [Math.abs(_d.x), Math.abs(_d.y), Math.abs(_d.z)];
    const axis = ax.indexOf(Math.max(...ax));
    if (ax[axis]! < AXIS_COS) return false;
    const p = c.rig.positions();
    _a.set(p[3 * j]!, p[3 * j + 1]!, p[3 * j + 2]!);
    _b.set(axis === 0 ? 1 : 0, axis === 1 ? 1 : 0, axis === 2 ? 1 : 0);
    out.setFromNormalAndCoplanarPoint(_b, _a);
    return true;
  }

  /** With mirror on, a target within MIDDLE_SNAP_PX on screen of its point on x = 0 is put there. */
  private snapToMiddle(t: [number, number, number]): [number, number, number] {
    if (!this.mirror || t[0] === 0) return t;
    const w = this.canvas.clientWidth;
    const h = this.canvas.clientHeight;
    _a.set(t[0], t[1], t[2]).project(this.camera);
    _b.set(0, t[1], t[2]).project(this.camera);
    const px = Math.hypot(((_a.x - _b.x) * w) / 2, ((_a.y - _b.y) * h) / 2);
    return px <= MIDDLE_SNAP_PX ? [0, t[1], t[2]] : t;
  }

  private start(j: number, e: PointerEvent): boolean {
    if (!this.active || !this.enabledFlag) return false;
    this.flushWheel();
    const c = this.host.character!;
    this.gesture = { kind: e.shiftKey ? 'move' : 'grow', joint: c.rig.jointNames[j]!, start: c.document, made: null, changed: false, target: null, frame: 0 };
    return true;
  }

  /** Pointer moves come faster than frames on a slow machine: rebuild once per frame, for the latest. */
  private queueMove(target: [number, number, number]): void {
    const g = this.gesture;
    if (!g) return;
    const first = g.target === null;
    g.target = target;
    if (first) g.frame = requestAnimationFrame(() => this.applyMove(g));
  }

  private applyMove(g: Gesture): void {
    cancelAnimationFrame(g.frame);
    const target = g.target;
    g.target = null;
    if (target === null || g !== this.gesture) return;
    if (g.kind === 'grow') {
      const from = g.start.skeleton.joints.find((j) => j.name === g.joint)!.position;
      if (!g.changed && distance(from, target) < MIN_BONE) return; // a click so far
      this.edit('grow a bone', () => {
        const added = addJoint(g.start, g.joint, target, { mirror: this.mirror });
        g.made = added.names;
        return added.doc;
      }, false) && (g.changed = true);
    } else {
      this.edit('move a joint', () => moveJoint(g.start, g.joint, target, { mirror: this.mirror }), false) && (g.changed = true);
    }
  }

  private end(): void {
    const g = this.gesture;
    if (!g) return;
    this.applyMove(g);
    this.gesture = null;
    if (!g.changed) {
      this.select(g.joint); // a click selects
      return;
    }
    const label = g.kind === 'grow' ? `grew ${g.made!.join(' and ')}` : `moved ${g.joint}`;
    this.selected = g.kind === 'grow' ? g.made![0]! : g.joint;
    this.refresh();
    this.options.onEdit?.(g.kind === 'grow' ? 'grow a bone' : 'move a joint');
    this.showHint(label);
  }

  private readonly wheel = (e: WheelEvent): void => {
    if (!this.active || !this.enabledFlag || this.gesture) return;
    const r = this.canvas.getBoundingClientRect();
    const j = this.drag.pick(e.clientX - r.left, e.clientY - r.top);
    if (j < 0) return;
    // Over a ball, the wheel sizes it instead of zooming.
    e.preventDefault();
    e.stopImmediatePropagation();
    const name = this.host.character!.rig.jointNames[j]!;
    if (this.selected !== name) this.flushWheel();
    this.selected = name;
    const radius = clampRadius(radiusOf(draft(this.doc), name) * Math.exp(-e.deltaY * WHEEL));
    if (this.edit('ball radius', (doc) => setRadius(doc, name, radius, { mirror: this.mirror }), false)) {
      this.wheelPending = true;
      clearTimeout(this.wheelTimer);
      this.wheelTimer = setTimeout(() => this.flushWheel(), WHEEL_EDIT_MS);
    }
  };

  /** Ends a wheel turn: one edit for the history. */
  private flushWheel(): void {
    clearTimeout(this.wheelTimer);
    if (!this.wheelPending) return;
    this.wheelPending = false;
    this.options.onEdit?.('ball radius');
  }

  // ---- drawing ----

  /** Balls and joint colours: the selected joint, the hovered one. */
  private refresh(): void {
    const c = this.host.character;
    this.handles.object.visible = this.active;
    if (!c || !this.active) return;
    const d = draft(c.document);
    const iso = d.body.iso ?? 0.5;
    const names = c.rig.jointNames;
    const selected = this.selected === null ? -1 : names.indexOf(this.selected);
    const radii = names.map((n) => surfaceRadius(radiusOf(d, n), iso));
    const positions = d.skeleton.joints.flatMap((j) => j.position);
    this.handles.update(positions, radii, selected, this.hovered);
    for (let j = 0; j < names.length; j++) this.skeleton.setState(j, j === selected ? 'dragged' : j === this.hovered ? 'hovered' : 'normal');
  }

  dispose(): void {
    clearTimeout(this.wheelTimer);
    this.canvas.removeEventListener('wheel', this.wheel, { capture: true });
    this.knob.dispose();
    this.drag.dispose();
    this.handles.dispose();
  }
}

function clampRadius(r: number): number {
  return Math.min(MAX_RADIUS, Math.max(MIN_RADIUS, r));
}
