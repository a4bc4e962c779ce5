// The app on phones and for assistive technology: the toolbar (every action without a
// keyboard, help included), a joint's long-press menu, touch gestures on the full-page canvas,
// a polite live region for what the user did, and prefers-reduced-motion.

import {
  adoptStyles, createAnnouncer, createJointMenu, createToolbar, JOINT_MENU_CSS, prefersReducedMotion, TOOLBAR_CSS,
  TouchGestures, type Toolbar, type Viewer,
} from '../src/index.js';

export interface AccessOptions {
  /** The viewer's container (the page's main landmark). */
  stage: HTMLElement;
  onNextCharacter(): void;
  onHelp(): void;
}

export interface Access {
  toolbar: Toolbar;
  /** For the viewer's `onAnnounce` and the owner's own news. */
  say(text: string): void;
  /** For the viewer's `onJointMenu`. */
  showJointMenu(joint: string, x: number, y: number, pinned: boolean): void;
  /** For the viewer's `onJointMenuCancel`. */
  hideJointMenu(): void;
}

/** Puts the settings panel (lil-gui, placed on the body) in a landmark of its own. */
export function panelLandmark(panel: HTMLElement): void {
  const aside = document.createElement('aside');
  aside.setAttribute('aria-label', 'Settings');
  panel.replaceWith(aside);
  aside.append(panel);
}

/** Adds the toolbar, the joint menu and the live region to the page around `viewer`. */
export function setupAccess(viewer: Viewer, options: AccessOptions): Access {
  adoptStyles(document, TOOLBAR_CSS + JOINT_MENU_CSS);
  const announcer = createAnnouncer();
  document.body.append(announcer.element);
  const toolbar = createToolbar(viewer, { onNextCharacter: options.onNextCharacter, onHelp: options.onHelp });
  toolbar.element.id = 'toolbar';
  options.stage.append(toolbar.element); // inside the main landmark, with the canvas
  const menu = createJointMenu({ togglePin: (j) => viewer.togglePin(j), setRoot: (j) => viewer.setRoot(j), onError: viewer.callbacks.onError });
  options.stage.append(menu.element);
  new TouchGestures(viewer.stage, 'none'); // the app's canvas is the page: it takes every gesture
  viewer.reducedMotion = prefersReducedMotion();
  return {
    toolbar,
    say: (text) => announcer.say(text),
    showJointMenu: (joint, x, y, pinned) => menu.show(joint, x, y, pinned),
    hideJointMenu: () => menu.hide(),
  };
}
