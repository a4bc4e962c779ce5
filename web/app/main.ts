// The demo app (foundation slice): a chain of joints and bones computed in Rust each frame,
// drawn by three.js from views over WASM memory, with OrbitControls, an fps readout and a
// resize-aware canvas. Imports only the public library entry.

import {
  AmbientLight, Color, DirectionalLight, GridHelper, InstancedMesh, LineBasicMaterial, LineSegments,
  Matrix4, MeshStandardMaterial, PerspectiveCamera, Scene, SphereGeometry, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { DynamicLines, Swing, init, version } from '../src/index.js';

const stage = document.getElementById('stage')!;
const fpsEl = document.getElementById('fps')!;
const statusEl = document.getElementById('status')!;

/** State the browser tests read (window.skeg). */
interface AppState {
  ready: boolean;
  version: string;
  frames: number;
  jointCount: number;
  positions: () => number[];
}
declare global {
  interface Window { skeg?: AppState }
}

async function main(): Promise<void> {
  await init();
  const renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(devicePixelRatio, 2));
  stage.appendChild(renderer.domElement);

  const scene = new Scene();
  scene.background = new Color(0x1d2330);
  const camera = new PerspectiveCamera(45, 1, 0.05, 100);
  camera.position.set(2.6, 1.9, 3.4);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(0, 0.9, 0);
  controls.enableDamping = true;
  controls.update();

  scene.add(new AmbientLight(0xffffff, 0.6));
  const sun = new DirectionalLight(0xffffff, 2.2);
  sun.position.set(3, 5, 2);
  scene.add(sun);
  scene.add(new GridHelper(6, 12, 0x4a5670, 0x2c3445));

  const swing = new Swing(9, 0.22);
  const lines = new DynamicLines(swing.jointCount, swing.jointCount - 1);
  scene.add(new LineSegments(lines.geometry, new LineBasicMaterial({ color: 0xf2f5fa })));
  const joints = new InstancedMesh(
    new SphereGeometry(0.045, 20, 14),
    new MeshStandardMaterial({ color: 0xffa040, roughness: 0.45 }),
    swing.jointCount,
  );
  joints.frustumCulled = false;
  scene.add(joints);
  const m = new Matrix4();

  function resize(): void {
    const { clientWidth: w, clientHeight: h } = stage;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
  new ResizeObserver(resize).observe(stage);
  resize();

  const state: AppState = {
    ready: false,
    version: version(),
    frames: 0,
    jointCount: swing.jointCount,
    positions: () => Array.from(swing.positions()),
  };
  window.skeg = state;
  statusEl.textContent = `Skeg ${state.version} — drag to orbit`;

  let last = performance.now();
  let fpsFrames = 0;
  let fpsStart = last;
  renderer.setAnimationLoop((now) => {
    swing.setTime(now / 1000);
    const p = swing.positions();
    lines.update(p, swing.bones());
    for (let i = 0; i < swing.jointCount; i++) {
      m.makeTranslation(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
      joints.setMatrixAt(i, m);
    }
    joints.instanceMatrix.needsUpdate = true;
    controls.update();
    renderer.render(scene, camera);
    state.frames++;
    state.ready = true;
    fpsFrames++;
    if (now - fpsStart > 500) {
      fpsEl.textContent = `${((fpsFrames * 1000) / (now - fpsStart)).toFixed(0)} fps · ${(now - last).toFixed(1)} ms`;
      fpsFrames = 0;
      fpsStart = now;
    }
    last = now;
  });
}

main().catch((e: unknown) => {
  statusEl.textContent = `Skeg failed to start: ${e instanceof Error ? e.message : String(e)}`;
  statusEl.classList.add('error');
  console.error(e);
});
