// The accessible side of <skeg-viewer>: a role and a name on the host (role="application"
// while it takes keys and pointer posing, role="img" with controls off; the name from `alt`,
// by default one that names the character), one tab stop (the host: the canvas inside takes
// none), a polite live region for what the user did, and prefers-reduced-motion.

import { createAnnouncer, type Announcer } from '../ui/announcer.js';
import { prefersReducedMotion } from '../ui/reduced-motion.js';

/** The `motion` attribute: `auto` (default) follows prefers-reduced-motion; `full` asks for motion. */
export type MotionValue = 'auto' | 'reduce' | 'full';

/** The default accessible name for a character (the `alt` attribute replaces it). */
export function defaultAlt(character: string | null, interactive: boolean): string {
  const who = character ? `The ${character}` : 'A character';
  return interactive
    ? `${who}, a 3-D character by Skeg: press ? for keys (walk with Space and W; pose with [ ], the arrows and Enter)`
    : `${who}, a 3-D character by Skeg`;
}

export class ElementA11y {
  readonly announcer: Announcer;
  /** Whether the host's role and aria-label are ours (an author's own are left alone). */
  private readonly ownRole: boolean;
  private readonly ownLabel: boolean;

  constructor(private readonly host: HTMLElement, root: ShadowRoot) {
    this.ownRole = !host.hasAttribute('role');
    this.ownLabel = !host.hasAttribute('aria-label');
    this.announcer = createAnnouncer();
    root.append(this.announcer.element);
  }

  /** Sets the role and name for `character` (its name, or null before a load). */
  describe(character: string | null, interactive: boolean): void {
    if (this.ownRole) this.host.setAttribute('role', interactive ? 'application' : 'img');
    if (this.ownLabel) this.host.setAttribute('aria-label', this.host.getAttribute('alt') ?? defaultAlt(character, interactive));
  }

  /** The canvas takes no tab stop: the host is the one. */
  focusOnHost(canvas: HTMLCanvasElement): void {
    canvas.tabIndex = -1;
  }

  /** True when motion is to be reduced: `motion="reduce"`, or `auto` with the system's preference. */
  reducedMotion(): boolean {
    const motion = this.host.getAttribute('motion');
    return motion === 'reduce' || (motion !== 'full' && prefersReducedMotion());
  }

  dispose(): void {
    this.announcer.element.remove();
    if (this.ownRole) this.host.removeAttribute('role');
    if (this.ownLabel) this.host.removeAttribute('aria-label');
  }
}
