// The foundation demo chain: a WASM-owned skeleton whose positions JS reads without copying.

import { RawSwing } from '../../rust/pkg/skeg.js';
import { f32View, u32View, wasmExports, type WasmView } from './wasm.js';

/** A swinging chain computed in Rust each frame (joint 0 fixed at the origin). */
export class Swing {
  private raw: RawSwing | null;
  private readonly positionsView: WasmView<Float32Array>;
  private readonly bonesView: WasmView<Uint32Array>;

  /**
   * @param jointCount 2 to 4096 joints
   * @param boneLength metres, positive
   * @throws Error with the Rust side's message when out of range
   */
  constructor(jointCount: number, boneLength: number) {
    wasmExports();
    const raw = new RawSwing(jointCount, boneLength);
    this.raw = raw;
    this.positionsView = f32View(() => this.live().positionsPtr(), () => this.live().positionsLen());
    this.bonesView = u32View(() => this.live().bonesPtr(), () => this.live().bonesLen());
  }

  private live(): RawSwing {
    if (!this.raw) throw new Error('this Swing was disposed');
    return this.raw;
  }

  get jointCount(): number {
    return this.live().jointCount;
  }

  get boneLength(): number {
    return this.live().boneLength;
  }

  /** Poses the chain at time `t` seconds. */
  setTime(t: number): void {
    this.live().setTime(t);
  }

  /** Joint positions, 3 floats per joint, a view into WASM memory (no copy). */
  positions(): Float32Array {
    return this.positionsView.get();
  }

  /** Bones as (parent, child) index pairs, a view into WASM memory. */
  bones(): Uint32Array {
    return this.bonesView.get();
  }

  /** How often the positions view was rebuilt (1 unless memory grew). */
  get viewRebuilds(): number {
    return this.positionsView.rebuilds;
  }

  /** Frees the WASM object; the instance is unusable afterwards. Safe to call twice. */
  dispose(): void {
    this.raw?.free();
    this.raw = null;
  }
}
