// A Node worker thread of the threaded build (rust/pkg-threads): instantiates the module on
// the shared memory it is given, then runs the parts it is sent (see threads-node.ts) until
// told to stop. Plain JavaScript: worker_threads loads it without a TypeScript loader.
import { parentPort, workerData } from 'node:worker_threads';

const { glue, module, memory, control, slot, spinMs } = workerData;
const { initSync, meshPart } = await import(glue);
initSync({ module, memory });

// This worker's control words (threads-node.ts): wake, jobs address, slab count, done, go,
// µs; and the shared next slab to take, after every worker's block.
const ctrl = new Int32Array(control);
const [WAKE, JOBS, SLABS, DONE, GO, MICROS] = [0, 1, 2, 3, 4, 5].map((w) => 8 * slot + w);
const NEXT = ctrl.length - 1;
// From 0, not the current word: a frame woken before this loop started is not missed.
let seen = 0;
parentPort.postMessage('ready');
for (;;) {
  // Between frames: spin for spinMs (the next frame then finds this thread awake: on a VM, a
  // vCPU woken from sleep runs slowly for a while), then sleep.
  const awake = performance.now() + spinMs;
  while (Atomics.load(ctrl, WAKE) === seen && performance.now() < awake);
  Atomics.wait(ctrl, WAKE, seen);
  if (Atomics.load(ctrl, WAKE) < 0) break;
  // Woken at the start of a frame, while the main thread plans it: spin (briefly) until the
  // part is there rather than sleep again. The frame to run is the latest one woken: GO
  // catches up with WAKE once it is planned (frames whose planning threw are skipped, the
  // main thread does not wait for them).
  const until = performance.now() + 20;
  for (;;) {
    const go = Atomics.load(ctrl, GO);
    seen = Atomics.load(ctrl, WAKE);
    if (seen < 0 || go === seen) break;
    if (performance.now() > until) Atomics.wait(ctrl, GO, go, 1);
  }
  if (seen < 0) break;
  const slabs = Atomics.load(ctrl, SLABS);
  const jobs = Atomics.load(ctrl, JOBS);
  // Still that frame (the main thread writes a frame's slabs only after waking it)?
  if (Atomics.load(ctrl, WAKE) !== seen) continue;
  let ok = true;
  const t0 = performance.now();
  try {
    for (let p = Atomics.add(ctrl, NEXT, 1); p < slabs; p = Atomics.add(ctrl, NEXT, 1)) ok &&= meshPart(jobs, p);
  } catch (e) {
    ok = false;
    console.error(`mesh worker ${slot}: ${e?.stack ?? e}`);
  }
  Atomics.store(ctrl, MICROS, Math.round(1000 * (performance.now() - t0)));
  Atomics.store(ctrl, DONE, ok ? seen : -seen);
  Atomics.notify(ctrl, DONE);
}
