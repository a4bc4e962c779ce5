// A polite live region (role="status"): what the user did or should know, said once by screen
// readers (a pin, a new root, a step, a character loaded), never the running walk and solver
// figures. Visually hidden; styled through the CSSOM, so a strict CSP needs no inline style.

export interface Announcer {
  readonly element: HTMLElement;
  /** Says `text` (the same text again is said again). */
  say(text: string): void;
}

/** Makes the hidden region; the caller places `element` (once) where it is read. */
export function createAnnouncer(): Announcer {
  const element = document.createElement('div');
  element.setAttribute('role', 'status');
  element.setAttribute('aria-live', 'polite');
  element.setAttribute('aria-atomic', 'true');
  element.className = 'skeg-announcer';
  Object.assign(element.style, {
    position: 'absolute', width: '1px', height: '1px', margin: '-1px', padding: '0', border: '0',
    overflow: 'hidden', clip: 'rect(0 0 0 0)', clipPath: 'inset(50%)', whiteSpace: 'nowrap',
  });
  return {
    element,
    say(text: string) {
      // The same text again must still change the region to be said again: a no-break space
      // at its end makes it differ without changing what is read.
      element.textContent = element.textContent === text ? `${text}\u00a0` : text;
    },
  };
}
