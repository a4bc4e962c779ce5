// The threaded build (rust/pkg-threads, `npm run build:wasm:threads`) in Node: the module on
// a shared memory, worker threads that run the slabs of a frame (RawBody.polygonizeBegin /
// meshPart / polygonizeFinish) while this thread runs the first. Shared by the unit tests and
// the benchmarks.
import { existsSync, readFileSync } from 'node:fs';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { Worker } from 'node:worker_threads';

export const THREADS_DIR = fileURLToPath(new URL('../../rust/pkg-threads/', import.meta.url));
const GLUE = pathToFileURL(`${THREADS_DIR}skeg.js`).href;

/** What the threaded module exports that the pool and its users need. */
export interface ThreadedRawBody {
  clear(): void;
  addBall(x: number, y: number, z: number, s: number, r: number, sub: number, g: number, k: number, cr: number, cg: number, cb: number): number;
  setBounds(a: number, b: number, c: number, d: number, e: number, f: number): void;
  polygonize(iso: number, cellSize: number, resolution: number): number;
  polygonizeBegin(iso: number, cellSize: number, resolution: number, parts: number): number;
  polygonizeFinish(): number;
  jobsPtr(): number;
  readonly partCount: number;
  partRange(p: number): Uint32Array;
  readonly vertexCount: number;
  readonly triangleCount: number;
  positionsPtr(): number;
  indicesPtr(): number;
  normalsPtr(): number;
  readonly maxVertices: number;
  readonly maxTriangles: number;
  readonly overflow: boolean;
  free(): void;
}

export interface ThreadedSkeg {
  RawBody: { new (maxVertices: number, maxTriangles: number): ThreadedRawBody; simd(): boolean };
  meshPart(jobs: number, part: number): boolean;
  memory: WebAssembly.Memory;
}

/**
 * True when the run opted out of the threaded build (`SKEG_NO_THREADS=1`: a machine without
 * the pinned nightly). Its tests are then skipped, and the run says so at its top
 * (tests/support/run-banner.ts); otherwise a missing threaded build fails them.
 */
export const NO_THREADS = process.env.SKEG_NO_THREADS === '1';

/** What to do when the threaded build is missing. */
export const NO_THREADS_HINT = 'run npm run build:wasm:threads (it needs the pinned nightly: npm run setup), or set SKEG_NO_THREADS=1 to skip the threaded tests';

/** True when the threaded build is there. */
export function threadedBuilt(): boolean {
  return existsSync(`${THREADS_DIR}skeg_bg.wasm`);
}

/**
 * The module on this thread plus `workers` worker threads on the same memory. `mesh(body,
 * …)` makes one frame in 1 + workers slabs: this thread runs the first while each worker runs
 * one more, then the slabs are welded.
 */
type Glue = { initSync(o: { module: WebAssembly.Module }): { memory: WebAssembly.Memory } } & Omit<ThreadedSkeg, 'memory'>;
let loaded: Promise<{ glue: Glue; module: WebAssembly.Module; memory: WebAssembly.Memory }> | null = null;

/** The threaded module on this thread, once per process (every pool's workers join it). */
function loadThreaded(): Promise<{ glue: Glue; module: WebAssembly.Module; memory: WebAssembly.Memory }> {
  loaded ??= (async () => {
    const glue = (await import(GLUE)) as Glue;
    const module = new WebAssembly.Module(readFileSync(`${THREADS_DIR}skeg_bg.wasm`));
    const { memory } = glue.initSync({ module });
    if (!(memory.buffer instanceof SharedArrayBuffer)) throw new Error('the threaded build has no shared memory');
    return { glue, module, memory };
  })();
  return loaded;
}

/** The control word holding the next slab to take, after `workers` blocks of 8. */
const NEXT = (workers: number) => 8 * workers;

export class MeshPool {
  private constructor(
    readonly skeg: ThreadedSkeg,
    private readonly workers: Worker[],
    private readonly ctrl: Int32Array,
    private readonly slabs: number,
  ) {}

  /**
   * `spinMs`: how long a worker spins after a frame before it sleeps (0: sleeps at once). A
   * worker kept spinning between frames wakes instantly and at full speed; one that sleeps
   * pays the wake-up (on this VM, a vCPU woken from sleep runs slowly for a while).
   * `slabs` (1 … 4, default 1 + workers): how many slabs a frame is cut into. The threads
   * take slabs in turn from a shared counter, so with more slabs than threads a thread that
   * started late (a worker just woken) takes fewer; each slab boundary costs a seam.
   */
  static async start(workers: number, { spinMs = 0, slabs = 1 + workers }: { spinMs?: number; slabs?: number } = {}): Promise<MeshPool> {
    if (!(Number.isInteger(slabs) && slabs >= 1 && slabs <= 4)) throw new Error(`slabs must be 1 … 4, got ${slabs}`);
    if (!threadedBuilt()) throw new Error(`no threaded build in ${THREADS_DIR}: ${NO_THREADS_HINT}`);
    const { glue, module, memory } = await loadThreaded();
    // 8 words per worker: wake, jobs address, slab count, done, go, µs; then the next slab
    // to take (see mesh-worker.mjs).
    const control = new SharedArrayBuffer(32 * workers + 4);
    const ctrl = new Int32Array(control);
    const pool: Worker[] = [];
    const ready: Promise<void>[] = [];
    for (let slot = 0; slot < workers; slot++) {
      const w = new Worker(new URL('./mesh-worker.mjs', import.meta.url), { workerData: { glue: GLUE, module, memory, control, slot, spinMs } });
      ready.push(new Promise((resolve, reject) => {
        w.once('message', (m) => (m === 'ready' ? resolve() : reject(new Error(`mesh worker ${slot}: ${String(m)}`))));
        w.once('error', reject);
      }));
      pool.push(w);
    }
    await Promise.all(ready);
    return new MeshPool({ RawBody: glue.RawBody, meshPart: glue.meshPart, memory }, pool, ctrl, slabs);
  }

  /** Time the last frame's slabs took (ms) on each thread: this one's, then each worker's. */
  readonly partMs: number[] = [];

  /**
   * Meshes `body` in up to `slabs` slabs; returns the triangle count. The workers are woken
   * first, so that they are up by the time the frame is planned; then every thread takes
   * slabs until none is left.
   */
  mesh(body: ThreadedRawBody, iso: number, cellSize: number, resolution: number): number {
    // A frame that overflowed grew the buffers (polygonizeFinish): run it again, as the
    // one-thread polygonize does, until it fits or the buffers stop growing.
    for (;;) {
      const capacity = body.maxVertices + body.maxTriangles;
      const triangles = this.meshOnce(body, iso, cellSize, resolution);
      if (!body.overflow || body.maxVertices + body.maxTriangles === capacity) return triangles;
    }
  }

  private meshOnce(body: ThreadedRawBody, iso: number, cellSize: number, resolution: number): number {
    const ctrl = this.ctrl;
    const k = this.workers.length;
    const seq: number[] = [];
    for (let w = 0; w < k; w++) {
      seq.push(Atomics.add(ctrl, 8 * w, 1) + 1);
      Atomics.notify(ctrl, 8 * w);
    }
    let n = 0;
    try {
      n = body.polygonizeBegin(iso, cellSize, resolution, this.slabs);
    } finally {
      // The slabs of this frame (0 when planning threw), taken from the counter.
      const jobs = n > 0 ? body.jobsPtr() : 0;
      Atomics.store(ctrl, NEXT(k), 0);
      for (let w = 0; w < k; w++) {
        ctrl[8 * w + 1] = jobs;
        ctrl[8 * w + 2] = n;
        Atomics.store(ctrl, 8 * w + 4, seq[w]!);
        Atomics.notify(ctrl, 8 * w + 4);
      }
    }
    const t0 = performance.now();
    for (let p = Atomics.add(ctrl, NEXT(k), 1); p < n; p = Atomics.add(ctrl, NEXT(k), 1)) {
      if (!this.skeg.meshPart(body.jobsPtr(), p)) throw new Error(`slab ${p} of the frame was already taken`);
    }
    this.partMs[0] = performance.now() - t0;
    const deadline = performance.now() + 10_000;
    for (let w = 0; w < k; w++) {
      for (let spins = 0; ; spins++) {
        const done = Atomics.load(ctrl, 8 * w + 3);
        if (done === seq[w]) break;
        // The worker's console (its error message) reaches this thread once it is free again.
        if (done === -seq[w]!) throw new Error(`worker ${w} could not run its slabs (see its error above)`);
        if (performance.now() > deadline) throw new Error(`worker ${w} did not finish its slabs within 10 s`);
        // Spin first (the worker is usually about done), then sleep.
        if (spins > 20_000) Atomics.wait(ctrl, 8 * w + 3, done, 1);
      }
      this.partMs[w + 1] = Atomics.load(ctrl, 8 * w + 5) / 1000;
    }
    return body.polygonizeFinish();
  }

  async close(): Promise<void> {
    for (let w = 0; w < this.workers.length; w++) {
      Atomics.store(this.ctrl, 8 * w, -1);
      Atomics.notify(this.ctrl, 8 * w);
    }
    await Promise.all(this.workers.map((w) => w.terminate()));
  }
}
