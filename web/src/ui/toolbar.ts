// The compact toolbar: every action a keyboard gives, for fingers (phones, tablets) and
// pointers without modifier keys: posing mode, one step, continuous walk, turn, next character,
// undo and redo, help; and, while a joint is selected (a tap on it, or [ ]), Pin and Root for
// it (also on a joint's long-press menu, joint-menu.ts). Every button is at least 44 × 44 CSS
// px; on a phone the row wraps. Used by the app and the element; its styles are a string the
// owner adopts (document or shadow root).

import type { ViewerSettings } from '../viewer/settings.js';
import type { KeyAction } from '../controls/keys.js';

/** What the toolbar drives (a Viewer). */
export interface ToolbarHost {
  readonly settings: ViewerSettings;
  readonly callbacks: { onError?(message: string): void };
  applySettings(patch: Partial<ViewerSettings>): void;
  step(): void;
  act(action: KeyAction): void;
  /** The selected joint and its state, or null (absent: no Pin and Root buttons). */
  readonly selection?: { joint: string; pinned: boolean; root: boolean } | null;
  togglePin?(joint: string): void;
  setRoot?(joint: string): void;
}

export interface ToolbarOptions {
  /** Next character (the owner knows the list and how to load). */
  onNextCharacter(): void;
  /** The help (absent: no help button). */
  onHelp?(): void;
  /** false: the buttons take no tab stop (the element: its keys do the same, one tab stop). */
  focusable?: boolean;
}

export interface Toolbar {
  readonly element: HTMLElement;
  /** Shows the settings' state (mode, continuous walk) on the toggle buttons, and the selected joint's buttons. */
  refresh(): void;
}

export const TOOLBAR_CSS = `
.skeg-toolbar { display: flex; flex-wrap: wrap; justify-content: center; align-items: center; gap: 4px; padding: 4px; border-radius: 12px; background: #141922d9; box-shadow: 0 2px 10px #0006; }
.skeg-toolbar[hidden], .skeg-toolbar-joint[hidden] { display: none; }
.skeg-toolbar button { box-sizing: border-box; min-width: 44px; min-height: 44px; padding: 0 9px; border: 1px solid #ffffff2e; border-radius: 9px; background: #262d3b; color: #f2f5fa; font: 600 14px/1 system-ui, sans-serif; touch-action: manipulation; cursor: pointer; }
.skeg-toolbar-joint { display: flex; align-items: center; gap: inherit; padding-left: 6px; border-left: 1px solid #ffffff2e; }
.skeg-toolbar-joint-name { max-width: 7.5em; overflow: hidden; text-overflow: ellipsis; white-space: nowrap; color: #bfe3ff; font: 600 12px/1.2 system-ui, sans-serif; }
/* Every button 44 × 44 px or more (a fingertip); a phone's width holds seven a row, so the row wraps. */
@media (max-width: 480px) { .skeg-toolbar { gap: 3px; } .skeg-toolbar button { padding: 0 5px; font-size: 12px; } }
.skeg-toolbar button[aria-pressed="true"] { background: #2f6ea8; border-color: #8cc8ff; }
.skeg-toolbar button:focus-visible { outline: 2px solid #8cc8ff; outline-offset: 1px; }
.skeg-toolbar button:active { background: #3a4558; }
`;

interface ButtonSpec {
  text: string;
  label: string;
  run(host: ToolbarHost, options: ToolbarOptions): void;
  /** A toggle: its pressed state from the settings. */
  pressed?(s: ViewerSettings): boolean;
}

/** The walk's buttons switch to walk mode first, as the keys' walk would need. */
function walking(host: ToolbarHost): void {
  if (host.settings.mode !== 'walk') host.applySettings({ mode: 'walk' });
}

const BUTTONS: ButtonSpec[] = [
  { text: 'Pose', label: 'Pose: interactive mode (drag joints)', run: (h) => h.applySettings({ mode: h.settings.mode === 'walk' ? 'interactive' : 'walk' }), pressed: (s) => s.mode === 'interactive' },
  { text: 'Step', label: 'Step: one walk step', run: (h) => h.step() },
  { text: 'Go', label: 'Go: walk continuously', run: (h) => { walking(h); h.applySettings({ autoWalk: !h.settings.autoWalk }); }, pressed: (s) => s.mode === 'walk' && s.autoWalk },
  { text: '↰', label: 'Turn left 15°', run: (h) => { walking(h); h.act('turnLeft'); } },
  { text: '↱', label: 'Turn right 15°', run: (h) => { walking(h); h.act('turnRight'); } },
  { text: 'Next', label: 'Next character', run: (_, o) => o.onNextCharacter() },
  { text: '↶', label: 'Undo', run: (h) => h.act('undo') },
  { text: '↷', label: 'Redo', run: (h) => h.act('redo') },
];
const HELP: ButtonSpec = { text: '?', label: 'Help: keys and gestures', run: (_, o) => o.onHelp?.() };

/** Builds the toolbar (role="toolbar"); the caller places `element`. */
export function createToolbar(host: ToolbarHost, options: ToolbarOptions): Toolbar {
  const element = document.createElement('div');
  element.className = 'skeg-toolbar';
  element.setAttribute('role', 'toolbar');
  element.setAttribute('aria-label', 'Viewer actions');
  const toggles: [HTMLButtonElement, ButtonSpec][] = [];
  const button = (text: string, label: string, run: () => void) => {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = text;
    b.setAttribute('aria-label', label);
    b.title = label;
    if (options.focusable === false) b.tabIndex = -1;
    b.addEventListener('click', () => {
      try {
        run();
      } catch (e) {
        host.callbacks.onError?.(e instanceof Error ? e.message : String(e));
      }
      refresh();
    });
    return b;
  };
  for (const spec of options.onHelp ? [...BUTTONS, HELP] : BUTTONS) {
    const b = button(spec.text, spec.label, () => spec.run(host, options));
    if (spec.pressed) toggles.push([b, spec]);
    element.append(b);
  }
  // The selected joint's group: its name, Pin (pressed while pinned) and Root (pressed while it is the root).
  const joint = document.createElement('div');
  joint.className = 'skeg-toolbar-joint';
  joint.setAttribute('role', 'group');
  joint.hidden = true;
  const name = document.createElement('span');
  name.className = 'skeg-toolbar-joint-name';
  const selected = () => host.selection?.joint ?? null;
  const pin = button('Pin', 'Pin the selected joint (again: unpin)', () => {
    const j = selected();
    if (j !== null) host.togglePin?.(j);
  });
  pin.dataset.action = 'pin';
  const root = button('Root', 'Make the selected joint the root', () => {
    const j = selected();
    if (j !== null) host.setRoot?.(j);
  });
  root.dataset.action = 'root';
  joint.append(name, pin, root);
  if (host.togglePin && host.setRoot) element.append(joint);
  const refresh = () => {
    for (const [b, spec] of toggles) b.setAttribute('aria-pressed', String(spec.pressed!(host.settings)));
    const s = host.selection ?? null;
    joint.hidden = s === null;
    if (s === null) return;
    name.textContent = s.joint;
    name.title = s.joint;
    joint.setAttribute('aria-label', `Selected joint ${s.joint}`);
    pin.setAttribute('aria-pressed', String(s.pinned));
    root.setAttribute('aria-pressed', String(s.root));
  };
  refresh();
  return { element, refresh };
}

/** Adopts `css` into a document or shadow root (constructed sheets: no inline style for a CSP). */
export function adoptStyles(root: Document | ShadowRoot, css: string): void {
  const sheet = new CSSStyleSheet();
  sheet.replaceSync(css);
  root.adoptedStyleSheets = [...root.adoptedStyleSheets, sheet];
}
