// The events <skeg-viewer> dispatches, typed once: their details, the event map, and the
// global HTMLElementEventMap augmentation that makes
// `el.addEventListener('skeg-step', (e) => e.detail.steps)` type-check in the page's code.
// Every event bubbles and is composed (it leaves the shadow root).

/** Detail of `skeg-ready`: a character finished loading. */
export interface SkegReadyDetail {
  /** The character's name (its document's `name`, or the glTF file's name). */
  character: string;
}
/** Detail of `skeg-step`: a walk step finished. */
export interface SkegStepDetail {
  /** Steps completed so far. */
  steps: number;
}
/** Detail of `skeg-drag`: a joint was dragged. */
export interface SkegDragDetail {
  joint: string;
  /** Where the joint was dragged to (model space, metres). */
  target: [number, number, number];
}
/** Detail of `skeg-drag-start` and `skeg-drag-end`: one drag of one joint (one undo step). */
export interface SkegDragEdgeDetail {
  joint: string;
}
/** Detail of `skeg-error`: a bad file, URL or attribute; the viewer keeps its last good state. */
export interface SkegErrorDetail {
  message: string;
}

/** The events of <skeg-viewer>, by type. */
export interface SkegViewerEventMap {
  'skeg-ready': CustomEvent<SkegReadyDetail>;
  'skeg-step': CustomEvent<SkegStepDetail>;
  'skeg-drag': CustomEvent<SkegDragDetail>;
  'skeg-drag-start': CustomEvent<SkegDragEdgeDetail>;
  'skeg-drag-end': CustomEvent<SkegDragEdgeDetail>;
  'skeg-error': CustomEvent<SkegErrorDetail>;
}

/** The event types, in the order the README's table lists them. */
export const SKEG_EVENT_TYPES = ['skeg-ready', 'skeg-step', 'skeg-drag-start', 'skeg-drag', 'skeg-drag-end', 'skeg-error'] as const satisfies readonly (keyof SkegViewerEventMap)[];

/** The detail type of event `K`. */
export type SkegEventDetail<K extends keyof SkegViewerEventMap> = SkegViewerEventMap[K]['detail'];

/** A bubbling, composed event of type `type` carrying `detail`. */
export function skegEvent<K extends keyof SkegViewerEventMap>(type: K, detail: SkegEventDetail<K>): CustomEvent<SkegEventDetail<K>> {
  return new CustomEvent(type, { detail, bubbles: true, composed: true });
}

declare global {
  // Bubbling, so a listener on any element (or the viewer itself) sees them typed.
  interface HTMLElementEventMap extends SkegViewerEventMap {}
}
