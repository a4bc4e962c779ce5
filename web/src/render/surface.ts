// Where a Stage draws: a canvas of its own (one WebGL context: the app) or a 2D canvas fed
// by the page's one shared renderer (shared-renderer.ts: any number of embedded viewers,
// never past the browser's cap on live WebGL contexts). Both survive a lost context: nothing
// is drawn while it is lost (the canvas keeps its last frame) and three.js rebuilds its GPU
// state on restore, so the next frame draws again.

import { ACESFilmicToneMapping, PCFShadowMap, SRGBColorSpace, WebGLRenderer, type Camera, type Scene } from 'three';

/** A canvas a stage renders its scene into. */
export interface RenderSurface {
  /** The canvas on the page (pointer events, focus, capture, screenshots). */
  readonly canvas: HTMLCanvasElement;
  /** The renderer that draws (shared between surfaces of the shared kind). */
  readonly renderer: WebGLRenderer;
  /** True while the WebGL context is lost (frames are skipped, the canvas keeps its image). */
  readonly contextLost: boolean;
  /** Sets the drawing size in CSS pixels. */
  setSize(width: number, height: number): void;
  render(scene: Scene, camera: Camera): void;
  /** Calls `frame(now)` on every animation frame until `null` is passed. */
  setAnimationLoop(frame: ((now: number) => void) | null): void;
  /** Called with true on a context loss and false when it is restored. */
  onContextChange: ((lost: boolean) => void) | null;
  dispose(): void;
}

/** The pixel ratio a surface draws at (at most 2). */
export function pixelRatio(): number {
  return Math.min(globalThis.devicePixelRatio ?? 1, 2);
}

/** A WebGL renderer set up as every Skeg stage wants it. */
export function makeRenderer(canvas?: HTMLCanvasElement): WebGLRenderer {
  const renderer = new WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true, powerPreference: 'high-performance' });
  renderer.outputColorSpace = SRGBColorSpace;
  renderer.toneMapping = ACESFilmicToneMapping;
  renderer.toneMappingExposure = 1.05;
  renderer.shadowMap.enabled = true;
  // three r186 removed PCFSoftShadowMap (it fell back to this with a warning); PCF now
  // samples a rotated Vogel disk, as soft as the old soft type was.
  renderer.shadowMap.type = PCFShadowMap;
  return renderer;
}

/** Watches a canvas for `webglcontextlost` / `webglcontextrestored`. */
export class ContextWatch {
  lost = false;
  constructor(private readonly canvas: HTMLCanvasElement, private readonly changed: (lost: boolean) => void) {
    canvas.addEventListener('webglcontextlost', this.onLost);
    canvas.addEventListener('webglcontextrestored', this.onRestored);
  }

  private readonly onLost = (e: Event): void => {
    // Without preventDefault the browser never restores the context (three.js also calls it).
    e.preventDefault();
    this.lost = true;
    this.changed(true);
  };

  private readonly onRestored = (): void => {
    this.lost = false;
    this.changed(false);
  };

  dispose(): void {
    this.canvas.removeEventListener('webglcontextlost', this.onLost);
    this.canvas.removeEventListener('webglcontextrestored', this.onRestored);
  }
}

/** A surface with its own canvas and WebGL context. */
export class OwnSurface implements RenderSurface {
  readonly renderer = makeRenderer();
  onContextChange: ((lost: boolean) => void) | null = null;
  private readonly watch = new ContextWatch(this.renderer.domElement, (lost) => this.onContextChange?.(lost));

  constructor() {
    this.renderer.setPixelRatio(pixelRatio());
  }

  get canvas(): HTMLCanvasElement {
    return this.renderer.domElement;
  }

  get contextLost(): boolean {
    return this.watch.lost;
  }

  setSize(width: number, height: number): void {
    this.renderer.setSize(width, height, false);
  }

  render(scene: Scene, camera: Camera): void {
    if (!this.watch.lost) this.renderer.render(scene, camera);
  }

  setAnimationLoop(frame: ((now: number) => void) | null): void {
    this.renderer.setAnimationLoop(frame);
  }

  dispose(): void {
    this.watch.dispose();
    this.renderer.dispose();
    this.renderer.forceContextLoss();
  }
}
