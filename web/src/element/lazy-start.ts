// When a <skeg-viewer> starts: `loading="lazy"` (the default) waits until the element comes
// within a margin of the viewport (IntersectionObserver), so a page of many viewers loads
// WASM and makes viewers only for those the reader gets near; `loading="eager"` starts at once.

/** How far outside the viewport a lazy viewer starts (CSS margin of the observer's root). */
export const LAZY_MARGIN = '300px';

export type LoadingMode = 'lazy' | 'eager';

/** The loading mode from the attribute; null for a value that is neither. */
export function loadingMode(value: string | null): LoadingMode | null {
  if (value === null || value.trim() === '') return 'lazy';
  const v = value.trim().toLowerCase();
  return v === 'lazy' || v === 'eager' ? v : null;
}

/** Calls `start` once: now (eager) or when `element` nears the viewport (lazy). */
export class LazyStart {
  private observer: IntersectionObserver | null = null;
  private started = false;

  constructor(element: Element, mode: LoadingMode, private readonly start: () => void) {
    if (mode === 'eager' || typeof IntersectionObserver === 'undefined') {
      this.now();
      return;
    }
    this.observer = new IntersectionObserver((entries) => {
      if (entries.some((e) => e.isIntersecting)) this.now();
    }, { rootMargin: LAZY_MARGIN });
    this.observer.observe(element);
  }

  /** True once `start` has been called. */
  get done(): boolean {
    return this.started;
  }

  /** Starts now (e.g. `loading` changed to "eager"); no-op when already started. */
  now(): void {
    if (this.started) return;
    this.started = true;
    this.dispose();
    this.start();
  }

  dispose(): void {
    this.observer?.disconnect();
    this.observer = null;
  }
}
