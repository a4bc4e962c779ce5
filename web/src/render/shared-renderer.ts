// One WebGL renderer for every embedded viewer of a page (the three.js "multiple views"
// pattern, rendered then copied): each viewer's SharedSurface owns a plain 2D canvas; to draw
// a frame it renders its scene into the corner of the shared renderer's off-page canvas
// (viewport and scissor) and copies those pixels into its own canvas at once. One context,
// one set of compiled shaders, any number of viewers: Chromium keeps at most 16 live WebGL
// contexts and drops the oldest beyond that. The renderer is made by the first surface and
// released (context and all) with the last.

import type { Camera, Scene, WebGLRenderer } from 'three';
import { ContextWatch, makeRenderer, pixelRatio, type RenderSurface } from './surface.js';

/** The page's shared renderer, counted by the surfaces using it. */
class SharedRenderer {
  readonly renderer: WebGLRenderer = makeRenderer(document.createElement('canvas'));
  readonly surfaces = new Set<SharedSurface>();
  readonly watch = new ContextWatch(this.renderer.domElement, (lost) => {
    for (const s of this.surfaces) s.onContextChange?.(lost);
  });
  private width = 0;
  private height = 0;

  constructor() {
    this.renderer.setPixelRatio(1);
    this.renderer.setScissorTest(true);
  }

  /**
   * Renders `scene` at `width` × `height` device pixels and copies it into `target`.
   * The shared canvas only grows (to the largest viewer), so no frame reallocates it.
   */
  draw(scene: Scene, camera: Camera, target: CanvasRenderingContext2D, width: number, height: number): void {
    if (this.watch.lost) return;
    if (width > this.width || height > this.height) {
      this.width = Math.max(this.width, width);
      this.height = Math.max(this.height, height);
      this.renderer.setSize(this.width, this.height, false);
    }
    this.renderer.setViewport(0, 0, width, height);
    this.renderer.setScissor(0, 0, width, height);
    this.renderer.render(scene, camera);
    // GL's origin is the bottom left: the viewport is the canvas's bottom rows.
    target.drawImage(this.renderer.domElement, 0, this.height - height, width, height, 0, 0, width, height);
  }

  dispose(): void {
    this.watch.dispose();
    this.renderer.dispose();
    this.renderer.forceContextLoss();
  }
}

let shared: SharedRenderer | null = null;

/** The shared renderer's WebGL context (null when no viewer uses it): for tests and diagnostics. */
export function sharedContext(): WebGLRenderingContext | WebGL2RenderingContext | null {
  return shared?.renderer.getContext() ?? null;
}

/** A viewer's 2D canvas, drawn by the page's shared renderer. */
export class SharedSurface implements RenderSurface {
  readonly canvas = document.createElement('canvas');
  onContextChange: ((lost: boolean) => void) | null = null;
  private readonly owner: SharedRenderer;
  private readonly context: CanvasRenderingContext2D;
  private frame: ((now: number) => void) | null = null;
  private request = 0;
  private disposed = false;

  constructor() {
    shared ??= new SharedRenderer();
    this.owner = shared;
    this.owner.surfaces.add(this);
    const context = this.canvas.getContext('2d', { alpha: false });
    if (!context) throw new Error('<skeg-viewer>: this browser gives no 2D canvas context');
    this.context = context;
  }

  get renderer(): WebGLRenderer {
    return this.owner.renderer;
  }

  get contextLost(): boolean {
    return this.owner.watch.lost;
  }

  setSize(width: number, height: number): void {
    const r = pixelRatio();
    this.canvas.width = Math.max(1, Math.round(width * r));
    this.canvas.height = Math.max(1, Math.round(height * r));
  }

  render(scene: Scene, camera: Camera): void {
    if (!this.disposed) this.owner.draw(scene, camera, this.context, this.canvas.width, this.canvas.height);
  }

  setAnimationLoop(frame: ((now: number) => void) | null): void {
    this.frame = frame;
    cancelAnimationFrame(this.request);
    if (frame) this.request = requestAnimationFrame(this.tick);
  }

  private readonly tick = (now: number): void => {
    if (!this.frame) return;
    this.request = requestAnimationFrame(this.tick);
    this.frame(now);
  };

  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.setAnimationLoop(null);
    this.owner.surfaces.delete(this);
    if (this.owner.surfaces.size === 0 && shared === this.owner) {
      this.owner.dispose();
      shared = null;
    }
  }
}
