// A joint's menu, opened by a long press on it (touch): pin or unpin it, make it the root.
// The actions without modifier keys that Shift+click and Alt+click give a mouse. The owner
// places `element` over the canvas's box (positioned absolutely at the pressed point).

export interface JointMenuActions {
  togglePin(joint: string): void;
  setRoot(joint: string): void;
  onError?(message: string): void;
}

export interface JointMenu {
  readonly element: HTMLElement;
  /** The joint shown, or null when closed. */
  readonly joint: string | null;
  /** Opens for `joint` at (x, y) CSS pixels in the owner's box. */
  show(joint: string, x: number, y: number, pinned: boolean): void;
  hide(): void;
  dispose(): void;
}

export const JOINT_MENU_CSS = `
.skeg-joint-menu { position: absolute; z-index: 5; display: flex; flex-direction: column; gap: 4px; min-width: 128px; padding: 6px; border-radius: 10px; background: #141922f0; color: #f2f5fa; box-shadow: 0 4px 16px #0008; font: 13px/1.3 system-ui, sans-serif; }
.skeg-joint-menu[hidden] { display: none; }
.skeg-joint-menu .skeg-joint-name { padding: 2px 4px 4px; font-weight: 600; overflow: hidden; text-overflow: ellipsis; white-space: nowrap; }
.skeg-joint-menu button { min-height: 44px; padding: 0 10px; border: 1px solid #ffffff2e; border-radius: 8px; background: #262d3b; color: #f2f5fa; font: 600 14px/1 system-ui, sans-serif; text-align: left; touch-action: manipulation; }
.skeg-joint-menu button:active { background: #3a4558; }
`;

/** Builds the (hidden) menu; `focusable` false: its buttons take no tab stop. */
export function createJointMenu(actions: JointMenuActions, focusable = true): JointMenu {
  const element = document.createElement('div');
  element.className = 'skeg-joint-menu';
  element.setAttribute('role', 'group');
  element.hidden = true;
  const name = document.createElement('div');
  name.className = 'skeg-joint-name';
  const button = (text: string, run: (joint: string) => void) => {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = text;
    if (!focusable) b.tabIndex = -1;
    b.addEventListener('click', () => {
      const joint = menu.joint;
      menu.hide();
      if (joint === null) return;
      try {
        run(joint);
      } catch (e) {
        actions.onError?.(e instanceof Error ? e.message : String(e));
      }
    });
    return b;
  };
  const pin = button('Pin', (j) => actions.togglePin(j));
  pin.dataset.action = 'pin';
  const root = button('Make root', (j) => actions.setRoot(j));
  root.dataset.action = 'root';
  const close = button('Close', () => undefined);
  element.append(name, pin, root, close);

  // A press anywhere else, or Escape, closes it.
  const outside = (e: Event) => {
    if (!e.composedPath().includes(element)) menu.hide();
  };
  const escape = (e: KeyboardEvent) => {
    if (e.key === 'Escape') menu.hide();
  };
  let joint: string | null = null;
  const menu: JointMenu = {
    element,
    get joint() {
      return joint;
    },
    show(j: string, x: number, y: number, pinned: boolean) {
      joint = j;
      name.textContent = j;
      pin.textContent = pinned ? 'Unpin' : 'Pin';
      element.setAttribute('aria-label', `Joint ${j}`);
      element.hidden = false;
      // Beside the finger, kept inside the owner's box.
      const box = element.offsetParent?.getBoundingClientRect();
      const w = element.offsetWidth;
      const h = element.offsetHeight;
      element.style.left = `${Math.max(4, Math.min(x + 16, (box?.width ?? x + w + 20) - w - 4))}px`;
      element.style.top = `${Math.max(4, Math.min(y - h / 2, (box?.height ?? y + h) - h - 4))}px`;
      // Listen from the next event on: the lifting finger of this press must not close it.
      setTimeout(() => {
        if (joint === null) return;
        document.addEventListener('pointerdown', outside, true);
        document.addEventListener('keydown', escape, true);
      }, 0);
    },
    hide() {
      joint = null;
      element.hidden = true;
      document.removeEventListener('pointerdown', outside, true);
      document.removeEventListener('keydown', escape, true);
    },
    dispose() {
      menu.hide();
      element.remove();
    },
  };
  return menu;
}
