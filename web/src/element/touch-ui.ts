// The touch side of <skeg-viewer>: the compact toolbar (attribute `toolbar`: on / off, shown by
// default on touch screens), a joint's long-press menu (pin, make root), and `touch-action`
// (`pan-y` by default, so a vertical swipe over the viewer scrolls its page; `none` gives the
// viewer every gesture). Its buttons take no tab stop: the host's keys do the same.

import { CHARACTER_NAMES } from '../characters.js';
import { adoptStyles, createToolbar, TOOLBAR_CSS, type Toolbar } from '../ui/toolbar.js';
import { createJointMenu, JOINT_MENU_CSS, type JointMenu } from '../ui/joint-menu.js';
import { coarsePointer } from '../ui/reduced-motion.js';
import { TOUCH_ACTIONS, TouchGestures, type TouchActionValue } from '../viewer/touch-gestures.js';
import type { Viewer } from '../viewer/viewer.js';

const PLACEMENT_CSS = `
.skeg-toolbar { position: absolute; left: 50%; bottom: 8px; transform: translateX(-50%); z-index: 2; width: max-content; max-width: calc(100% - 16px); box-sizing: border-box; }
.skeg-toolbar:not([hidden]) ~ .status { bottom: auto; top: 6px; }
`;

const styled = new WeakSet<ShadowRoot>();

export class ElementTouchUi {
  readonly toolbar: Toolbar;
  readonly menu: JointMenu;
  private readonly gestures: TouchGestures;

  constructor(private readonly host: HTMLElement, root: ShadowRoot, viewer: Viewer, onError: (message: string) => void) {
    if (!styled.has(root)) {
      adoptStyles(root, TOOLBAR_CSS + JOINT_MENU_CSS + PLACEMENT_CSS);
      styled.add(root);
    }
    this.toolbar = createToolbar(viewer, { focusable: false, onNextCharacter: () => this.nextCharacter() });
    this.menu = createJointMenu({ togglePin: (j) => viewer.togglePin(j), setRoot: (j) => viewer.setRoot(j), onError }, false);
    this.gestures = new TouchGestures(viewer.stage);
    root.prepend(this.toolbar.element);
    root.append(this.menu.element);
    this.applyAttributes();
  }

  /** Reads `toolbar`, `touch-action` and `controls` (a bad `touch-action` falls back to pan-y). */
  applyAttributes(): string | null {
    const controls = !/^(false|off|0|no)$/i.test(this.host.getAttribute('controls')?.trim() ?? '');
    const toolbar = this.host.getAttribute('toolbar');
    const shown = toolbar === null ? coarsePointer() : !/^(false|off|0|no)$/i.test(toolbar.trim());
    this.toolbar.element.hidden = !(controls && shown);
    if (!controls) this.menu.hide();
    const value = this.host.getAttribute('touch-action') ?? 'pan-y';
    const ok = (TOUCH_ACTIONS as readonly string[]).includes(value);
    this.gestures.touchAction = ok ? (value as TouchActionValue) : 'pan-y';
    return ok ? null : `touch-action must be ${TOUCH_ACTIONS.map((t) => `"${t}"`).join(', ')}, got "${value}"`;
  }

  /** A long press on `joint`: its menu at canvas pixels (x, y) (the canvas fills the host). */
  showMenu(joint: string, x: number, y: number, pinned: boolean): void {
    this.menu.show(joint, x, y, pinned);
  }

  dispose(): void {
    this.gestures.dispose();
    this.menu.dispose();
    this.toolbar.element.remove();
  }

  /** The next built-in character, through the `character` attribute (so it reflects). */
  private nextCharacter(): void {
    // The attribute holds the built-in's key ("noseguy"); a character's own name may differ.
    const current = this.host.hasAttribute('src') ? '' : (this.host.getAttribute('character') ?? 'penguin');
    const i = CHARACTER_NAMES.indexOf(current as (typeof CHARACTER_NAMES)[number]);
    this.host.removeAttribute('src');
    this.host.setAttribute('character', CHARACTER_NAMES[(i + 1) % CHARACTER_NAMES.length]!);
  }
}
