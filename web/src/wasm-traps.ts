// Traps: a Rust panic inside WASM surfaces in JavaScript as a bare `WebAssembly.RuntimeError:
// unreachable`. Every method, getter and static factory of the Raw* classes is wrapped once,
// at init, so that such a trap becomes an Error that says what happened and during which
// call, whichever wrapper (Rig, Body, Gait, Character, Swing) or direct user made the call.
// Ordinary errors (bad input, as JsError) pass through untouched.

import { RawBody, RawGait, RawRig, RawSwing } from '../../rust/pkg/skeg.js';

/** The message of a trap, e.g. "internal error in the Skeg WASM module (RuntimeError: unreachable) during RawBody.polygonize". */
export function trapMessage(e: WebAssembly.RuntimeError, during: string): string {
  return `internal error in the Skeg WASM module (RuntimeError: ${e.message}) during ${during}`;
}

/** `e` as an Error with a clear message when it is a trap; otherwise `e` itself. */
export function explainTrap(e: unknown, during: string): unknown {
  return e instanceof WebAssembly.RuntimeError ? new Error(trapMessage(e, during), { cause: e }) : e;
}

function guard<T extends (...args: never[]) => unknown>(f: T, during: string): T {
  return function (this: unknown, ...args: never[]) {
    try {
      return f.apply(this, args);
    } catch (e) {
      throw explainTrap(e, during);
    }
  } as T;
}

function guardObject(target: object, owner: string): void {
  for (const key of Object.getOwnPropertyNames(target)) {
    if (key === 'constructor' || key === 'prototype' || key === 'length' || key === 'name' || key.startsWith('__')) continue;
    const d = Object.getOwnPropertyDescriptor(target, key)!;
    const during = `${owner}.${key}`;
    if (typeof d.value === 'function') d.value = guard(d.value as (...a: never[]) => unknown, during);
    else if (d.get) d.get = guard(d.get, during);
    else continue;
    if (d.set) d.set = guard(d.set, during);
    Object.defineProperty(target, key, d);
  }
}

let guarded = false;

/** Wraps the Raw* classes once (called by init; later calls do nothing). */
export function guardTraps(): void {
  if (guarded) return;
  guarded = true;
  const classes: [string, { prototype: object }][] = [['RawRig', RawRig], ['RawBody', RawBody], ['RawGait', RawGait], ['RawSwing', RawSwing]];
  for (const [name, cls] of classes) {
    guardObject(cls.prototype, name);
    guardObject(cls, name);
  }
}
