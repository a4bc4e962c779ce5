// prefers-reduced-motion, read where there may be no DOM (the library is imported in Node).

/** True when the user asked the system for less motion. */
export function prefersReducedMotion(): boolean {
  return globalThis.matchMedia?.('(prefers-reduced-motion: reduce)').matches ?? false;
}

/** True on a touch screen as the main pointer (phones, tablets). */
export function coarsePointer(): boolean {
  return globalThis.matchMedia?.('(pointer: coarse)').matches ?? false;
}
