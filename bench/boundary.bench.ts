// The per-frame cost of the boundary pattern: one call into WASM, a cached view, a copy into a
// fixed-capacity three.js attribute. Compared with the same chain computed in plain JS/three.
import { Quaternion, Vector3 } from 'three';
import { DynamicLines, Swing } from '../web/src/index.js';
import { loadSkeg } from '../tests/support/wasm-node.js';
import { summarize, table } from './stats.js';
import type { BenchSection } from './run.js';

const _q = new Quaternion();
const _qz = new Quaternion();
const _qx = new Quaternion();
const _p = new Vector3();
const _v = new Vector3();
const Z = new Vector3(0, 0, 1);
const X = new Vector3(1, 0, 0);

/** The same forward pass as rust/src/swing.rs, in three.js, for the comparison. */
function swingJs(out: Float32Array, n: number, length: number, t: number): void {
  _q.identity();
  _p.set(0, 0, 0);
  out[0] = out[1] = out[2] = 0;
  for (let i = 1; i < n; i++) {
    _qz.setFromAxisAngle(Z, 0.35 * Math.sin(1.3 * t + 0.6 * i));
    _qx.setFromAxisAngle(X, 0.2 * Math.cos(0.9 * t + 0.4 * i));
    _q.multiply(_qz).multiply(_qx).normalize();
    _p.add(_v.set(0, length, 0).applyQuaternion(_q));
    out[3 * i] = _p.x;
    out[3 * i + 1] = _p.y;
    out[3 * i + 2] = _p.z;
  }
}

export default async function run(): Promise<BenchSection> {
  loadSkeg();
  const rows: (string | number)[][] = [];
  for (const n of [9, 256, 4096]) {
    const swing = new Swing(n, 0.1);
    const lines = new DynamicLines(n, n - 1);
    const js = new Float32Array(n * 3);
    const frames = n > 1000 ? 400 : 4000;
    const wasmUs: number[] = [];
    const jsUs: number[] = [];
    for (let f = 0; f < frames; f++) {
      const t = f / 60;
      let t0 = performance.now();
      swing.setTime(t);
      lines.update(swing.positions(), swing.bones());
      wasmUs.push((performance.now() - t0) * 1000);
      t0 = performance.now();
      swingJs(js, n, 0.1, t);
      jsUs.push((performance.now() - t0) * 1000);
    }
    const w = summarize(wasmUs.slice(frames / 4));
    const j = summarize(jsUs.slice(frames / 4));
    rows.push([n, w.median.toFixed(2), w.p95.toFixed(2), j.median.toFixed(2), (j.median / w.median).toFixed(1) + '×', swing.viewRebuilds]);
    swing.dispose();
    lines.dispose();
  }
  return {
    title: 'Boundary: swinging chain, per frame (WASM pose + view + attribute copy vs three.js math)',
    markdown:
      table(['joints', 'WASM+copy median µs', 'p95 µs', 'three.js FK median µs', 'ratio', 'view rebuilds'], rows) +
      '\n\nThe WASM column includes the copy into the DynamicDraw attribute; the three.js column computes only the pose. `view rebuilds` = 1 shows the view over WASM memory was built once and reused every frame.',
  };
}
