// <skeg-viewer>: the viewer as a custom element for any page. Sized by its box, started near
// the viewport (loading="lazy", with a poster or placeholder until then), drawn by the page's
// one shared renderer (any number of viewers), paused when off-screen, keys only while
// focused (two viewers never both walk), DOM events for steps, drags and errors, and
// everything (WASM objects, GPU resources, listeners) released on disconnect. Styles are
// constructed stylesheets, so a strict CSP needs no 'unsafe-inline'.

import { init, isReady, wasmMemory } from './wasm.js';
import { Viewer } from './viewer/viewer.js';
import type { ViewerMode, ViewerSettings } from './viewer/settings.js';
import type { Character } from './character.js';
import { LazyStart, loadingMode } from './element/lazy-start.js';
import { Placeholder, PLACEHOLDER_STYLE } from './element/placeholder.js';
import { boolAttr, installAttributeProperties, upgradeProperties, type ReflectedProperties } from './element/attributes.js';
import { skegEvent, type SkegViewerEventMap, type SkegEventDetail } from './element/events.js';
import { backgroundOf, themed } from './element/theme.js';

export type { SkegReadyDetail, SkegStepDetail, SkegDragDetail, SkegDragEdgeDetail, SkegErrorDetail, SkegViewerEventMap } from './element/events.js';
export type { ReflectedProperties } from './element/attributes.js';
import { ElementA11y } from './element/a11y.js';
import { ElementTouchUi } from './element/touch-ui.js';

const STYLE = `
:host { display: block; position: relative; width: 400px; height: 320px; contain: content; outline: none; overflow: hidden; border-radius: inherit; }
:host([hidden]) { display: none; }
:host(:focus-visible) { outline: 2px solid ${themed('--skeg-focus-ring')}; outline-offset: 2px; } /* an outline: a page's box-shadow on the element would hide a shadow ring */
.stage { position: absolute; inset: 0; }
.stage canvas { outline: none; }
.status { position: absolute; left: 8px; bottom: 6px; max-width: calc(100% - 16px); box-sizing: border-box; padding: 2px 6px; border-radius: 4px; font: ${themed('--skeg-status-font')}; color: ${themed('--skeg-status-color')}; background: ${themed('--skeg-status-background')}; pointer-events: none; }
.error { position: absolute; left: 8px; right: 8px; top: 8px; padding: 6px 9px; border-radius: 6px; background: ${themed('--skeg-error-background')}; color: ${themed('--skeg-error-color')}; font: 12px/1.35 system-ui, sans-serif; }
.error[hidden], .status[hidden] { display: none; }
${PLACEHOLDER_STYLE}`;

let sheet: CSSStyleSheet | null = null;
function styleSheet(): CSSStyleSheet {
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(STYLE);
  }
  return sheet;
}

/** HTMLElement, or a stand-in where there is no DOM (Node imports the library for tests). */
const ElementBase = (typeof HTMLElement === 'undefined' ? class {} : HTMLElement) as typeof HTMLElement;

/**
 * `<skeg-viewer character="penguin" mode="walk" resolution="48" auto-walk controls="on"
 * background="#fff">`. See README, "Embedding".
 */
export class SkegViewerElement extends ElementBase {
  static readonly observedAttributes = ['character', 'src', 'mode', 'resolution', 'autoplay', 'auto-walk', 'controls', 'background', 'alt', 'toolbar', 'touch-action', 'motion', 'loading', 'poster'];

  private viewer: Viewer | null = null;
  private readonly root: ShadowRoot;
  private readonly stageEl: HTMLDivElement;
  private readonly statusEl: HTMLDivElement;
  private readonly errorEl: HTMLDivElement;
  private visibility: IntersectionObserver | null = null;
  private visible = true;
  private loaded: Promise<void> = Promise.resolve();
  private generation = 0;
  private a11y: ElementA11y | null = null;
  private touchUi: ElementTouchUi | null = null;
  private readonly placeholder = new Placeholder();
  private starter: LazyStart | null = null;

  constructor() {
    super();
    this.root = this.attachShadow({ mode: 'open' });
    this.root.adoptedStyleSheets = [styleSheet()];
    this.stageEl = document.createElement('div');
    this.stageEl.className = 'stage';
    this.statusEl = document.createElement('div');
    this.statusEl.className = 'status';
    this.statusEl.part.add('status');
    this.errorEl = document.createElement('div');
    this.errorEl.className = 'error';
    this.errorEl.part.add('error');
    this.errorEl.setAttribute('role', 'alert');
    this.errorEl.hidden = true;
    this.root.append(this.stageEl, this.placeholder.element, this.statusEl, this.errorEl);
  }

  /** Bytes of the shared WASM memory (0 before it loads): for leak checks and diagnostics. */
  static get wasmMemoryBytes(): number {
    return isReady() ? wasmMemory().buffer.byteLength : 0;
  }

  /** The viewer inside (null while disconnected). */
  get viewerInstance(): Viewer | null {
    return this.viewer;
  }

  /** The current character (null before the first load or while disconnected). */
  get character(): Character | null {
    return this.viewer?.character ?? null;
  }

  /** True once the viewer has started (a lazy one: when it came near the viewport). */
  get started(): boolean {
    return this.starter?.done ?? false;
  }

  /** True while the WebGL context is lost (the canvas keeps its last frame until it is restored). */
  get contextLost(): boolean {
    return this.viewer?.stage.surface.contextLost ?? false;
  }

  /**
   * Resolves when the current character load has finished (successfully or not); for a lazy
   * viewer not started yet, once it has started and loaded.
   */
  get ready(): Promise<void> {
    return this.loaded;
  }

  connectedCallback(): void {
    if (this.viewer) return;
    upgradeProperties(this);
    if (!this.hasAttribute('tabindex')) this.tabIndex = 0;
    const generation = ++this.generation;
    this.addEventListener('keydown', this.onKeyDown);
    this.addEventListener('keyup', this.onKeyUp);
    this.addEventListener('blur', this.onBlur);
    this.addEventListener('pointerdown', this.onPointerDown);
    this.visibility = new IntersectionObserver((entries) => {
      this.visible = entries.some((e) => e.isIntersecting);
      if (this.viewer) this.viewer.paused = !this.visible;
    });
    this.visibility.observe(this);
    this.placeholder.show(this.getAttribute('poster'), this.getAttribute('character'), this.getAttribute('src'));
    const mode = loadingMode(this.getAttribute('loading'));
    if (mode === null) this.showError(`loading must be "lazy" or "eager", got "${this.getAttribute('loading')}"`);
    let started!: () => void;
    this.loaded = new Promise<void>((resolve) => (started = resolve)).then(() => this.start(generation));
    this.starter = new LazyStart(this, mode ?? 'lazy', started);
  }

  /** Loads WASM (once per page) and makes the viewer (`connectedCallback`, when near the viewport). */
  private start(generation: number): Promise<void> {
    if (generation !== this.generation) return Promise.resolve(); // disconnected before it started
    return init()
      .then(() => {
        if (generation !== this.generation || !this.isConnected) return;
        this.viewer = new Viewer(this.stageEl, this.settingsFromAttributes(), {
          onStep: (steps) => this.emit('skeg-step', { steps }),
          onDrag: (joint, target) => this.emit('skeg-drag', { joint, target }),
          onDragStart: (joint) => this.emit('skeg-drag-start', { joint }),
          onDragEnd: (joint) => this.emit('skeg-drag-end', { joint }),
          onError: (message) => this.showError(message),
          onStatus: (text) => (this.statusEl.textContent = text),
          onAnnounce: (text) => this.a11y?.announcer.say(text),
          onJointMenu: (joint, x, y, pinned) => this.touchUi?.showMenu(joint, x, y, pinned),
          onJointMenuCancel: () => this.touchUi?.menu.hide(),
          onSelect: () => this.touchUi?.toolbar.refresh(),
          onHistory: () => this.touchUi?.toolbar.refresh(),
          onSettings: () => this.touchUi?.toolbar.refresh(),
        }, backgroundOf(this), { shared: true });
        this.attachFeatures(this.viewer);
        this.applyControls();
        this.viewer.paused = !this.visible;
        this.viewer.start();
        return this.loadCharacter();
      })
      .catch((e: unknown) => this.showError(e instanceof Error ? e.message : String(e)));
  }

  disconnectedCallback(): void {
    this.generation++;
    this.removeEventListener('keydown', this.onKeyDown);
    this.removeEventListener('keyup', this.onKeyUp);
    this.removeEventListener('blur', this.onBlur);
    this.removeEventListener('pointerdown', this.onPointerDown);
    this.visibility?.disconnect();
    this.visibility = null;
    this.touchUi?.dispose();
    this.touchUi = null;
    this.a11y?.dispose();
    this.a11y = null;
    this.starter?.now(); // settles `ready` of a viewer that never started (start() sees the new generation)
    this.starter = null;
    this.viewer?.dispose();
    this.viewer = null;
  }

  attributeChangedCallback(name: string, old: string | null, value: string | null): void {
    if (name === 'loading' && loadingMode(value) === 'eager') this.starter?.now();
    if (name === 'poster' && this.placeholder.shown) this.placeholder.show(value, this.getAttribute('character'), this.getAttribute('src'));
    const v = this.viewer;
    if (!v || old === value) return;
    switch (name) {
      case 'character':
      case 'src':
        void this.loadCharacter();
        break;
      case 'mode':
      case 'resolution':
        v.applySettings(this.settingsFromAttributes());
        break;
      case 'autoplay':
      case 'auto-walk':
        v.applySettings({ autoWalk: this.autoWalking() });
        break;
      case 'controls':
        this.applyControls();
        break;
      case 'background':
        v.stage.setBackground(backgroundOf(this));
        break;
      default: // alt, toolbar, touch-action, motion
        this.applyFeatures();
        if (name === 'motion') v.applySettings({ autoWalk: this.autoWalking() });
    }
  }

  // ---- methods ----

  /** One walk step (switches to walk mode). */
  step(): void {
    this.requireViewer().step();
  }

  /** Sets the pose: bone rotations (x, y, z, w per bone) and the root's position. */
  setPose(rotations: ArrayLike<number>, rootPosition: [number, number, number]): void {
    this.requireViewer().setPose(rotations, rootPosition);
  }

  /**
   * The character as an animated, skinned glTF (.glb) Blob: with `recording`, the last 10 s of
   * what it did as the clip (an imported file keeps its own meshes, skins and clips); else the
   * `keyframes` (two or more), else the walk (`steps`, default 8), or the current pose for a
   * character that cannot walk (an imported file: itself with that clip added). `compact: true`:
   * quantised (KHR_mesh_quantization) and int16 rotations, under half the size. Rejects with the
   * message when the character cannot be exported (or nothing was recorded yet).
   */
  async exportAnimation(options: { steps?: number; fps?: number; keyframes?: readonly Float32Array[]; recording?: boolean; compact?: boolean } = {}): Promise<Blob> {
    const viewer = this.requireViewer();
    const { recording, ...rest } = options;
    const { bytes } = await viewer.exportAnimation(recording ? { ...rest, recording: viewer.recording.clip() } : rest);
    return new Blob([bytes as Uint8Array<ArrayBuffer>], { type: 'model/gltf-binary' });
  }

  /** Pins (or unpins) a joint where it is. */
  pinJoint(name: string, on = true): void {
    this.requireViewer().pinJoint(name, on);
  }

  /**
   * Takes back the last step (a drag, a root change, a reset, a load, a keyframe, a build edit);
   * false when there is none, or while a joint is being dragged (the undo waits for its end).
   */
  undo(): boolean {
    return this.requireViewer().undo();
  }

  /** Puts back the step the last `undo()` took back; false when there is none (or during a drag). */
  redo(): boolean {
    return this.requireViewer().redo();
  }

  /** There is a step for `undo()` to take back (false before the viewer has loaded). */
  get canUndo(): boolean {
    return this.viewer?.canUndo ?? false;
  }

  /** There is a step for `redo()` to put back (false before the viewer has loaded). */
  get canRedo(): boolean {
    return this.viewer?.canRedo ?? false;
  }

  private requireViewer(): Viewer {
    if (!this.viewer) throw new Error('<skeg-viewer> is not connected or not loaded yet (await element.ready)');
    return this.viewer;
  }

  // ---- internals ----

  private autoWalking(): boolean {
    // Reduced motion: no walk starts by itself unless `motion="full"` asks for it.
    if (this.a11y?.reducedMotion()) return false;
    return boolAttr(this.getAttribute('auto-walk'), false) || boolAttr(this.getAttribute('autoplay'), false);
  }

  /** Accessibility (role, name, live region, one tab stop) and touch (toolbar, long press). */
  private attachFeatures(v: Viewer): void {
    this.a11y = new ElementA11y(this, this.root);
    this.a11y.focusOnHost(v.canvas);
    this.touchUi = new ElementTouchUi(this, this.root, v, (message) => this.showError(message));
    this.applyFeatures();
    v.applySettings({ autoWalk: this.autoWalking() });
  }

  private applyFeatures(): void {
    const v = this.viewer;
    if (!v || !this.a11y || !this.touchUi) return;
    const problem = this.touchUi.applyAttributes();
    if (problem) this.showError(problem);
    this.a11y.describe(v.character?.name ?? this.getAttribute('character'), boolAttr(this.getAttribute('controls'), true));
    v.reducedMotion = this.a11y.reducedMotion();
  }

  private settingsFromAttributes(): Partial<ViewerSettings> {
    const mode = this.getAttribute('mode');
    const resolution = Number(this.getAttribute('resolution'));
    const patch: Partial<ViewerSettings> = { autoWalk: this.autoWalking() };
    if (mode === 'walk' || mode === 'interactive' || mode === 'build') patch.mode = mode as ViewerMode;
    else if (mode !== null) this.showError(`mode must be "walk", "interactive" or "build", got "${mode}"`);
    if (this.hasAttribute('resolution')) {
      if (Number.isInteger(resolution) && resolution >= 8 && resolution <= 256) patch.resolution = resolution;
      else this.showError(`resolution must be a whole number of cells from 8 to 256, got "${this.getAttribute('resolution')}"`);
    }
    return patch;
  }

  private applyControls(): void {
    const on = boolAttr(this.getAttribute('controls'), true);
    this.viewer?.setInteractive(on);
    this.applyFeatures();
  }

  private async loadCharacter(): Promise<void> {
    const v = this.viewer;
    if (!v) return;
    // `src`: a character file or a rigged glTF by URL; else `character`: a built-in name or a URL.
    const source = this.getAttribute('src') || this.getAttribute('character') || 'penguin';
    const generation = this.generation;
    const load = v
      .load(source, document.baseURI)
      .then(() => {
        if (generation === this.generation) this.errorEl.hidden = true;
        this.applyFeatures(); // the name says which character
        this.emit('skeg-ready', { character: v.character?.name ?? '' });
      })
      .catch(() => {
        /* reported through onError → skeg-error; the previous character stays */
      })
      .finally(() => {
        const loadedAt = v.frames;
        this.placeholder.hideWhen(() => v.frames > loadedAt, () => generation === this.generation);
      });
    this.loaded = load;
    await load;
  }

  private showError(message: string): void {
    this.errorEl.textContent = message;
    this.errorEl.hidden = false;
    this.emit('skeg-error', { message });
  }

  private emit<K extends keyof SkegViewerEventMap>(type: K, detail: SkegEventDetail<K>): void {
    this.dispatchEvent(skegEvent(type, detail));
  }

  private readonly onKeyDown = (e: KeyboardEvent): void => {
    if (this.viewer && boolAttr(this.getAttribute('controls'), true) && this.viewer.handleKey(e, true)) e.stopPropagation();
  };

  private readonly onKeyUp = (e: KeyboardEvent): void => {
    if (this.viewer && this.viewer.handleKey(e, false)) e.stopPropagation();
  };

  private readonly onBlur = (): void => {
    this.viewer?.releaseKeys();
  };

  private readonly onPointerDown = (): void => {
    if (document.activeElement !== this) this.focus({ preventScroll: true });
  };
}

// `el.mode`, `el.characterName`, … (element/attributes.ts).
export interface SkegViewerElement extends ReflectedProperties {}
installAttributeProperties(SkegViewerElement.prototype);

/** Defines `<skeg-viewer>` (or `tag`) once; later calls are no-ops, and so is any call where there is no DOM. */
export function defineSkegViewer(tag = 'skeg-viewer'): void {
  if (typeof customElements === 'undefined') return;
  if (!customElements.get(tag)) customElements.define(tag, tag === 'skeg-viewer' ? SkegViewerElement : class extends SkegViewerElement {});
}

declare global {
  interface HTMLElementTagNameMap {
    'skeg-viewer': SkegViewerElement;
  }
}
