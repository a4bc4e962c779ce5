// The three.js stage of a viewer: scene, camera, soft lights with a shadowed floor,
// OrbitControls, and a canvas that follows its container's size (ResizeObserver). It draws
// through a RenderSurface: its own WebGL canvas (the app), or a 2D canvas fed by the page's
// shared renderer (`shared`: embedded viewers, any number of them on a page).

import {
  Color, DirectionalLight, Fog, GridHelper, HemisphereLight, LineBasicMaterial, Mesh, MeshStandardMaterial,
  PerspectiveCamera, PlaneGeometry, Scene, type WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { SharedSurface } from '../render/shared-renderer.js';
import { OwnSurface, type RenderSurface } from '../render/surface.js';

export interface StageOptions {
  background?: string;
  shadows?: boolean;
  /** Draw with the page's one shared renderer (no WebGL context of its own). */
  shared?: boolean;
  /** Told when the WebGL context is lost (true) and restored (false). */
  onContextChange?: (lost: boolean) => void;
}

/** Everything drawn around the character; `dispose()` releases its GPU resources (and its own context). */
export class Stage {
  readonly surface: RenderSurface;
  readonly scene = new Scene();
  readonly camera = new PerspectiveCamera(40, 1, 0.02, 200);
  readonly controls: OrbitControls;
  readonly sun = new DirectionalLight(0xfff4e8, 2.4);
  readonly floor: Mesh;
  readonly grid: GridHelper;
  private readonly observer: ResizeObserver;

  constructor(readonly container: HTMLElement, options: StageOptions = {}) {
    this.surface = options.shared ? new SharedSurface() : new OwnSurface();
    this.surface.onContextChange = options.onContextChange ?? null;
    this.sun.castShadow = options.shadows ?? true;
    const canvas = this.surface.canvas;
    canvas.style.display = 'block';
    canvas.style.width = '100%';
    canvas.style.height = '100%';
    canvas.style.touchAction = 'none';
    canvas.tabIndex = 0;
    container.appendChild(canvas);

    this.setBackground(options.background ?? '#1d2330');
    this.camera.position.set(1.6, 1.25, 2.3);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.set(0, 0.45, 0);
    this.controls.enableDamping = true;
    this.controls.dampingFactor = 0.12;
    this.controls.maxPolarAngle = Math.PI * 0.495;
    this.controls.minDistance = 0.3;
    this.controls.maxDistance = 30;
    this.controls.update();

    this.scene.add(new HemisphereLight(0xdfe8ff, 0x3a3128, 1.15));
    this.sun.position.set(2.5, 4.5, 2.0);
    this.sun.shadow.mapSize.set(1024, 1024);
    this.sun.shadow.camera.left = -2;
    this.sun.shadow.camera.right = 2;
    this.sun.shadow.camera.top = 2;
    this.sun.shadow.camera.bottom = -2;
    this.sun.shadow.camera.near = 0.5;
    this.sun.shadow.camera.far = 12;
    this.sun.shadow.bias = -0.0005;
    this.sun.shadow.normalBias = 0.02;
    this.scene.add(this.sun, this.sun.target);

    this.floor = new Mesh(new PlaneGeometry(80, 80), new MeshStandardMaterial({ color: 0x9aa4b5, roughness: 0.95, metalness: 0 }));
    this.floor.rotation.x = -Math.PI / 2;
    this.floor.receiveShadow = true;
    this.scene.add(this.floor);
    this.grid = new GridHelper(80, 160, 0x6d7890, 0x818ba0);
    this.grid.position.y = 0.0005;
    const gridMaterial = this.grid.material as LineBasicMaterial;
    gridMaterial.transparent = true;
    gridMaterial.opacity = 0.5;
    this.scene.add(this.grid);

    this.observer = new ResizeObserver(() => this.resize());
    this.observer.observe(container);
    this.resize();
  }

  /** Sets the background (and matching fog) from a CSS colour. */
  setBackground(css: string): void {
    const color = new Color();
    try {
      color.setStyle(css);
    } catch {
      color.set('#1d2330');
    }
    this.scene.background = color;
    this.scene.fog = new Fog(color, 8, 30);
  }

  /** CSS pixels on the right that something covers (the app's settings panel): see `insetRight`. */
  private inset = 0;

  /**
   * Keeps the view's centre in the part of the canvas that `px` CSS pixels on the right do not
   * cover (the app's open settings panel): the camera's image is shifted left by half of them
   * (a view offset), so the orbit target, and the character framed on it, sit in the middle of
   * what can be seen. 0 (the default, and for the element): the whole canvas.
   */
  set insetRight(px: number) {
    const w = Math.max(1, this.container.clientWidth);
    const inset = Number.isFinite(px) ? Math.min(Math.max(0, Math.round(px)), Math.floor(0.6 * w)) : 0;
    if (inset === this.inset) return;
    this.inset = inset;
    this.resize();
  }

  get insetRight(): number {
    return this.inset;
  }

  /** The aspect ratio of the part of the canvas left uncovered (width − insetRight) / height. */
  get freeAspect(): number {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    return Math.max(1, w - this.inset) / h;
  }

  /** Matches the drawing buffer and camera to the container's size (and the inset). */
  resize(): void {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.surface.setSize(w, h);
    const inset = Math.min(this.inset, Math.floor(0.6 * w));
    this.camera.aspect = (w + inset) / h;
    // A virtual image inset px wider, of which the canvas shows the right w: its centre, where
    // the orbit target projects, lands at (w − inset) / 2.
    if (inset > 0) this.camera.setViewOffset(w + inset, h, inset, 0, w, h);
    else this.camera.clearViewOffset();
    this.camera.updateProjectionMatrix();
  }

  /** Keeps the shadow camera around `x, z` (the character) so shadows stay sharp. */
  followShadow(x: number, z: number): void {
    this.sun.position.set(x + 2.5, 4.5, z + 2.0);
    this.sun.target.position.set(x, 0, z);
  }

  /** The renderer that draws this stage (the page's shared one for a shared stage). */
  get renderer(): WebGLRenderer {
    return this.surface.renderer;
  }

  /** The canvas on the page. */
  get canvas(): HTMLCanvasElement {
    return this.surface.canvas;
  }

  render(): void {
    this.controls.update();
    this.surface.render(this.scene, this.camera);
  }

  dispose(): void {
    this.observer.disconnect();
    this.controls.dispose();
    this.floor.geometry.dispose();
    (this.floor.material as MeshStandardMaterial).dispose();
    this.grid.dispose();
    this.sun.dispose(); // its shadow map, which a shared renderer would otherwise keep
    this.surface.dispose();
    this.surface.canvas.remove();
  }
}
