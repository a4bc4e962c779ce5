// The three.js stage of a viewer: renderer, scene, camera, soft lights with a shadowed floor,
// OrbitControls, and a canvas that follows its container's size (ResizeObserver).

import {
  ACESFilmicToneMapping, Color, DirectionalLight, Fog, GridHelper, HemisphereLight, LineBasicMaterial, Mesh, MeshStandardMaterial,
  PCFShadowMap, PerspectiveCamera, PlaneGeometry, Scene, SRGBColorSpace, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export interface StageOptions {
  background?: string;
  shadows?: boolean;
}

/** Everything drawn around the character; `dispose()` releases the WebGL context. */
export class Stage {
  readonly renderer: WebGLRenderer;
  readonly scene = new Scene();
  readonly camera = new PerspectiveCamera(40, 1, 0.02, 200);
  readonly controls: OrbitControls;
  readonly sun = new DirectionalLight(0xfff4e8, 2.4);
  readonly floor: Mesh;
  readonly grid: GridHelper;
  private readonly observer: ResizeObserver;

  constructor(readonly container: HTMLElement, options: StageOptions = {}) {
    this.renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true, powerPreference: 'high-performance' });
    this.renderer.setPixelRatio(Math.min(globalThis.devicePixelRatio ?? 1, 2));
    this.renderer.outputColorSpace = SRGBColorSpace;
    this.renderer.toneMapping = ACESFilmicToneMapping;
    this.renderer.toneMappingExposure = 1.05;
    this.renderer.shadowMap.enabled = options.shadows ?? true;
    // three r186 removed PCFSoftShadowMap (it fell back to this with a warning); PCF now
    // samples a rotated Vogel disk, as soft as the old soft type was.
    this.renderer.shadowMap.type = PCFShadowMap;
    const canvas = this.renderer.domElement;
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
    this.sun.castShadow = true;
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

  /** Matches the drawing buffer and camera to the container's size. */
  resize(): void {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  /** Keeps the shadow camera around `x, z` (the character) so shadows stay sharp. */
  followShadow(x: number, z: number): void {
    this.sun.position.set(x + 2.5, 4.5, z + 2.0);
    this.sun.target.position.set(x, 0, z);
  }

  render(): void {
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
  }

  dispose(): void {
    this.observer.disconnect();
    this.controls.dispose();
    this.floor.geometry.dispose();
    (this.floor.material as MeshStandardMaterial).dispose();
    this.grid.dispose();
    this.renderer.dispose();
    this.renderer.forceContextLoss();
    this.renderer.domElement.remove();
  }
}
