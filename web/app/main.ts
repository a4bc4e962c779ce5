// The demo app: the original's two modes in one page. Interactive: drag any joint of the
// skeleton (pins, root). Walk: the metaball penguin walks on its rails with the keyboard.
// Settings and mode live in the URL. Imports only the public library entry.

import {
  BUILT_IN_CHARACTERS, CHARACTER_NAMES, Viewer, createHelp, createPanel, formatUrlState, init, parseUrlState, typesText, version,
  type ViewerSettings,
} from '../src/index.js';
import { createIoActions, type IoActions } from './io-actions.js';
import { createSessionActions, type SessionActions } from './session-actions.js';
import { panelLandmark, setupAccess, type Access } from './access.js';

const stageEl = document.getElementById('stage')!;
const fpsEl = document.getElementById('fps')!;
const statusEl = document.getElementById('status')!;
const errorEl = document.getElementById('error')!;
const nameEl = document.getElementById('character-name')!;

/** What the browser tests read and drive (window.skeg). */
export interface AppHandle {
  ready: boolean;
  version: string;
  viewer: Viewer;
  characterName: string;
  errors: string[];
  loadCharacter(name: string): Promise<void>;
  /** Record, export, import, keyframes (web/app/io-actions.ts). */
  io: IoActions;
  /** Autosave, share, start over (web/app/session-actions.ts). */
  session: SessionActions;
}
declare global {
  interface Window {
    skeg?: AppHandle;
  }
}

let errorTimer = 0;
function showError(message: string): void {
  errorEl.textContent = message;
  errorEl.hidden = false;
  clearTimeout(errorTimer);
  errorTimer = window.setTimeout(() => (errorEl.hidden = true), 8000);
}

async function main(): Promise<void> {
  await init();
  const initial = parseUrlState(location.search);
  let characterName = initial.character;
  const errors: string[] = [];
  let access: Access | null = null;
  const help = createHelp({ mode: () => viewer?.settings.mode });
  document.body.appendChild(help.element);

  const syncUrl = (settings: ViewerSettings) => {
    history.replaceState(null, '', `${location.pathname}${formatUrlState(characterName, settings)}${location.hash}`);
  };

  let session: SessionActions | null = null;
  const viewer = new Viewer(stageEl, initial.settings, {
    onError: (message) => {
      errors.push(message);
      showError(message);
    },
    onStatus: (text) => (statusEl.textContent = text),
    onAnnounce: (text) => access?.say(text),
    onJointMenu: (joint, x, y, pinned) => access?.showJointMenu(joint, x, y, pinned),
    onJointMenuCancel: () => access?.hideJointMenu(),
    onSelect: () => access?.toolbar.refresh(),
    onSettings: (settings) => {
      syncUrl(settings);
      panel?.refresh();
      access?.toolbar.refresh();
    },
    onCharacter: (c) => {
      nameEl.textContent = `· ${c.name}`;
      // The panel names a built-in by its key ('noseguy' for "nose guy"), anything else by its own name.
      panel?.setCharacter(CHARACTER_NAMES.find((k) => BUILT_IN_CHARACTERS[k].name === c.name) ?? c.name);
      // The viewer has made the character's look by now: an imported glTF lists its clips.
      queueMicrotask(() => panel?.setClips(viewer.clips));
    },
    onHistory: () => {
      session?.changed();
      panel?.refresh();
      access?.toolbar.refresh(); // an undone pin or root
    },
  });

  const nextCharacter = () => {
    const next = CHARACTER_NAMES[(CHARACTER_NAMES.indexOf(characterName as (typeof CHARACTER_NAMES)[number]) + 1) % CHARACTER_NAMES.length]!;
    void loadCharacter(next).catch(() => undefined);
  };
  access = setupAccess(viewer, { stage: stageEl, onNextCharacter: nextCharacter, onHelp: () => help.toggle() });

  const loadCharacter = async (name: string) => {
    await viewer.load(name);
    characterName = name;
    panel?.setCharacter(name);
    syncUrl(viewer.settings);
  };

  const io = createIoActions(viewer, {
    showError,
    showNote: (text) => (statusEl.textContent = text),
    indicator: document.getElementById('recording')!,
    indicatorTime: document.getElementById('recording-time')!,
    picker: document.getElementById('import-file') as HTMLInputElement,
  });

  session = createSessionActions(viewer, io.timeline, { showError, showNote: (text) => (statusEl.textContent = text), exportCharacter: io.exportCharacter });
  const sessionActions = session;
  const startOver = async () => {
    await sessionActions.startOver(characterName);
    panel?.setCharacter(characterName);
  };

  let panel: ReturnType<typeof createPanel> | null = null;
  panel = createPanel(viewer, {
    file: { ...io.panel.file, share: () => void sessionActions.share().catch((e: unknown) => showError(e instanceof Error ? e.message : String(e))), startOver: () => void startOver().catch(() => undefined) },
    keyframes: io.panel.keyframes,
    character: characterName,
    onCharacter: (name) => void loadCharacter(name).catch(() => panel?.setCharacter(characterName)),
    onChange: syncUrl,
    onHelp: () => help.toggle(),
  });
  panelLandmark(panel.gui.domElement);
  // The open panel covers the canvas's right on a desktop: the view centres on what it leaves
  // (Stage.insetRight), so a character, side on or wide, is not drawn under it. On a phone the
  // panel sits folded above the toolbar: the whole width is the view's.
  const panelEl = panel.gui.domElement;
  const coverPanel = () => {
    const r = panelEl.getBoundingClientRect();
    const open = !panelEl.classList.contains('lil-closed') && r.height > 0.3 * window.innerHeight;
    viewer.stage.insetRight = window.innerWidth > 640 && open && r.width > 0 ? window.innerWidth - r.left + 8 : 0;
  };
  new ResizeObserver(coverPanel).observe(panelEl);
  window.addEventListener('resize', coverPanel);
  coverPanel();

  if (await session.restore(initial)) {
    // A share link or the autosave is shown (session-actions.ts).
  } else if (initial.src) {
    // A file named by the link (a character or a rigged glTF); a built-in when it fails.
    await viewer.load(initial.src).catch(() => viewer.load(characterName));
  } else {
    await viewer.load(characterName);
  }
  if (initial.ignored.length > 0) showError(`Ignored URL settings: ${initial.ignored.join(', ')}`);

  // The keys are read on their way down (capture, on the window), before any control sees them:
  // lil-gui stops keydown and keyup from bubbling out of each of its controllers, so a listener
  // waiting for them to bubble heard nothing while a panel button or checkbox a click had left
  // focused kept the focus. Only a text field keeps its keys (typesText).
  // Tab (and Shift+Tab) to a button: Enter and Space press it. A pointer's click leaves the focus
  // on what it clicked: then they are the viewer's keys too, never a second press of that button.
  let focusByPointer = false;
  window.addEventListener('pointerdown', () => (focusByPointer = true), true);
  const PRESSES = new Set(['Enter', 'NumpadEnter', 'Space']);
  const onKey = (e: KeyboardEvent, down: boolean) => {
    const target = e.composedPath()[0] ?? e.target;
    if (typesText(target)) return;
    if (e.code === 'Tab') focusByPointer = false;
    if (PRESSES.has(e.code) && target instanceof Element && target.closest('button, input, [role="button"]')) {
      if (!focusByPointer) return; // the keyboard's focus: the key presses the button
      e.preventDefault();
    }
    if (down && !e.repeat && (e.code === 'Slash' || e.code === 'KeyH') && !e.ctrlKey && !e.metaKey && !e.altKey) {
      help.toggle();
      e.preventDefault();
      return;
    }
    if (down && !e.repeat && e.code === 'KeyN' && !e.ctrlKey && !e.metaKey && !e.altKey) {
      nextCharacter();
      e.preventDefault();
      return;
    }
    if (down && e.code === 'Escape' && help.visible()) {
      help.toggle(false);
      return;
    }
    if (io.handleKey(e, down)) return;
    viewer.handleKey(e, down);
  };
  window.addEventListener('keydown', (e) => onKey(e, true), true);
  window.addEventListener('keyup', (e) => onKey(e, false), true);
  window.addEventListener('blur', () => viewer.character?.gait?.setWalking(false));

  window.skeg = {
    ready: true,
    version: version(),
    viewer,
    get characterName() {
      return characterName;
    },
    errors,
    loadCharacter,
    io,
    session,
  };

  viewer.start();
  setInterval(() => {
    const t = viewer.times;
    fpsEl.textContent = `${t.fps.toFixed(0)} fps · ${t.frame.toFixed(1)} ms/frame — IK ${t.ik.toFixed(2)} · mesh ${t.mesh.toFixed(2)} · render ${t.render.toFixed(2)} ms · ${t.triangles.toLocaleString('en')} triangles`;
  }, 250);
}

main().catch((e: unknown) => {
  const message = `Skeg failed to start: ${e instanceof Error ? e.message : String(e)}`;
  statusEl.textContent = message;
  showError(message);
  console.error(e);
});
